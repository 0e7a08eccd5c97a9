// Channel cross-section quantities (docs/plug-model.md §1) and the geometry checks.
#include "plug/channel_geometry.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "plug/errors.hpp"

namespace fz::plug {

CrossSection cross_section(double D_b, double H, double L, double e, int p,
                           FlowArea area) noexcept {
  constexpr double pi = std::numbers::pi;
  CrossSection c{};
  c.barrel_diameter = D_b;
  c.depth = H;
  c.mean_diameter = D_b - H;        // docs/plug-model.md §1: Dbar = D_b - H
  c.root_diameter = D_b - 2.0 * H;  // docs/plug-model.md §1: D_s = D_b - 2H
  // docs/plug-model.md §1: tan theta(D) = L / (pi D)
  c.helix_barrel = std::atan(L / (pi * D_b));
  c.helix_mean = std::atan(L / (pi * c.mean_diameter));
  c.helix_root = std::atan(L / (pi * c.root_diameter));
  // docs/plug-model.md §1: W(D) = (L/p) cos theta(D) - e
  const double lp = L / static_cast<double>(p);
  c.width_barrel = lp * std::cos(c.helix_barrel) - e;
  c.width_mean = lp * std::cos(c.helix_mean) - e;
  c.width_root = lp * std::cos(c.helix_root) - e;
  // docs/plug-model.md eq (1.1): annulus pi*Dbar*H; eq (1.2): minus p*e*H/sin(thetabar) (flights)
  const double annulus = pi * c.mean_diameter * H;
  c.flow_area = area == FlowArea::annulus
                    ? annulus
                    : annulus - static_cast<double>(p) * e * H / std::sin(c.helix_mean);
  c.lead = L;
  c.flights = p;
  return c;
}

CrossSection ScrewGeometry::at(double l) const noexcept {
  return cross_section(barrel_diameter, depth(l), lead, flight_width, flights, flow_area);
}

namespace {
void require_positive(double v, const char* name, const char* unit) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    std::ostringstream m;
    m << name << " = " << v << " " << unit << " must be finite and > 0";
    throw InputError(m.str());
  }
}
}  // namespace

void ScrewGeometry::validate() const {
  require_positive(barrel_diameter, "barrel_diameter", "m");
  require_positive(lead, "lead", "m");
  require_positive(length, "length", "m");
  if (!(flight_width >= 0.0) || !std::isfinite(flight_width)) {
    throw InputError("flight_width must be finite and >= 0 m");
  }
  if (flights < 1) throw InputError("flights must be >= 1");
  std::ostringstream lim;
  lim << "0 < H < D_b/2 = " << 0.5 * barrel_diameter << " m";
  depth.require_range(0.0, 0.5 * barrel_diameter, lim.str());
  for (double H : depth.y()) {
    if (!(H > 0.0) || !(H < 0.5 * barrel_diameter)) {
      std::ostringstream m;
      m << depth.name() << " = " << H << " m violates " << lim.str();
      throw InputError(m.str());
    }
    const CrossSection c = cross_section(barrel_diameter, H, lead, flight_width, flights, flow_area);
    // W_s is the narrowest width (theta_s > thetabar > theta_b); it must stay open.
    if (!(c.width_root > 0.0) || !(c.flow_area > 0.0)) {
      std::ostringstream m;
      m << "flight_width = " << flight_width << " m leaves no channel at the root for depth "
        << H << " m (limit: e < (L/p) cos theta_s = "
        << lead / flights * std::cos(c.helix_root) << " m)";
      throw InputError(m.str());
    }
  }
}

}  // namespace fz::plug
