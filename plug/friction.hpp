// Friction coefficient of the plug against a wall (barrel or screw) along the screw: constant, a
// table against axial position l, or a table against temperature T combined with a temperature
// profile T(l) along the barrel (the Tadmor–Klein / Broyer–Tadmor idea that friction follows the
// interface temperature; Tadmor & Klein 1970, Tadmor & Broyer, Polym. Eng. Sci. 12 (1972) 378).
// Evaluation is noexcept for the ODE RHS.
#pragma once

#include <string>

#include "plug/tabulated.hpp"

namespace fz::plug {

class FrictionLaw {
 public:
  FrictionLaw() = default;
  static FrictionLaw constant(double f, std::string name);
  static FrictionLaw of_position(Table1D f_of_l);
  // f(T) table [-] against T [K]; temperature profile T(l) [K] against l [m].
  static FrictionLaw of_temperature(Table1D f_of_T, Table1D T_of_l);

  double at(double l) const noexcept { return by_temperature_ ? table_(temperature_(l)) : table_(l); }
  // Extremes over all tabulated values (a bound for the law over the whole section).
  double min_value() const noexcept { return table_.min_value(); }
  double max_value() const noexcept { return table_.max_value(); }
  bool is_constant() const noexcept { return table_.is_constant(); }
  const std::string& name() const noexcept { return table_.name(); }
  // Throws InputError unless every value is finite and in [0, 10].
  void validate() const;

 private:
  Table1D table_;
  Table1D temperature_;
  bool by_temperature_ = false;
};

}  // namespace fz::plug
