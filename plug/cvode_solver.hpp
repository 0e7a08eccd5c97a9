// RAII wrapper of SUNDIALS CVODE for an OdeSystem: owns the SUNContext, the serial N_Vector, the
// CVODE memory and (for BDF) the dense matrix and linear solver; Adams uses the fixed-point
// nonlinear solver (the plug ODE is not stiff). This header has no SUNDIALS types; cvode_solver.cpp
// is the only file of feedzone that includes SUNDIALS headers (and holds the seam for SUNDIALS 7).
#pragma once

#include <memory>
#include <vector>

#include "plug/ode_system.hpp"

namespace fz::plug {

struct CvodeOptions {
  enum class Method { adams, bdf };
  Method method = Method::adams;
  double rel_tol = 1e-10;   // relative tolerance
  double abs_tol = 1e-12;   // absolute tolerance (state units: ln P is dimensionless)
  long max_steps = 100000;  // per advance() call
  double max_step = 0.0;    // 0: unlimited [m]
  void validate() const;    // InputError for non-positive or non-finite values
};

class CvodeSolver {
 public:
  CvodeSolver(OdeSystem& system, double t0, const CvodeOptions& options);
  ~CvodeSolver();
  CvodeSolver(const CvodeSolver&) = delete;
  CvodeSolver& operator=(const CvodeSolver&) = delete;

  struct Advance {
    double t;    // position reached
    bool event;  // true if an event function stopped the integration at t
  };
  // Integrate to t_out (or to the first event). SolverError carries CVODE's flag and the position.
  Advance advance(double t_out);
  const std::vector<double>& state() const noexcept { return y_; }
  long steps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  OdeSystem& system_;
  std::vector<double> y_;
};

}  // namespace fz::plug
