// What the force loop hands a rolling-resistance model for one contact (after the contact law has
// given the normal force). The model returns the torque on body i; the other body gets its
// opposite (a pure couple: no force, the pair's angular momentum is kept).
#pragma once
#include "dem/core/vec3.hpp"

namespace fz::dem {

struct RollingState {
  Vec3 n;        // unit normal from i towards the other body
  Vec3 w_rel;    // angular velocity of i minus that of the other body (a wall's: its spin) [rad/s]
  Real r_eff;    // rolling radius R_i R_j / (R_i + R_j), or R_i on a wall [m]
  Real normal;   // normal force magnitude from the contact law [N], >= 0
  Real mu_r;     // rolling friction coefficient of this pair of surfaces (dimensionless)
  Real inertia;  // reduced moment of inertia I_i I_j / (I_i + I_j), or I_i on a wall [kg m^2]
};

// The rolling part of w_rel: its component in the tangent plane. The twist about n is not rolling
// and is not resisted (as in Ai et al. 2011 and LIGGGHTS' default torsionTorque off).
inline Vec3 rolling_velocity(const RollingState& s) { return s.w_rel - s.n * s.n.dot(s.w_rel); }

}  // namespace fz::dem
