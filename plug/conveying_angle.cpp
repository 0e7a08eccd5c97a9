// Plug kinematics and the conveying-angle root (docs/plug-model.md §2, §3).
#include "plug/conveying_angle.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "plug/errors.hpp"

namespace fz::plug {

double displacement_fraction(double theta, double tb) noexcept {
  // docs/plug-model.md §2 (re-derived):
  // V_axial/V_b = tan(theta) tan(theta_b)/(tan(theta)+tan(theta_b))
  return std::sin(theta) * std::sin(tb) / std::sin(theta + tb);
}

double angle_from_fraction(double F, double tb) noexcept {
  // docs/plug-model.md §2 (inverse): tan(theta) = F tan(theta_b) / (tan(theta_b) - F)
  const double t = std::tan(tb);
  return std::atan2(F * t, t - F);
}

double downchannel_velocity_at_barrel(double theta, double tb, double V_b) noexcept {
  // docs/plug-model.md §2: V_pl = V_b tan(theta) / (sin(theta_b) + tan(theta) cos(theta_b))
  return V_b * std::sin(theta) / std::sin(theta + tb);
}

double conveying_angle_closed_form(double K, double M) noexcept {
  // docs/plug-model.md §3, solution of eq (1.6):
  // theta = acos(M/R) - delta, R = sqrt(1+K^2), delta = atan K
  return std::acos(M / std::sqrt(1.0 + K * K)) - std::atan(K);
}

double solve_conveying_angle(double K, double M, const RootOptions& options) {
  constexpr double half_pi = 0.5 * std::numbers::pi;
  if (!(K > 0.0) || !std::isfinite(K) || !std::isfinite(M)) {
    std::ostringstream m;
    m << "conveying angle: balance coefficients K = " << K << ", M = " << M
      << " are not finite with K > 0";
    throw InputError(m.str());
  }
  // g(0) = 1 - M, g(pi/2) = -K - M; g' = -sin - K cos < 0 on [0, pi/2].
  if (!(M < 1.0)) {
    std::ostringstream m;
    m << "no conveying angle in (0, 90 deg): M = " << M
      << " >= 1 (the screw-side friction and/or the requested pressure rise exceed what barrel "
         "friction can drive; limit M < 1)";
    throw InputError(m.str());
  }
  if (!(M > -K)) {
    std::ostringstream m;
    m << "no conveying angle in (0, 90 deg): M = " << M << " <= -K = " << -K
      << " (pressure falls faster than even positive displacement allows; limit M > -K)";
    throw InputError(m.str());
  }
  BrentRoot root;
  // docs/plug-model.md eq (1.6): cos(theta) - K sin(theta) - M = 0
  return root.solve([K, M](double th) { return std::cos(th) - K * std::sin(th) - M; }, 0.0,
                    half_pi, options, "conveying angle cos(theta) = K sin(theta) + M");
}

}  // namespace fz::plug
