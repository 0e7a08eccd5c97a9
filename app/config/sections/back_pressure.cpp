// [back_pressure]: an axial back pressure at the discharge end of the extruder scene, as a
// pressure zone just upstream of the open discharge (dem/boundaries/back_pressure.hpp,
// docs/coupling.md §2): the pellets in the zone share the force -P A, so the bed upstream feels
// a mean axial stress of about P while pellets still leave through the discharge.
#include <fmt/format.h>

#include "app/config/case.hpp"
#include "app/config/case_config.hpp"
#include "app/config/schema.hpp"

namespace fz::coupling {

// The zone sits in front of an open discharge of a screw, and fits inside it.
static void check_back_pressure(const Case& c, std::vector<std::string>& errors) {
  if (!c.declared("screw")) {
    errors.push_back(fmt::format(
        "{}: [back_pressure] needs the extruder scene: a [screw] with an open [discharge]",
        c.where("back_pressure")));
    return;
  }
  if (c.declared("periodic") || !c.declared("discharge") ||
      c.text("discharge.type") != "open") {
    errors.push_back(fmt::format(
        "{}: [back_pressure] needs [discharge] type = \"open\" (got {}): the zone holds the bed "
        "back while pellets leave through the open end; a closed end or a periodic section has "
        "no throughput to keep",
        c.where("back_pressure"),
        c.declared("periodic")   ? "[periodic]"
        : c.declared("discharge") ? fmt::format("type = \"{}\" at {}", c.text("discharge.type"),
                                                c.where("discharge.type"))
                                  : std::string("no [discharge]")));
    return;
  }
  if (!c.has("back_pressure.zone_length") || !c.has("screw.length")) return;
  const double ell = c.real("back_pressure.zone_length"), len = c.real("screw.length");
  if (!(ell < len))
    errors.push_back(fmt::format(
        "{}: back_pressure.zone_length = {} m must be below screw.length = {} m (allowed "
        "range: [particles.diameter, screw.length))",
        c.where("back_pressure.zone_length"), ell, len));
  if (c.declared("particles") && c.has("particles.diameter") &&
      !(ell >= c.real("particles.diameter")))
    errors.push_back(fmt::format(
        "{}: back_pressure.zone_length = {} m is shorter than one pellet (particles.diameter = "
        "{} m; allowed range: [particles.diameter, screw.length), a few diameters recommended)",
        c.where("back_pressure.zone_length"), ell, c.real("particles.diameter")));
}

SectionSpec back_pressure_section() {
  return {
      .name = "back_pressure",
      .optional = true,
      .doc = "Axial back pressure at the open discharge of the extruder scene: the pellets in a "
             "zone of length zone_length upstream of x = screw.length share the force -P A "
             "(A the channel's free axial area). Needs [screw] with [discharge] type = \"open\". "
             "docs/coupling.md.",
      .keys =
          {
              {"back_pressure.pressure", ValueType::Real, "Pa", std::nullopt,
               Range::closed(0, 1e8),
               "Back pressure P (two-way coupling: the first iteration's; later ones come from "
               "the plug model). Mind the contact stiffness: docs/coupling.md §2.3."},
              {.key = "back_pressure.zone_length",
               .type = ValueType::Real,
               .unit = "m",
               .range = Range::above(0),
               .doc = "Axial length of the pressure zone just upstream of the discharge (left "
                      "out: 4 particles.diameter). A few pellet diameters, so that it holds many "
                      "pellets.",
               .optional = true},
              {"back_pressure.ramp_time", ValueType::Real, "s", 0.1, Range::closed(0, 1e3),
               "P rises linearly from 0 (or from the previous value) over this time, so that the "
               "bed is not hit by a shock (0: at once)."},
              {"back_pressure.share", ValueType::String, "-", std::string("projected_area"),
               Range::one_of({"projected_area", "equal"}),
               "How the pellets in the zone share -P A: by projected area (r_i^2 / sum r^2) or "
               "equally. The sum is P A exactly either way."},
          },
      .checks = {check_back_pressure},
  };
}

// The section as the application reads it (app/config/case_config.hpp).
BackPressureConfig read_back_pressure(const Case& c) {
  BackPressureConfig b;
  b.pressure = c.real("back_pressure.pressure");
  if (c.has("back_pressure.zone_length")) b.zone_length = c.real("back_pressure.zone_length");
  b.ramp_time = c.real("back_pressure.ramp_time");
  b.share = c.text("back_pressure.share") == "equal"
                ? dem::BackPressureParams::Share::equal
                : dem::BackPressureParams::Share::projected_area;
  return b;
}

}  // namespace fz::coupling
