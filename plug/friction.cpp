// Friction laws along the screw: construction and range checks.
#include "plug/friction.hpp"

namespace fz::plug {

FrictionLaw FrictionLaw::constant(double f, std::string name) {
  FrictionLaw law;
  law.table_ = Table1D::constant(f, std::move(name));
  return law;
}

FrictionLaw FrictionLaw::of_position(Table1D f_of_l) {
  FrictionLaw law;
  law.table_ = std::move(f_of_l);
  return law;
}

FrictionLaw FrictionLaw::of_temperature(Table1D f_of_T, Table1D T_of_l) {
  FrictionLaw law;
  law.table_ = std::move(f_of_T);
  law.temperature_ = std::move(T_of_l);
  law.by_temperature_ = true;
  law.temperature_.require_range(0.0, 1.0e4, "0 <= T <= 1e4 K");
  return law;
}

void FrictionLaw::validate() const { table_.require_range(0.0, 10.0, "0 <= f <= 10"); }

}  // namespace fz::plug
