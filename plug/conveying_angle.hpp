// Kinematics of the solid plug and the conveying angle theta (docs/plug-model.md §2): theta is the
// angle between the barrel velocity and the barrel's velocity relative to the plug. Gives the
// axial and down-channel plug velocities, the output fraction F(theta), its inverse, and theta
// from the balance relation cos(theta) = K sin(theta) + M (eq (1.6)) by GSL root finding with a
// bracket and a clear failure, plus the closed form used to cross-check it.
#pragma once

#include "plug/gsl_root.hpp"

namespace fz::plug {

// F(theta) = tan(theta) tan(theta_b) / (tan(theta) + tan(theta_b)) written as
// sin(theta) sin(theta_b) / sin(theta + theta_b), finite on [0, pi/2]; V_axial = V_b F.
double displacement_fraction(double theta, double helix_barrel) noexcept;
// Inverse of displacement_fraction for 0 <= F <= tan(theta_b); returns theta in [0, pi/2].
double angle_from_fraction(double F, double helix_barrel) noexcept;
// Plug velocity along the down-channel direction at the barrel, V_b sin(theta)/sin(theta+theta_b).
double downchannel_velocity_at_barrel(double theta, double helix_barrel,
                                      double barrel_speed) noexcept;

// theta in (0, pi/2) solving cos(theta) = K sin(theta) + M by GSL Brent on the bracket
// (0, pi/2). A root exists iff -K < M < 1 (the left side minus the right decreases
// monotonically for K > 0); otherwise InputError naming the condition and the limit.
double solve_conveying_angle(double K, double M, const RootOptions& options = {});
// Closed form of the same: theta = acos(M / sqrt(1+K^2)) - atan(K) (docs/plug-model.md §3).
double conveying_angle_closed_form(double K, double M) noexcept;

}  // namespace fz::plug
