// The particle store: one array per property (structure of arrays), SI units. Array indices change
// when particles are removed or re-sorted; the stable id of a particle never does.
#pragma once
#include <cstdint>
#include <vector>

#include "dem/core/vec3.hpp"

namespace fz::dem {

using ParticleId = std::uint64_t;

struct Particles {
  std::vector<Vec3> x;      // centre position [m]
  std::vector<Vec3> v;      // velocity [m/s]
  std::vector<Vec3> w;      // angular velocity [rad/s]
  std::vector<Vec3> f;      // force [N]
  std::vector<Vec3> tq;     // torque [N m]
  std::vector<Real> radius; // [m]
  std::vector<Real> mass;   // [kg]
  std::vector<Real> inv_mass;     // [1/kg]
  std::vector<Real> inv_inertia;  // solid sphere, 1 / (2/5 m R^2) [1/(kg m^2)]
  std::vector<ParticleId> id;

  std::size_t size() const { return x.size(); }

  // Appends a solid sphere of the given radius [m] and density [kg/m^3].
  void add(ParticleId pid, const Vec3& pos, const Vec3& vel, Real r, Real density);

  // Removes the particle at index k by moving the last one into its place.
  void remove(std::size_t k);

  // Reorders every array so that new index k holds the particle that was at order[k].
  void permute(const std::vector<std::size_t>& order);

  void reserve(std::size_t n);
  Real kinetic_energy() const;  // translational + rotational [J]
  Real max_radius() const;
  Real min_mass() const;
};

}  // namespace fz::dem
