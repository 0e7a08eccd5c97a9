// Darnell–Mol (1956) solids conveying with isotropic plug stress (docs/plug-model.md §3–4): the
// balance coefficients K, M0, B, the logarithmic pressure gradient A(theta) of eq (1.7), and the
// open-discharge conveying angle theta0 (A(theta0) = 0) by GSL root finding.
#pragma once

#include "plug/gsl_root.hpp"
#include "plug/tadmor_klein.hpp"

namespace fz::plug {

// K, M0, B with K_b = K_s = K_f = 1 (docs/plug-model.md eq (1.6)).
BalanceCoefficients darnell_mol_coefficients(const CrossSection& c, double f_b,
                                             double f_s) noexcept;

// A(theta) = (1/P) dP/dzbar = (cos theta - K sin theta - M0) / B   [1/m],
// docs/plug-model.md eq (1.7).
double pressure_log_gradient(double theta, const BalanceCoefficients& k) noexcept;

// Open-discharge angle theta0 (cos theta0 = K sin theta0 + M0). InputError if M0 >= 1 (no
// conveying with non-falling pressure: the message gives the limit on f_b for these f_s, ratios).
double open_discharge_angle(const BalanceCoefficients& k, double f_b,
                            const RootOptions& options = {});

}  // namespace fz::plug
