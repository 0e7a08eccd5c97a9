// What the force loop hands a contact law for one contact, and what the law hands back. The law
// sees only this: the same law serves particle-particle and particle-wall contacts.
#pragma once
#include "dem/core/vec3.hpp"

namespace fz::dem {

struct ContactState {
  Vec3 n;        // unit normal from particle i towards the other body
  Real overlap;  // R_i + R_j - |r_ij| (or R_i - gap for a wall) [m]; > 0 in contact
  Real m_eff;    // m_i m_j / (m_i + m_j), or m_i for a wall [kg]
  Vec3 v_rel;    // velocity of the other body's contact point relative to i's contact point [m/s]
  Real mu;       // Coulomb friction coefficient of this pair of surfaces
};

struct ContactResult {
  Vec3 force;       // total force on i [N]
  Vec3 tangential;  // its tangential part [N] (gives the torques)
  Real normal;      // magnitude of the normal force [N], >= 0
};

}  // namespace fz::dem
