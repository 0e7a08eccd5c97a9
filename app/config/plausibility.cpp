// Unit-slip warnings for a valid case (plausibility.hpp).
#include "app/config/plausibility.hpp"

#include <fmt/format.h>

namespace fz::coupling {
namespace {

// A length key whose plausible values lie in [lo, hi] metres; a value 1000 times that is most
// likely millimetres.
struct LengthKey {
  const char* key;
  double lo, hi;
  const char* what;
};

constexpr LengthKey kLengths[] = {
    {"particles.diameter", 1e-4, 0.05, "pellets are millimetres across"},
    {"barrel.diameter", 5e-3, 1.0, "extruder barrels are 5 mm to 1 m across"},
    {"screw.channel_depth", 5e-4, 0.2, "screw channels are millimetres to centimetres deep"},
    {"screw.lead", 1e-3, 2.0, "screw leads are of the order of the barrel diameter"},
    {"screw.flight_thickness", 1e-4, 0.2, "flights are millimetres thick"},
    {"hopper.length", 1e-3, 2.0, "feed openings are of the order of the barrel diameter"},
    {"hopper.width", 1e-3, 2.0, "feed openings are of the order of the barrel diameter"},
};

}  // namespace

std::vector<std::string> unit_slip_warnings(const Case& c) {
  std::vector<std::string> w;
  for (const auto& k : kLengths) {
    if (!c.has(k.key)) continue;
    const double v = c.real(k.key);
    if (v > k.hi && v / 1000 >= k.lo && v / 1000 <= k.hi)
      w.push_back(fmt::format("{}: {} = {} m is implausible ({}); lengths are in metres: did you "
                              "mean {} ({} mm)?",
                              c.where(k.key), k.key, v, k.what, v / 1000, v));
  }
  if (c.has("particles.density")) {
    const double rho = c.real("particles.density");
    if (rho < 50 && rho * 1000 >= 300 && rho * 1000 <= 3000)
      w.push_back(fmt::format("{}: particles.density = {} kg/m^3 is implausible for a polymer "
                              "pellet (about 900-1500 kg/m^3); densities are in kg/m^3: did you "
                              "mean {} ({} g/cm^3)?",
                              c.where("particles.density"), rho, rho * 1000, rho));
  }
  return w;
}

}  // namespace fz::coupling
