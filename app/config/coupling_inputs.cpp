// The coupling's typed inputs read from a case (coupling_inputs.hpp).
#include "app/config/coupling_inputs.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "app/config/case.hpp"
#include "app/config/plug_case.hpp"
#include "plug/errors.hpp"

namespace fz::coupling {

namespace {

double section_end_of(const Case& c) {
  return c.has("coupling.solids_conveying_length") ? c.real("coupling.solids_conveying_length")
                                                   : c.real("plug_geometry.length");
}

bool dem_bulk_density(const Case& c) {
  return !c.has("coupling.bulk_density") || c.text("coupling.bulk_density") == "dem";
}

}  // namespace

HandoffResult solve_handoff(const Case& c, const InterfaceState& s) {
  const PlugCase pc = plug_case_from(c, s.position);
  const double end = c.has("coupling.solids_conveying_length")
                         ? c.real("coupling.solids_conveying_length")
                         : c.real("plug_geometry.length");
  const bool dem_rho = !c.has("coupling.bulk_density") || c.text("coupling.bulk_density") == "dem";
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

FeedSectionSettings feed_section_settings(const Case& c) {
  FeedSectionSettings s;
  if (!c.declared("coupling")) return s;
  s.mode = c.text("coupling.mode") == "two_way" ? FeedSectionSettings::Mode::two_way
                                                : FeedSectionSettings::Mode::one_way;
  s.relaxation = c.real("coupling.relaxation");
  s.pressure_tolerance = c.real("coupling.pressure_tolerance");
  s.mass_flow_tolerance = c.real("coupling.mass_flow_tolerance");
  s.max_iterations = static_cast<int>(c.integer("coupling.max_iterations"));
  if (c.declared("back_pressure")) s.initial_back_pressure = c.real("back_pressure.pressure");
  return s;
}

TransitionCriteria transition_criteria(const Case& c) {
  TransitionCriteria t;
  if (!c.declared("coupling")) return t;
  t.min_packing = c.real("coupling.min_packing");
  t.min_coordination = c.real("coupling.min_coordination");
  if (c.has("coupling.min_pressure")) t.min_pressure = c.real("coupling.min_pressure");
  if (c.has("coupling.max_fluctuation")) t.max_fluctuation = c.real("coupling.max_fluctuation");
  if (c.has("coupling.sustain_length")) t.sustain_length = c.real("coupling.sustain_length");
  t.windows_required = static_cast<std::size_t>(c.integer("coupling.windows_required"));
  t.onset = c.text("coupling.onset") == "first" ? TransitionCriteria::Onset::first
                                                : TransitionCriteria::Onset::persistent;
  // The channel criteria (docs/coupling.md §1.1); the reference packing and the default stress
  // threshold come from the compression (app/config/reference_packing_case.hpp).
  if (c.text("coupling.criteria") == "channel") {
    t.backbone = true;
    t.min_fill_fraction = c.real("coupling.min_fill_fraction");
    t.stress_rises = c.flag("coupling.stress_rises");
    if (c.has("coupling.reference_packing"))
      t.reference_packing = c.real("coupling.reference_packing");
    if (c.has("coupling.min_axial_stress")) t.min_axial_stress = c.real("coupling.min_axial_stress");
  }
  return t;
}

fz::dem::BackPressureParams back_pressure_params(const Case& c) {
  fz::dem::BackPressureParams p;
  const double Rb = 0.5 * c.real("barrel.diameter"), H = c.real("screw.channel_depth");
  const double L = c.real("screw.lead"), e = c.real("screw.flight_thickness");
  const double Rr = Rb - H;
  double a = e;  // axial flight thickness, as dem/walls/helical_flight.hpp converts a normal one
  if (c.text("screw.flight_thickness_kind") == "normal") {
    const double rref = 0.5 * (Rr + Rb), b = L / (2 * M_PI);
    a = e * std::sqrt(rref * rref + b * b) / rref;
  }
  p.area = fz::dem::screw_channel_area(Rb, Rr, a, static_cast<int>(c.integer("screw.flights")), L);
  p.x_end = c.real("screw.length");
  p.pressure = c.real("back_pressure.pressure");
  p.zone_length = c.has("back_pressure.zone_length") ? c.real("back_pressure.zone_length")
                                                     : 4 * c.real("particles.diameter");
  p.ramp_time = c.real("back_pressure.ramp_time");
  p.share = c.text("back_pressure.share") == "equal" ? fz::dem::BackPressureParams::Share::equal
                                                     : fz::dem::BackPressureParams::Share::projected_area;
  return p;
}

}  // namespace fz::coupling
