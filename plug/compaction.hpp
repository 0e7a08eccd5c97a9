// Bulk (plug) density rho_b against pressure P: constant, a saturating exponential compaction law
// given by parameters, or a table. rho_b = phi * rho_s with phi the packing fraction
// (docs/plug-model.md §6). The law must be non-decreasing in P (pressing never loosens a plug).
#pragma once

#include <string>

#include "plug/tabulated.hpp"

namespace fz::plug {

class BulkDensityLaw {
 public:
  BulkDensityLaw() = default;
  static BulkDensityLaw constant(double rho);
  // rho_b(P) = rho_inf - (rho_inf - rho_0) exp(-P / p_ref): rho_0 at P = 0 saturating at rho_inf.
  static BulkDensityLaw exponential(double rho_0, double rho_inf, double p_ref);
  // Table of rho_b [kg/m^3] against P [Pa]; held constant outside the table.
  static BulkDensityLaw table(Table1D rho_of_P);

  double at(double P) const noexcept;
  double min_value() const noexcept;  // rho_b at the smallest pressure (the law is monotone)
  bool is_constant() const noexcept;

 private:
  enum class Kind { constant, exponential, table } kind_ = Kind::constant;
  double rho_0_ = 0.0, rho_inf_ = 0.0, p_ref_ = 1.0;
  Table1D table_;
};

}  // namespace fz::plug
