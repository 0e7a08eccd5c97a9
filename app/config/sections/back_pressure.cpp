// [back_pressure]: an axial back pressure at the discharge end of the extruder scene
// (docs/coupling.md §2): by default a stress-controlled plate past the screw's tip acting through
// contacts (app/scene/back_pressure_wall.hpp), or a pressure zone of body forces just upstream of
// the open discharge (dem/boundaries/back_pressure.hpp). Also the stiffness check: the contact
// spring must carry the largest pressure the case states at a small overlap.
#include <fmt/format.h>

#include "app/config/case.hpp"
#include "app/config/case_config.hpp"
#include "app/config/schema.hpp"

namespace fz::coupling {

// Static overlap over diameter of a bed of Z = 6 contacts per pellet at packing 0.55 under a
// mean stress P with a linear spring k (Love–Weber P = Z φ F / (π d²), δ = F / k): the same
// estimate `feedzone check` prints (app/run/dry_run.hpp).
static double overlap_fraction(double P, double d, double k) {
  return 3.141592653589793 * P * d / (k * 6 * 0.55);
}

// The spring must carry the largest pressure the case will see with a small static overlap:
// δ/d = π P d / (k Z φ) (Love–Weber, as app/run/dry_run.hpp: Z = 6, φ = 0.55) at P =
// back_pressure.max_pressure (left out: back_pressure.pressure), at most back_pressure.max_overlap.
// Past that, packing and coordination are those of the spring, not of rigid pellets
// (docs/coupling.md §2.3).
static void check_stiffness(const Case& c, std::vector<std::string>& errors) {
  if (!c.has("contact.stiffness") || !c.has("particles.diameter") ||
      !c.has("back_pressure.pressure"))
    return;
  const bool stated = c.has("back_pressure.max_pressure");
  const double P = stated ? c.real("back_pressure.max_pressure") : c.real("back_pressure.pressure");
  const double k = c.real("contact.stiffness"), d = c.real("particles.diameter");
  const double bound = c.real("back_pressure.max_overlap");
  const double overlap = overlap_fraction(P, d, k);
  if (overlap <= bound) return;
  const double k_needed = overlap_fraction(P, d, 1.0) / bound;
  // A time step the case gives must shrink with the stiffer spring; an automatic one (run.dt = 0)
  // follows it by itself.
  const bool dt_given = c.has("run.dt") && c.real("run.dt") > 0;
  errors.push_back(fmt::format(
      "{}: contact.stiffness = {} N/m ({}) cannot carry {} = {} Pa: the static overlap would be "
      "{:.3g} % of particles.diameter = {} m (pi P d / (k Z phi), Z = 6, phi = 0.55), above "
      "back_pressure.max_overlap = {:.3g} %. Raise contact.stiffness to at least {:.4g} N/m ({}), "
      "or lower {}, or allow a larger back_pressure.max_overlap "
      "(allowed range (0, 0.5]) (docs/coupling.md §2.3)",
      c.where(stated ? "back_pressure.max_pressure" : "back_pressure.pressure"), k,
      c.where("contact.stiffness"),
      stated ? "back_pressure.max_pressure" : "back_pressure.pressure (the largest pressure; "
                                              "back_pressure.max_pressure left out)",
      P, 100 * overlap, d, 100 * bound, k_needed,
      dt_given ? "and shrink run.dt as k^-1/2" : "the automatic run.dt follows it as k^-1/2",
      stated ? "back_pressure.max_pressure" : "back_pressure.pressure"));
}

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
  check_stiffness(c, errors);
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
      .doc = "Axial back pressure at the open discharge of the extruder scene. boundary = "
             "\"wall\" (default): a plate past the screw's tip whose position follows a force "
             "controller holding P A (A the annulus), a relief valve through whose gap the "
             "pellets leave; \"zone\": the pellets in a zone of length zone_length upstream of "
             "x = screw.length share the body force -P A. Needs [screw] with [discharge] type = "
             "\"open\". The contact spring must carry max_pressure. docs/coupling.md §2.",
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
              {"back_pressure.boundary", ValueType::String, "-", std::string("wall"),
               Range::one_of({"wall", "zone"}),
               "How the pressure acts: \"wall\", a stress-controlled plate past the tip acting "
               "through contacts (the throughput is what leaves through its gap); \"zone\", "
               "body forces on the pellets of the last zone_length (the earlier model, kept for "
               "comparison: it does not compact the bed, docs/coupling.md §2.2)."},
              {.key = "back_pressure.max_pressure",
               .type = ValueType::Real,
               .unit = "Pa",
               .range = Range::closed(0, 1e9),
               .doc = "The largest pressure the run will see (left out: pressure). The case is "
                      "refused when contact.stiffness would overlap by more than max_overlap "
                      "at it. A two-way run whose plug asks for more should state it.",
               .optional = true},
              {"back_pressure.max_overlap", ValueType::Real, "1", 0.01, Range::open_closed(0, 0.5),
               "Bound on the static overlap pi P d / (k Z phi) over particles.diameter at "
               "max_pressure (Z = 6, phi = 0.55): 1 % keeps packing and coordination those of "
               "rigid pellets."},
              {.key = "back_pressure.gain",
               .type = ValueType::Real,
               .unit = "m/s",
               .def = 0.2,
               .range = Range::open_closed(0, 100),
               .doc = "Plate controller: speed per unit relative force error, k_p in u' = k_p e "
                      "+ k_i int e dt, e = (F - P A) / (P A). Settles in about P A / (K_b k_p), "
                      "K_b the bed's stiffness.",
               .only_when = Condition{"boundary", {"wall"}}},
              {.key = "back_pressure.integral_gain",
               .type = ValueType::Real,
               .unit = "m/s^2",
               .def = 20.0,
               .range = Range::closed(0, 1e5),
               .doc = "Plate controller: k_i (removes the lag behind a bed that moves steadily).",
               .only_when = Condition{"boundary", {"wall"}}},
              {.key = "back_pressure.max_speed",
               .type = ValueType::Real,
               .unit = "m/s",
               .def = 0.05,
               .range = Range::open_closed(0, 10),
               .doc = "Plate controller: speed cap.",
               .only_when = Condition{"boundary", {"wall"}}},
              {.key = "back_pressure.max_opening",
               .type = ValueType::Real,
               .unit = "m",
               .range = Range::above(0),
               .doc = "Widest gap between the screw's tip and the plate (left out: 4 "
                      "particles.diameter; the closest is 1 diameter). A plate held there is wide open: the screw cannot "
                      "push P A (summary: back_pressure.wide_open_fraction).",
               .only_when = Condition{"boundary", {"wall"}},
               .optional = true},
              {.key = "back_pressure.plate_friction",
               .type = ValueType::Real,
               .unit = "1",
               .def = 0.28,
               .range = Range::closed(0, 10),
               .doc = "Pellet-plate friction coefficient (default: the seed's barrel).",
               .only_when = Condition{"boundary", {"wall"}}},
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
  b.boundary = c.text("back_pressure.boundary") == "zone" ? BackPressureConfig::Boundary::zone
                                                          : BackPressureConfig::Boundary::wall;
  if (c.has("back_pressure.max_pressure")) b.max_pressure = c.real("back_pressure.max_pressure");
  b.max_overlap = c.real("back_pressure.max_overlap");
  if (b.boundary == BackPressureConfig::Boundary::wall) {
    b.gain = c.real("back_pressure.gain");
    b.integral_gain = c.real("back_pressure.integral_gain");
    b.max_speed = c.real("back_pressure.max_speed");
    if (c.has("back_pressure.max_opening")) b.max_opening = c.real("back_pressure.max_opening");
    b.plate_friction = c.real("back_pressure.plate_friction");
  }
  return b;
}

}  // namespace fz::coupling
