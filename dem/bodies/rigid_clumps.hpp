// Rigid clumps of overlapping spheres: the store of rigid bodies whose member spheres live in the
// particle store (dem/core/particles.hpp) and take part in contacts there, and the free-rotation
// step that turns a body's orientation.
//
// Each body: centre of mass x, velocity v, orientation q (body -> lab), angular momentum L (lab
// frame), mass, principal moments of inertia I (the body frame is the principal frame), the force
// and the torque about the centre of mass summed from its members, and its members: stable ids,
// body-frame offsets, and a periodic shift along x (a member is placed at x + R(q) b + shift).
//
// Rotation (rotate_free): the symmetric splitting of the free rigid body into exact rotations
// about the body axes, 1(h/2) 2(h/2) 3(h) 2(h/2) 1(h/2) (Dullweber, Leimkuhler & McLachlan, J.
// Chem. Phys. 107 (1997) 5840; the NO_SQUISH scheme of Miller et al., J. Chem. Phys. 116 (2002)
// 8649): symplectic and time-reversible, so a torque-free body's energy error stays bounded
// (O(h^2), no drift) and its lab angular momentum is kept exactly (to rounding). Torques enter as
// half kicks of L, as forces enter half kicks of v.
#pragma once
#include <cstdint>
#include <vector>

#include "dem/core/clump_shape.hpp"
#include "dem/core/particles.hpp"

namespace fz::dem {

struct RigidClumps {
  std::vector<Vec3> x, v, L, f, tq;
  std::vector<Quat> q;
  std::vector<Real> mass;
  std::vector<Vec3> inertia;               // principal moments [kg m^2]
  std::vector<std::uint32_t> first{0};     // members of body k: slots [first[k], first[k+1])
  std::vector<ParticleId> member_id;
  std::vector<Vec3> member_offset;         // body frame [m]
  std::vector<Real> member_shift;          // periodic shift along x [m]

  std::size_t size() const { return x.size(); }
  std::size_t members() const { return member_id.size(); }

  void add(const Vec3& x0, const Vec3& v0, const Quat& q0, const Vec3& omega, Real m,
           const Vec3& principal, const std::vector<ParticleId>& ids,
           const std::vector<Vec3>& offsets);
  // Removes body k and its member slots (the particles are the caller's to remove).
  void remove(std::size_t k);

  Vec3 omega(std::size_t k) const;  // angular velocity, lab frame [rad/s]
  Real kinetic_energy(std::size_t k) const;  // translational + rotational [J]
};

// Angular velocity (lab) of a body with orientation q, lab angular momentum L and principal
// moments I: R diag(1/I) R^T L.
Vec3 body_omega(const Quat& q, const Vec3& L, const Vec3& I);

// Turns q over a time h under no torque (L fixed in the lab), by the splitting above.
void rotate_free(Quat& q, const Vec3& L, const Vec3& I, Real h);

// A rotation drawn uniformly from SO(3), from three uniforms in [0, 1) (Shoemake, Graphics Gems
// III, 1992).
Quat uniform_rotation(Real u1, Real u2, Real u3);

}  // namespace fz::dem
