// The DEM -> plug hand-off (plug_handoff.hpp): interface values to a plug input for the section
// downstream of the transition, the solve with the DEM's mass flow, the open-discharge comparison,
// and the interface values' JSON form.
#include "coupling/handoff/plug_handoff.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "plug/errors.hpp"

namespace fz::coupling {

InterfaceState interface_from_dem(double mass_flow, double packing, double pellet_density,
                                  double stress, double position) {
  return {mass_flow, packing * pellet_density, stress, position};
}

nlohmann::ordered_json to_json(const InterfaceState& s) {
  nlohmann::ordered_json j;
  j["mass_flow_kg_per_s"] = s.mass_flow;
  j["bulk_density_kg_per_m3"] = s.bulk_density;
  j["stress_Pa"] = s.stress;
  j["position_m"] = s.position;
  return j;
}

InterfaceState interface_from_json(const nlohmann::ordered_json& j) {
  return {j.at("mass_flow_kg_per_s").get<double>(), j.at("bulk_density_kg_per_m3").get<double>(),
          j.at("stress_Pa").get<double>(), j.at("position_m").get<double>()};
}

namespace {

// The interface's own limits, before the plug model sees it (its messages would name P1 and
// rho_b, not what the DEM handed over).
void check_interface(const InterfaceState& s, double section_end) {
  auto bad = [](const std::string& m) { throw fz::plug::InputError("hand-off: " + m); };
  if (!(s.mass_flow > 0) || !std::isfinite(s.mass_flow))
    bad(fmt::format("interface mass flow = {} kg/s must be > 0 (nothing reaches the plug)",
                    s.mass_flow));
  if (!(s.bulk_density > 0) || !std::isfinite(s.bulk_density))
    bad(fmt::format("interface bulk density = {} kg/m^3 must be > 0", s.bulk_density));
  if (!(s.stress > 0) || !std::isfinite(s.stress))
    bad(fmt::format(
        "interface stress = {} Pa must be > 0: the plug's pressure build-up is multiplicative, "
        "and a bed that carries no axial stress at the transition is not a plug",
        s.stress));
  if (!(section_end > s.position))
    bad(fmt::format("the solids-conveying length ends at x = {} m, not downstream of the "
                    "transition at x = {} m: there is no plug section",
                    section_end, s.position));
}

}  // namespace

fz::plug::PlugInput handoff_input(const fz::plug::PlugInput& base, const InterfaceState& s,
                                  double section_end, bool use_dem_bulk_density) {
  check_interface(s, section_end);
  fz::plug::PlugInput in = base;
  in.geometry.length = section_end - s.position;
  in.pressure_in = s.stress;
  if (use_dem_bulk_density) in.bulk_density = fz::plug::BulkDensityLaw::constant(s.bulk_density);
  in.validate();
  return in;
}

HandoffResult solve_handoff(const fz::plug::PlugInput& base, const InterfaceState& s,
                            double section_end, bool use_dem_bulk_density) {
  HandoffResult r;
  r.interface = s;
  r.section_start = s.position;
  r.section_end = section_end;
  r.input = handoff_input(base, s, section_end, use_dem_bulk_density);
  try {
    r.open_discharge = fz::plug::open_discharge(r.input);
  } catch (const fz::plug::InputError&) {
    r.open_discharge.reset();  // M0 >= 1: no open-discharge angle; the G-given solve still runs
  }
  r.solution = fz::plug::solve_given_mass_flow(r.input, s.mass_flow);
  return r;
}

}  // namespace fz::coupling
