// GSL Brent root solver behind RAII; the only place the plug model touches gsl_root_*.
#include "plug/gsl_root.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include <cmath>
#include <exception>
#include <sstream>

#include "plug/errors.hpp"

namespace fz::plug {

struct BrentRoot::Impl {
  gsl_root_fsolver* solver = nullptr;
};

BrentRoot::BrentRoot() : impl_(new Impl) {
  gsl_set_error_handler_off();  // statuses are checked below; never abort the process
  impl_->solver = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (impl_->solver == nullptr) {
    delete impl_;
    throw SolverError("GSL: cannot allocate the Brent root solver", GSL_ENOMEM, 0.0);
  }
}

BrentRoot::~BrentRoot() {
  gsl_root_fsolver_free(impl_->solver);
  delete impl_;
}

namespace {
// Exceptions must not cross GSL's C frames: the trampoline parks them and returns NaN (GSL then
// reports GSL_EBADFUNC) and solve() rethrows the parked exception.
struct Callback {
  const std::function<double(double)>* f;
  std::exception_ptr error;
};
double trampoline(double x, void* params) {
  auto* cb = static_cast<Callback*>(params);
  try {
    return (*cb->f)(x);
  } catch (...) {
    cb->error = std::current_exception();
    return std::nan("");
  }
}
}  // namespace

double BrentRoot::solve(const std::function<double(double)>& f, double lo, double hi,
                        const RootOptions& options, const std::string& what) {
  const double f_lo = f(lo);
  const double f_hi = f(hi);
  if (!std::isfinite(f_lo) || !std::isfinite(f_hi) || (f_lo > 0.0) == (f_hi > 0.0)) {
    if (f_lo == 0.0) return lo;
    if (f_hi == 0.0) return hi;
    std::ostringstream m;
    m << what << ": no root in the bracket [" << lo << ", " << hi << "] (f = " << f_lo << ", "
      << f_hi << ")";
    throw InputError(m.str());
  }
  Callback cb{&f, nullptr};
  gsl_function F{&trampoline, &cb};
  int status = gsl_root_fsolver_set(impl_->solver, &F, lo, hi);
  if (status != GSL_SUCCESS) throw SolverError(what + ": GSL root set-up failed", status, lo);
  for (int it = 0; it < options.max_iterations; ++it) {
    status = gsl_root_fsolver_iterate(impl_->solver);
    if (cb.error) std::rethrow_exception(cb.error);
    if (status != GSL_SUCCESS) {
      throw SolverError(what + ": GSL Brent iteration failed (" + gsl_strerror(status) + ")",
                        status, gsl_root_fsolver_root(impl_->solver));
    }
    const double a = gsl_root_fsolver_x_lower(impl_->solver);
    const double b = gsl_root_fsolver_x_upper(impl_->solver);
    if (gsl_root_test_interval(a, b, options.abs_tol, options.rel_tol) == GSL_SUCCESS) {
      return gsl_root_fsolver_root(impl_->solver);
    }
  }
  throw SolverError(what + ": GSL Brent did not converge in " +
                        std::to_string(options.max_iterations) + " iterations",
                    GSL_EMAXITER, gsl_root_fsolver_root(impl_->solver));
}

}  // namespace fz::plug
