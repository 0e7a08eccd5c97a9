// The coupling's typed inputs read from a case (coupling_inputs.hpp).
#include "app/config/coupling_inputs.hpp"

#include <fmt/format.h>

#include <optional>
#include <string>

#include "app/config/case.hpp"
#include "app/config/case_config.hpp"
#include "app/config/plug_case.hpp"
#include "plug/errors.hpp"

namespace fz::coupling {

namespace {

// The end of the plug section: coupling.solids_conveying_length, else plug_geometry.length.
double section_end_of(const Case& c) {
  const std::optional<double> given =
      c.declared("coupling") ? read_coupling(c).solids_conveying_length : std::nullopt;
  return given ? *given : c.real("plug_geometry.length");
}

// The DEM's bulk density at the interface (coupling.bulk_density = "dem", the default), or the
// [plug_bulk_density] law.
bool dem_bulk_density(const Case& c) {
  return !c.declared("coupling") ||
         read_coupling(c).bulk_density == CouplingConfig::BulkDensity::dem;
}

}  // namespace

HandoffResult solve_handoff(const Case& c, const InterfaceState& s) {
  const PlugCase pc = plug_case_from(c, s.position);
  const double end = section_end_of(c);
  const bool dem_rho = dem_bulk_density(c);
  try {
    return solve_handoff(pc.input, s, end, dem_rho);
  } catch (const fz::plug::InputError& e) {
    const std::string m = e.what();
    if (m.rfind("hand-off: ", 0) == 0) {
      const char* key = c.has("coupling.solids_conveying_length")
                            ? "coupling.solids_conveying_length"
                            : "plug_geometry.length";
      if (m.find("solids-conveying") != std::string::npos)
        throw InputError({fmt::format("{}: {}: {}", c.where(key), key, m)});
      throw InputError({fmt::format("{}: {}", c.file().string(), m)});
    }
    throw plug_case_error(c, m);
  }
}

PlugSide plug_side_from_case(const Case& c, double dem_boundary_x) {
  PlugSide side;
  const Case* cp = &c;  // the case outlives the side (documented by the caller's use)
  side.hand_off = [cp](const InterfaceState& s) { return solve_handoff(*cp, s); };
  PlugSection section;
  section.base_input = [cp](double origin) { return plug_case_from(*cp, origin).input; };
  section.section_end = section_end_of(c);
  section.use_dem_bulk_density = dem_bulk_density(c);
  if (c.has("plug.pressure_out")) section.pressure_out = c.real("plug.pressure_out");
  side.boundary_pressure = boundary_pressure(section, dem_boundary_x);
  return side;
}

FeedSectionSettings feed_section_settings(const CaseConfig& k) {
  FeedSectionSettings s;
  if (!k.coupling) return s;
  s.mode = k.coupling->mode;
  s.relaxation = k.coupling->relaxation;
  s.pressure_tolerance = k.coupling->pressure_tolerance;
  s.mass_flow_tolerance = k.coupling->mass_flow_tolerance;
  s.max_iterations = k.coupling->max_iterations;
  if (k.back_pressure) s.initial_back_pressure = k.back_pressure->pressure;
  return s;
}

TransitionCriteria transition_criteria(const CaseConfig& k) {
  return k.coupling ? k.coupling->criteria : TransitionCriteria{};
}

FeedSectionSettings feed_section_settings(const Case& c) {
  return feed_section_settings(read_config(c));
}
TransitionCriteria transition_criteria(const Case& c) {
  return transition_criteria(read_config(c));
}
fz::dem::BackPressureParams back_pressure_params(const Case& c) {
  return read_config(c).back_pressure_params();
}

}  // namespace fz::coupling
