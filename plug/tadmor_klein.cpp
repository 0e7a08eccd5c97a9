// Anisotropic plug-element balances (Darnell & Mol 1956, Tadmor & Klein 1970, with Schneider's
// 1969 wall stress ratios); derivation in docs/plug-model.md §3. Per unit axial length dl:
// dz_b = dl/sin(theta_b), dzbar = dl/sin(thetabar), dz_s = dl/sin(theta_s).
#include "plug/tadmor_klein.hpp"

#include <cmath>
#include <sstream>

#include "plug/errors.hpp"

namespace fz::plug {

void StressRatios::validate() const {
  const double v[3] = {barrel, root, flight};
  const char* names[3] = {"stress_ratio_barrel", "stress_ratio_root", "stress_ratio_flight"};
  for (int i = 0; i < 3; ++i) {
    if (!(v[i] > 0.0 && v[i] <= 10.0)) {
      std::ostringstream m;
      m << names[i] << " = " << v[i] << " must be in (0, 10]";
      throw InputError(m.str());
    }
  }
}

BalanceCoefficients balance_coefficients(const CrossSection& c, double f_b, double f_s,
                                         const StressRatios& k) noexcept {
  BalanceCoefficients r;
  const double tb = c.helix_barrel, tm = c.helix_mean, ts = c.helix_root;
  const double denom = std::cos(tm) - f_s * std::sin(tm);
  if (!(denom > 0.0) || !(f_b > 0.0)) return r;
  const double Dm_Db = c.mean_diameter / c.barrel_diameter;
  const double Ds_Db = c.root_diameter / c.barrel_diameter;
  // docs/plug-model.md eq (1.6):
  // K = (Dbar/D_b)(sin thetabar + f_s cos thetabar)/(cos thetabar - f_s sin thetabar)
  r.K = Dm_Db * (std::sin(tm) + f_s * std::cos(tm)) / denom;
  const double arm_m = r.K + Dm_Db / std::tan(tm);  // K + (Dbar/D_b) cot thetabar
  const double arm_s = r.K + Ds_Db / std::tan(ts);  // K + (D_s/D_b) cot theta_s
  const double fr = f_s / f_b;
  // Schneider's stress ratios (docs/plug-model.md §3; K_i = 1 gives Darnell–Mol's M0):
  // M0 = (K_f/K_b) 2 (H/W_b)(f_s/f_b) sin theta_b arm_m + (K_s/K_b)(W_s/W_b)(f_s/f_b) sin theta_b arm_s
  r.M0 = (k.flight / k.barrel) * 2.0 * (c.depth / c.width_barrel) * fr * std::sin(tb) * arm_m +
         (k.root / k.barrel) * (c.width_root / c.width_barrel) * fr * std::sin(tb) * arm_s;
  // docs/plug-model.md §3: B = (1/K_b)(Wbar/W_b)(H/f_b) sin theta_b arm_m
  r.B = (1.0 / k.barrel) * (c.width_mean / c.width_barrel) * (c.depth / f_b) * std::sin(tb) * arm_m;
  r.valid = std::isfinite(r.K) && std::isfinite(r.M0) && std::isfinite(r.B) && r.B > 0.0;
  return r;
}

ElementResidual element_balance(const CrossSection& c, double f_b, double f_s,
                                const StressRatios& k, double theta, double Fs, double P,
                                double dP_dzbar) noexcept {
  const double tb = c.helix_barrel, tm = c.helix_mean, ts = c.helix_root;
  // Element forces per unit axial length (docs/plug-model.md §3; Darnell & Mol 1956, Tadmor &
  // Klein 1970)
  const double F1 = f_b * k.barrel * P * c.width_barrel / std::sin(tb);  // barrel friction
  const double F2 = f_s * k.root * P * c.width_root / std::sin(ts);      // root friction
  const double F56 = f_s * (2.0 * k.flight * P * c.depth / std::sin(tm) + Fs);  // flank friction
  const double F7 = c.depth * c.width_mean * dP_dzbar / std::sin(tm);   // end-face pressure
  ElementResidual r;
  // docs/plug-model.md eq (1.4):
  // -F1 sin(theta) - F2 sin(theta_s) - (F5+F6+F7) sin(thetabar) + F* cos(thetabar) = 0
  r.axial_force = -F1 * std::sin(theta) - F2 * std::sin(ts) - (F56 + F7) * std::sin(tm) +
                  Fs * std::cos(tm);
  // docs/plug-model.md eq (1.5), halved arms:
  // F1 cos(theta) D_b - F2 cos(theta_s) D_s - (F5+F6+F7) cos(thetabar) Dbar - F* sin(thetabar) Dbar = 0
  r.torque = 0.5 * (F1 * std::cos(theta) * c.barrel_diameter -
                    F2 * std::cos(ts) * c.root_diameter -
                    (F56 + F7) * std::cos(tm) * c.mean_diameter -
                    Fs * std::sin(tm) * c.mean_diameter);
  return r;
}

double screw_torque_per_length(const CrossSection& c, double f_b, const StressRatios& k,
                               double theta, double P, double dP_dzbar) noexcept {
  const double F1 = f_b * k.barrel * P * c.width_barrel / std::sin(c.helix_barrel);
  const double F7 = c.depth * c.width_mean * dP_dzbar / std::sin(c.helix_mean);
  // docs/plug-model.md eq (1.5) rearranged:
  // screw-side torque = F1 cos(theta) D_b/2 - F7 cos(thetabar) Dbar/2
  return static_cast<double>(c.flights) * 0.5 *
         (F1 * std::cos(theta) * c.barrel_diameter -
          F7 * std::cos(c.helix_mean) * c.mean_diameter);
}

}  // namespace fz::plug
