// Particle store operations: add, remove, reorder, and whole-store sums.
#include "dem/core/particles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace fz::dem {

void Particles::add(ParticleId pid, const Vec3& pos, const Vec3& vel, Real r, Real density) {
  const Real m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  x.push_back(pos);
  v.push_back(vel);
  w.push_back(Vec3::Zero());
  f.push_back(Vec3::Zero());
  tq.push_back(Vec3::Zero());
  radius.push_back(r);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / (0.4 * m * r * r));
  id.push_back(pid);
}

namespace {
template <class T>
void move_last_into(std::vector<T>& a, std::size_t k) {
  a[k] = a.back();
  a.pop_back();
}
template <class T>
void apply_order(std::vector<T>& a, const std::vector<std::size_t>& order, std::vector<T>& scratch) {
  scratch.resize(a.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = a[order[k]];
  a.swap(scratch);
}
}  // namespace

void Particles::remove(std::size_t k) {
  move_last_into(x, k);
  move_last_into(v, k);
  move_last_into(w, k);
  move_last_into(f, k);
  move_last_into(tq, k);
  move_last_into(radius, k);
  move_last_into(mass, k);
  move_last_into(inv_mass, k);
  move_last_into(inv_inertia, k);
  move_last_into(id, k);
}

void Particles::permute(const std::vector<std::size_t>& order) {
  std::vector<Vec3> s3;
  std::vector<Real> s1;
  std::vector<ParticleId> si;
  apply_order(x, order, s3);
  apply_order(v, order, s3);
  apply_order(w, order, s3);
  apply_order(f, order, s3);
  apply_order(tq, order, s3);
  apply_order(radius, order, s1);
  apply_order(mass, order, s1);
  apply_order(inv_mass, order, s1);
  apply_order(inv_inertia, order, s1);
  apply_order(id, order, si);
}

void Particles::reserve(std::size_t n) {
  x.reserve(n);
  v.reserve(n);
  w.reserve(n);
  f.reserve(n);
  tq.reserve(n);
  radius.reserve(n);
  mass.reserve(n);
  inv_mass.reserve(n);
  inv_inertia.reserve(n);
  id.reserve(n);
}

Real Particles::kinetic_energy() const {
  Real e = 0;
  for (std::size_t k = 0; k < size(); ++k)
    e += 0.5 * mass[k] * v[k].squaredNorm() + 0.5 * w[k].squaredNorm() / inv_inertia[k];
  return e;
}

Real Particles::max_radius() const {
  return radius.empty() ? 0.0 : *std::max_element(radius.begin(), radius.end());
}

Real Particles::min_mass() const {
  return mass.empty() ? std::numeric_limits<Real>::infinity()
                      : *std::min_element(mass.begin(), mass.end());
}

}  // namespace fz::dem
