// Rigid clump store operations, the angular velocity from L, and the free-rotation splitting.
#include "dem/bodies/rigid_clumps.hpp"

#include <cmath>
#include <numbers>

namespace fz::dem {

void RigidClumps::add(const Vec3& x0, const Vec3& v0, const Quat& q0, const Vec3& omega, Real m,
                      const Vec3& principal, const std::vector<ParticleId>& ids,
                      const std::vector<Vec3>& offsets) {
  x.push_back(x0);
  v.push_back(v0);
  q.push_back(q0.normalized());
  const auto R = q.back().toRotationMatrix();
  L.push_back(R * principal.cwiseProduct(R.transpose() * omega));
  f.push_back(Vec3::Zero());
  tq.push_back(Vec3::Zero());
  mass.push_back(m);
  inertia.push_back(principal);
  member_id.insert(member_id.end(), ids.begin(), ids.end());
  member_offset.insert(member_offset.end(), offsets.begin(), offsets.end());
  member_shift.insert(member_shift.end(), ids.size(), 0.0);
  first.push_back(static_cast<std::uint32_t>(member_id.size()));
}

void RigidClumps::remove(std::size_t k) {
  const auto b = first[k], e = first[k + 1], n = e - b;
  for (auto* a : {&x, &v, &L, &f, &tq, &inertia}) a->erase(a->begin() + k);
  q.erase(q.begin() + k);
  mass.erase(mass.begin() + k);
  member_id.erase(member_id.begin() + b, member_id.begin() + e);
  member_offset.erase(member_offset.begin() + b, member_offset.begin() + e);
  member_shift.erase(member_shift.begin() + b, member_shift.begin() + e);
  first.erase(first.begin() + k + 1);
  for (std::size_t j = k + 1; j < first.size(); ++j) first[j] -= n;
}

Vec3 RigidClumps::omega(std::size_t k) const { return body_omega(q[k], L[k], inertia[k]); }

Real RigidClumps::kinetic_energy(std::size_t k) const {
  return 0.5 * mass[k] * v[k].squaredNorm() + 0.5 * L[k].dot(omega(k));
}

Vec3 body_omega(const Quat& q, const Vec3& L, const Vec3& I) {
  const auto R = q.toRotationMatrix();
  return R * (R.transpose() * L).cwiseQuotient(I);
}

void rotate_free(Quat& q, const Vec3& L, const Vec3& I, Real h) {
  Vec3 Lb = q.conjugate() * L;  // body frame
  // Exact flow of H_a = Lb_a^2 / (2 I_a) for a time t: the body turns about its axis a by
  // phi = t Lb_a / I_a, and Lb (seen from the body) turns by -phi about the same axis.
  auto turn = [&](int a, Real t) {
    const Real half = 0.5 * t * Lb[a] / I[a];
    const Real ch = std::cos(half), sh = std::sin(half);
    const Real c = ch * ch - sh * sh, s = 2 * sh * ch;  // of the full angle
    Vec3 e = Vec3::Zero();
    e[a] = sh;
    q = q * Quat(ch, e.x(), e.y(), e.z());
    const int b = (a + 1) % 3, d = (a + 2) % 3;
    const Real lb = Lb[b], ld = Lb[d];
    Lb[b] = c * lb + s * ld;
    Lb[d] = -s * lb + c * ld;
  };
  turn(0, 0.5 * h);
  turn(1, 0.5 * h);
  turn(2, h);
  turn(1, 0.5 * h);
  turn(0, 0.5 * h);
  q.normalize();
}

Quat uniform_rotation(Real u1, Real u2, Real u3) {
  const Real a = std::sqrt(1 - u1), b = std::sqrt(u1);
  const Real t1 = 2 * std::numbers::pi * u2, t2 = 2 * std::numbers::pi * u3;
  return Quat(b * std::cos(t2), a * std::sin(t1), a * std::cos(t1), b * std::sin(t2));
}

}  // namespace fz::dem
