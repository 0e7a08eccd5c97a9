// The small ODE contract of the plug model, free of SUNDIALS types: size, initial state,
// right-hand side and optional event (root) functions. Implementations must not throw or
// allocate in rhs()/events(); they report trouble through the return code
// (0 ok, > 0 recoverable: the integrator retries with a smaller step, < 0 unrecoverable).
#pragma once

#include <cstddef>

namespace fz::plug {

class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual std::size_t size() const noexcept = 0;
  virtual void initial_state(double* y0) const noexcept = 0;
  // dy/dt at (t, y) into ydot; t is the independent variable (here the axial position [m]).
  virtual int rhs(double t, const double* y, double* ydot) noexcept = 0;
  // Number of event functions; the integrator stops where one of them crosses zero.
  virtual std::size_t num_events() const noexcept { return 0; }
  virtual int events(double /*t*/, const double* /*y*/, double* /*g*/) noexcept { return 0; }
};

}  // namespace fz::plug
