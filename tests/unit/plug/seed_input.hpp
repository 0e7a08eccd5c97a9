// Shared fixture of the plug unit tests: the seed paper's Table 2 extruder (Michelangelli et al.
// 2011; docs/plug-model.md §1) with f_b = 0.28, f_s = 0.25, in SI units.
#pragma once

#include "plug/solids_conveying.hpp"

namespace fz::plug::test {

inline PlugInput seed_input(double rho_b = 524.475, double rpm = 100.0) {
  PlugInput in;
  in.model = PlugModel::darnell_mol;
  in.geometry.barrel_diameter = 0.0508;
  in.geometry.lead = 0.0508;
  in.geometry.flight_width = 0.00508;
  in.geometry.flights = 1;
  in.geometry.depth = Table1D::constant(0.01016, "channel_depth");
  in.geometry.length = 5 * 0.0508;  // five turns
  in.geometry.flow_area = FlowArea::annulus;
  in.screw_speed = rpm / 60.0;
  in.barrel_friction = FrictionLaw::constant(0.28, "barrel_friction");
  in.screw_friction = FrictionLaw::constant(0.25, "screw_friction");
  in.bulk_density = BulkDensityLaw::constant(rho_b);
  in.pressure_in = 1.0e3;
  in.profile_points = 11;
  return in;
}

}  // namespace fz::plug::test
