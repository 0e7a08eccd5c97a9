// Darnell–Mol coefficients, pressure gradient and open-discharge angle (docs/plug-model.md §3–4).
#include "plug/darnell_mol.hpp"

#include <cmath>
#include <sstream>

#include "plug/conveying_angle.hpp"
#include "plug/errors.hpp"

namespace fz::plug {

BalanceCoefficients darnell_mol_coefficients(const CrossSection& c, double f_b,
                                             double f_s) noexcept {
  return balance_coefficients(c, f_b, f_s, StressRatios{});
}

double pressure_log_gradient(double theta, const BalanceCoefficients& k) noexcept {
  // docs/plug-model.md eq (1.7): A = [cos theta - K sin theta - M0] / B
  return (std::cos(theta) - k.K * std::sin(theta) - k.M0) / k.B;
}

double open_discharge_angle(const BalanceCoefficients& k, double f_b, const RootOptions& options) {
  if (!k.valid) {
    throw InputError(
        "screw_friction: flights lock (cos(thetabar) - f_s sin(thetabar) <= 0, limit f_s < "
        "cot(thetabar)), or barrel_friction <= 0");
  }
  if (!(k.M0 < 1.0)) {
    // M0 is proportional to 1/f_b at fixed f_s: M0 < 1 needs f_b > f_b * M0.
    std::ostringstream m;
    m << "no open-discharge conveying angle in (0, 90 deg): M0 = " << k.M0
      << " >= 1, screw-side friction wins (barrel_friction f_b = " << f_b
      << " must exceed f_b*M0 = " << f_b * k.M0 << " for these screw friction and geometry)";
    throw InputError(m.str());
  }
  return solve_conveying_angle(k.K, k.M0, options);
}

}  // namespace fz::plug
