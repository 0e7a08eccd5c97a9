// The DEM -> plug hand-off: from the DEM's values at the interface (mass flow, bulk density,
// axial stress, position of the transition) and the plug model's base input for the extruder, the
// plug input for the section from the transition to the end of the solids-conveying length,
// solved with the DEM's mass flow given (plug::solve_given_mass_flow) for the pressure profile;
// and, for comparison, the plug model's own open-discharge prediction for the same extruder. All
// values are SI and pass through unchanged (P1 = the DEM's mean normal stress sigma,
// rho_b = phi rho_s, theta from G via docs/plug-model.md eq 1.3). The case side is
// app/config/coupling_inputs.hpp.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>

#include "plug/solids_conveying.hpp"

namespace fz::coupling {

// What the DEM hands over at the interface. SI units.
struct InterfaceState {
  double mass_flow = 0;     // G [kg/s], > 0
  double bulk_density = 0;  // rho_b = packing x pellet density [kg/m^3], > 0
  double stress = 0;        // axial stress (mean pressure) at the interface [Pa], > 0
  double position = 0;      // x of the transition in the DEM frame [m]
};

// rho_b = packing x pellet density; the other values as they are.
InterfaceState interface_from_dem(double mass_flow, double packing, double pellet_density,
                                  double stress, double position);

// As the summary writes it (keys carry the unit: mass_flow_kg_per_s, bulk_density_kg_per_m3,
// stress_Pa, position_m), and back: the round trip is exact.
nlohmann::ordered_json to_json(const InterfaceState& s);
InterfaceState interface_from_json(const nlohmann::ordered_json& j);  // throws on a missing key

struct HandoffResult {
  InterfaceState interface;
  double section_start = 0;  // [m], = interface.position
  double section_end = 0;    // [m], the end of the solids-conveying length
  fz::plug::PlugInput input; // the plug section [section_start, section_end] (l = x - start)
  fz::plug::PlugSolution solution;  // with G = interface.mass_flow
  // The plug model's own open-discharge prediction (theta0, G0) for the same extruder and bulk
  // density; absent when the friction allows none (M0 >= 1).
  std::optional<fz::plug::OpenDischarge> open_discharge;
  double pressure_out() const { return solution.pressure_out; }  // [Pa]
};

// The plug input for the section: `base` (tables already in the section's own l)
// with length = section_end - interface.position, pressure_in = interface.stress and, when
// use_dem_bulk_density, a constant bulk density interface.bulk_density. Throws
// fz::plug::InputError for values the plug model refuses (it names the input).
fz::plug::PlugInput handoff_input(const fz::plug::PlugInput& base, const InterfaceState& s,
                                  double section_end, bool use_dem_bulk_density = true);

// Solves the section with G given, and the open-discharge comparison.
HandoffResult solve_handoff(const fz::plug::PlugInput& base, const InterfaceState& s,
                            double section_end, bool use_dem_bulk_density = true);

}  // namespace fz::coupling
