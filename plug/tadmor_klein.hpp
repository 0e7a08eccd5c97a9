// Force and torque balance on a plug element with anisotropic wall stresses: the Tadmor–Klein
// differential element (Tadmor & Klein 1970; docs/plug-model.md §3) generalised with
// normal-stress ratios K_b, K_s, K_f on barrel, root and flights relative to the down-channel
// stress P (Schneider 1969). Darnell–Mol is the special case K_b = K_s = K_f = 1.
// Provides (i) the raw axial-force and torque residuals of eqs (1.4)/(1.5) with the unknown
// flight force F*, used to check the eliminated form, and (ii) the coefficients K, M0, B of the
// eliminated relation cos(theta) - K sin(theta) = M0 + B (1/P) dP/dzbar.
#pragma once

#include "plug/channel_geometry.hpp"

namespace fz::plug {

// Normal stress on each wall = ratio * P (P the down-channel stress). All 1: isotropic (Darnell–Mol).
struct StressRatios {
  double barrel = 1.0;  // K_b
  double root = 1.0;    // K_s
  double flight = 1.0;  // K_f
  void validate() const;  // each finite and in (0, 10]; InputError otherwise
};

// Coefficients of cos(theta) - K sin(theta) = M0 + B (1/P) dP/dzbar (zbar at the mean diameter).
struct BalanceCoefficients {
  double K = 0.0;   // [-]
  double M0 = 0.0;  // [-]
  double B = 0.0;   // [m]
  bool valid = false;  // false when the flights lock: cos(thetabar) - f_s sin(thetabar) <= 0
};

BalanceCoefficients balance_coefficients(const CrossSection& c, double f_b, double f_s,
                                         const StressRatios& k) noexcept;

// Residuals of the axial force balance (1.4) and the torque balance (1.5) per unit axial length
// of one channel, for conveying angle theta, extra flight force F* (per unit axial length),
// pressure P and its down-channel gradient dP/dzbar. Both vanish at the physical solution.
struct ElementResidual {
  double axial_force;  // [N/m]
  double torque;       // [N m/m]
};
ElementResidual element_balance(const CrossSection& c, double f_b, double f_s,
                                const StressRatios& k, double theta, double flight_force,
                                double P, double dP_dzbar) noexcept;

// Torque the plug exerts on the screw per unit axial length, all p channels [N m / m]:
// barrel-friction torque minus the end-face pressure term (torque balance (1.5) rearranged).
double screw_torque_per_length(const CrossSection& c, double f_b, const StressRatios& k,
                               double theta, double P, double dP_dzbar) noexcept;

}  // namespace fz::plug
