// CVODE behind RAII: the only translation unit that includes SUNDIALS headers. SUNDIALS 6 and 7
// differ here only in SUNContext_Create's first argument (void* comm vs SUNComm); see
// make_context() for the seam.
#include "plug/cvode_solver.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_version.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include "plug/errors.hpp"

namespace fz::plug {

void CvodeOptions::validate() const {
  if (!(rel_tol > 0.0 && rel_tol < 1.0)) throw InputError("solver.rel_tol must be in (0, 1)");
  if (!(abs_tol > 0.0) || !std::isfinite(abs_tol)) throw InputError("solver.abs_tol must be > 0");
  if (max_steps < 1) throw InputError("solver.max_steps must be >= 1");
  if (!(max_step >= 0.0) || !std::isfinite(max_step)) {
    throw InputError("solver.max_step must be >= 0 m (0: unlimited)");
  }
}

namespace {

SUNContext make_context() {
  SUNContext ctx = nullptr;
#if SUNDIALS_VERSION_MAJOR >= 7
  const int flag = SUNContext_Create(SUN_COMM_NULL, &ctx);
#else
  const int flag = SUNContext_Create(nullptr, &ctx);
#endif
  if (flag != 0 || ctx == nullptr) throw SolverError("SUNDIALS: SUNContext_Create failed", flag, 0.0);
  return ctx;
}

int rhs_trampoline(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* sys = static_cast<OdeSystem*>(user);
  return sys->rhs(static_cast<double>(t), N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
}

int root_trampoline(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
  auto* sys = static_cast<OdeSystem*>(user);
  return sys->events(static_cast<double>(t), N_VGetArrayPointer(y), g);
}

std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name != nullptr ? name : "unknown";
  std::free(name);  // CVodeGetReturnFlagName allocates with malloc
  return s;
}

}  // namespace

struct CvodeSolver::Impl {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* cvode = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr;
  double t = 0.0;

  ~Impl() {
    if (cvode != nullptr) CVodeFree(&cvode);
    if (LS != nullptr) SUNLinSolFree(LS);
    if (A != nullptr) SUNMatDestroy(A);
    if (NLS != nullptr) SUNNonlinSolFree(NLS);
    if (y != nullptr) N_VDestroy(y);
    if (ctx != nullptr) SUNContext_Free(&ctx);
  }
  void check(int flag, const char* what) const {
    if (flag < 0) {
      std::ostringstream m;
      m << "CVODE " << what << " failed: " << flag_name(flag) << " (flag " << flag << ") at l = " << t
        << " m";
      throw SolverError(m.str(), flag, t);
    }
  }
};

CvodeSolver::CvodeSolver(OdeSystem& system, double t0, const CvodeOptions& options)
    : impl_(std::make_unique<Impl>()), system_(system), y_(system.size()) {
  options.validate();
  Impl& s = *impl_;
  s.t = t0;
  s.ctx = make_context();
  const auto n = static_cast<sunindextype>(system.size());
  s.y = N_VNew_Serial(n, s.ctx);
  if (s.y == nullptr) throw SolverError("CVODE: N_VNew_Serial failed", -1, t0);
  system.initial_state(N_VGetArrayPointer(s.y));
  const bool bdf = options.method == CvodeOptions::Method::bdf;
  s.cvode = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, s.ctx);
  if (s.cvode == nullptr) throw SolverError("CVODE: CVodeCreate failed", -1, t0);
  s.check(CVodeInit(s.cvode, rhs_trampoline, t0, s.y), "CVodeInit");
  s.check(CVodeSetUserData(s.cvode, &system), "CVodeSetUserData");
  s.check(CVodeSStolerances(s.cvode, options.rel_tol, options.abs_tol), "CVodeSStolerances");
  s.check(CVodeSetMaxNumSteps(s.cvode, options.max_steps), "CVodeSetMaxNumSteps");
  if (options.max_step > 0.0) s.check(CVodeSetMaxStep(s.cvode, options.max_step), "CVodeSetMaxStep");
  if (bdf) {
    s.A = SUNDenseMatrix(n, n, s.ctx);
    s.LS = SUNLinSol_Dense(s.y, s.A, s.ctx);
    if (s.A == nullptr || s.LS == nullptr) throw SolverError("CVODE: dense solver allocation failed", -1, t0);
    s.check(CVodeSetLinearSolver(s.cvode, s.LS, s.A), "CVodeSetLinearSolver");
  } else {
    s.NLS = SUNNonlinSol_FixedPoint(s.y, 0, s.ctx);
    if (s.NLS == nullptr) throw SolverError("CVODE: fixed-point solver allocation failed", -1, t0);
    s.check(CVodeSetNonlinearSolver(s.cvode, s.NLS), "CVodeSetNonlinearSolver");
  }
  if (system.num_events() > 0) {
    s.check(CVodeRootInit(s.cvode, static_cast<int>(system.num_events()), root_trampoline),
            "CVodeRootInit");
  }
  const double* y = N_VGetArrayPointer(s.y);
  y_.assign(y, y + system.size());
}

CvodeSolver::~CvodeSolver() = default;

CvodeSolver::Advance CvodeSolver::advance(double t_out) {
  Impl& s = *impl_;
  sunrealtype t_reached = s.t;
  const int flag = CVode(s.cvode, t_out, s.y, &t_reached, CV_NORMAL);
  if (flag >= 0) {
    s.t = static_cast<double>(t_reached);
  } else {
    sunrealtype t_cur = s.t;
    if (CVodeGetCurrentTime(s.cvode, &t_cur) == CV_SUCCESS && std::isfinite(t_cur)) s.t = t_cur;
  }
  s.check(flag, "CVode");
  const double* y = N_VGetArrayPointer(s.y);
  y_.assign(y, y + system_.size());
  return {s.t, flag == CV_ROOT_RETURN};
}

long CvodeSolver::steps() const {
  long n = 0;
  CVodeGetNumSteps(impl_->cvode, &n);
  return n;
}

}  // namespace fz::plug
