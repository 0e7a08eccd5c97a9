// [plug]: the solid-plug model run by `feedzone plug` (plug/, docs/plug-model.md): which model,
// the inlet pressure and the end condition (mass flow or end pressure). Geometry, speed,
// friction, bulk density, stress ratios and solver settings are in the [plug_*] sections.
#include <fmt/format.h>

#include "app/config/case.hpp"
#include "app/config/schema.hpp"

namespace fz::coupling {

// Exactly one end condition; pressures below the refusal limit max_pressure.
static void check_plug(const Case& c, std::vector<std::string>& errors) {
  const bool G = c.has("plug.mass_flow"), P = c.has("plug.pressure_out");
  if (G && P)
    errors.push_back(fmt::format(
        "{}: plug.pressure_out is given together with plug.mass_flow (at {}): give one end "
        "condition, the mass flow [kg/s] or the end pressure [Pa], not both",
        c.where("plug.pressure_out"), c.where("plug.mass_flow")));
  if (!G && !P)
    errors.push_back(fmt::format(
        "{}: [plug] needs one end condition: plug.mass_flow [kg/s] (pressure profile for that "
        "flow) or plug.pressure_out [Pa] (the flow that builds it; pressure_out = pressure_in is "
        "open discharge)",
        c.where("plug")));
  const double P_max = c.real("plug.max_pressure");
  for (const char* key : {"plug.pressure_in", "plug.pressure_out"})
    if (c.has(key) && !(c.real(key) < P_max))
      errors.push_back(fmt::format("{}: {} = {} Pa must be below plug.max_pressure = {} Pa ({})",
                                   c.where(key), key, c.real(key), P_max,
                                   c.where("plug.max_pressure")));
}

SectionSpec plug_section() {
  return {
      .name = "plug",
      .optional = true,
      .doc =
          "Solid-plug model (`feedzone plug`): model, inlet pressure, end condition. Needs "
          "[plug_geometry], [plug_operation], [plug_friction] and [plug_bulk_density].",
      .keys =
          {
              {"plug.model", ValueType::String, "-", std::string("darnell_mol"),
               Range::one_of({"darnell_mol", "tadmor_klein"}),
               "Darnell–Mol (isotropic stress), or Tadmor–Klein with the normal-stress ratios of "
               "[plug_stress_ratios]."},
              {"plug.flow_area", ValueType::String, "-", std::string("channel"),
               Range::one_of({"channel", "annulus"}),
               "Axial area carrying the plug: the channel (flights' volume removed, "
               "docs/plug-model.md eq 1.2) or the full annulus (textbook eq 1.1)."},
              {"plug.pressure_in", ValueType::Real, "Pa", std::nullopt, Range::open_closed(0, 1e12),
               "Plug pressure P1 at the inlet of the section (the hand-off, about 1 kPa)."},
              {.key = "plug.mass_flow",
               .type = ValueType::Real,
               .unit = "kg/s",
               .range = Range::open_closed(0, 1e3),
               .doc = "End condition: the mass flow G; the pressure profile follows. Give this or "
                      "pressure_out.",
               .optional = true},
              {.key = "plug.pressure_out",
               .type = ValueType::Real,
               .unit = "Pa",
               .range = Range::open_closed(0, 1e15),
               .doc = "End condition: the pressure at the end of the section; G follows by root "
                      "finding (= pressure_in: open discharge). Give this or mass_flow.",
               .optional = true},
              {"plug.max_pressure", ValueType::Real, "Pa", 1e9, Range::open_closed(0, 1e15),
               "Profiles reaching this pressure are refused (the plug would lock)."},
              {"plug.profile_points", ValueType::Integer, "", std::int64_t{101},
               Range::closed(2, 100000), "Output points along the section (profile.csv, .h5)."},
          },
      .checks = {check_plug},
  };
}

}  // namespace fz::coupling
