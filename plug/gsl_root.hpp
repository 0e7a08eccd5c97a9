// RAII wrapper of a GSL bracketing root solver (Brent) for a scalar function given as any
// callable. GSL's abort-on-error handler is switched off; every GSL status is checked. A bracket
// without a sign change or a failure to converge throws (InputError / SolverError).
#pragma once

#include <functional>
#include <string>

namespace fz::plug {

struct RootOptions {
  double abs_tol = 1e-14;  // absolute tolerance on x
  double rel_tol = 1e-14;  // relative tolerance on x
  int max_iterations = 200;
};

class BrentRoot {
 public:
  BrentRoot();
  ~BrentRoot();
  BrentRoot(const BrentRoot&) = delete;
  BrentRoot& operator=(const BrentRoot&) = delete;

  // Root of f in [lo, hi]; f(lo) and f(hi) must differ in sign (else InputError with `what`).
  double solve(const std::function<double(double)>& f, double lo, double hi,
               const RootOptions& options, const std::string& what);

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace fz::plug
