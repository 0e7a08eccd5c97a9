// The Walton–Braun normal force follows its piecewise-linear loop (seed Fig 3): loading on k1,
// unloading and reloading on k2 below the largest overlap, zero below alpha0, never negative;
// and the tangential force obeys the Coulomb cap and the degraded stiffness of seed eq 4.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/contact/walton_braun.hpp"

namespace fz::dem {
namespace {

WaltonBraun law(Real k1, Real k2, Real gamma = 1. / 3) {
  WaltonBraun w;
  w.p = {k1, k2, k1, gamma};
  return w;
}

// Reference: the Walton–Braun loop (J. Rheol. 30 (1986) 949) written out by hand, branch by branch.
Real reference(Real a, Real a_max, Real k1, Real k2) {
  if (a >= a_max) return k1 * a;  // virgin loading line
  const Real a0 = a_max * (1 - k1 / k2);
  return a <= a0 ? 0.0 : k2 * (a - a0);
}

TEST(WaltonBraunNormal, LoadPartialUnloadReloadFurtherLoad) {
  const Real k1 = 375, k2 = 1500;
  const auto w = law(k1, k2);
  Real a_max = 0;
  // (overlap, largest overlap reached so far including this one)
  struct Pt {
    Real a;
    Real amax;
  };
  std::vector<Pt> path;
  for (int k = 0; k <= 20; ++k) path.push_back({2e-5 * k / 20, 2e-5 * k / 20});   // load
  for (int k = 0; k <= 10; ++k) path.push_back({2e-5 - 1e-5 * k / 10, 2e-5});    // partial unload
  for (int k = 0; k <= 10; ++k) path.push_back({1e-5 + 1e-5 * k / 10, 2e-5});    // reload on k2
  for (int k = 0; k <= 10; ++k) path.push_back({2e-5 + 1e-5 * k / 10, 2e-5 + 1e-5 * k / 10});
  for (int k = 0; k <= 30; ++k) path.push_back({3e-5 - 3e-5 * k / 30, 3e-5});    // full unload
  for (const auto& pt : path) {
    const Real f = w.normal_force(pt.a, a_max);
    EXPECT_NEAR(f, reference(pt.a, pt.amax, k1, k2), 1e-12) << "overlap " << pt.a;
    EXPECT_GE(f, 0.0);
    EXPECT_DOUBLE_EQ(a_max, pt.amax);
  }
  // Continuity at the turning point and zero force at alpha0 = a_max (1 - k1/k2).
  Real am = 3e-5;
  EXPECT_NEAR(w.normal_force(3e-5 * (1 - k1 / k2), am), 0.0, 1e-15);
  EXPECT_NEAR(w.normal_force(3e-5, am), k1 * 3e-5, 1e-15);
}

TEST(WaltonBraunNormal, DissipatedEnergyGivesRestitution) {
  // Work of loading to a_max: k1 a^2/2; recovered on unloading: (k1 a)^2 / (2 k2) -> e^2 = k1/k2.
  const Real k1 = 375, k2 = 1500, a = 1e-4;
  const auto w = law(k1, k2);
  Real am = 0, load = 0, unload = 0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) load += w.normal_force((k + 0.5) * a / n, am) * a / n;
  for (int k = n; k > 0; --k) unload += w.normal_force((k - 0.5) * a / n, am) * a / n;
  EXPECT_NEAR(unload / load, k1 / k2, 1e-4 * k1 / k2);  // midpoint rule across the kink at a0
}

ContactState sliding(Real overlap, Real vt, Real mu) {
  ContactState c;
  c.n = Vec3::UnitZ();
  c.overlap = overlap;
  c.m_eff = 1e-5;
  c.v_rel = Vec3(vt, 0, 0);
  c.mu = mu;
  return c;
}

TEST(WaltonBraunTangential, CoulombCapAndMonotoneLoading) {
  auto w = law(375, 1500);
  WaltonBraun::History h;
  const Real dt = 1e-6, mu = 0.3, a = 1e-5;
  const Real fn = 375 * a;
  Real last = 0;
  for (int k = 0; k < 2000; ++k) {
    const auto r = w.evaluate(sliding(a, 0.01, mu), h, dt);
    const Real t = r.tangential.x();
    EXPECT_GE(t, last - 1e-15);          // loading never unloads while slip continues
    EXPECT_LE(t, mu * fn * (1 + 1e-12));  // Coulomb
    last = t;
  }
  EXPECT_NEAR(last, mu * fn, 1e-12 * fn);  // fully mobilised after a long slip
}

TEST(WaltonBraunTangential, InitialStiffnessAndDegradation) {
  // First increment: K_t = k_o. With gamma = 1/3, the stiffness at mobilised fraction x is
  // k_o (1 - x)^(1/3) (seed eq 4 with T* = 0).
  auto w = law(375, 1500);
  WaltonBraun::History h;
  const Real dt = 1e-7, a = 1e-5, mu = 0.3, vt = 1e-3;
  const Real fn = 375 * a;
  auto r = w.evaluate(sliding(a, vt, mu), h, dt);
  EXPECT_NEAR(r.tangential.x(), 375 * vt * dt, 1e-15);
  while (h.t.x() < 0.5 * mu * fn) r = w.evaluate(sliding(a, vt, mu), h, dt);
  const Real t0 = h.t.x();
  r = w.evaluate(sliding(a, vt, mu), h, dt);
  const Real kt = (h.t.x() - t0) / (vt * dt);
  EXPECT_NEAR(kt, 375 * std::cbrt(1 - t0 / (mu * fn)), 1e-6 * 375);
}

TEST(WaltonBraunTangential, ReversalRestoresFullStiffness) {
  // After a slip reversal T* = T and the unloading stiffness starts again at k_o (Mindlin).
  auto w = law(375, 1500);
  WaltonBraun::History h;
  const Real dt = 1e-7, a = 1e-5, mu = 0.3, vt = 1e-3;
  for (int k = 0; k < 200; ++k) w.evaluate(sliding(a, vt, mu), h, dt);
  const Real t0 = h.t.x();
  w.evaluate(sliding(a, -vt, mu), h, dt);
  EXPECT_NEAR((t0 - h.t.x()) / (vt * dt), 375.0, 1e-6 * 375);
  EXPECT_NEAR(h.t_star, t0, 1e-15);
}

TEST(WaltonBraunTangential, GammaZeroIsLinearSpring) {
  auto w = law(375, 1500, 0.0);
  WaltonBraun::History h;
  const Real dt = 1e-6, a = 1e-5, mu = 0.3, vt = 1e-3;
  for (int k = 1; k <= 10; ++k) {
    w.evaluate(sliding(a, vt, mu), h, dt);
    EXPECT_NEAR(h.t.x(), 375 * vt * dt * k, 1e-15);
  }
}

}  // namespace
}  // namespace fz::dem

namespace fz::dem {
namespace {
TEST(WaltonBraunTangential, SlidingContactFollowsGrowingNormalForce) {
  // A contact sliding at mu F_n keeps sliding at mu F_n while the normal force grows: the
  // tangential force tracks the rising Coulomb limit instead of freezing at the old value.
  auto w = law(375, 1500);
  WaltonBraun::History h;
  const Real dt = 1e-6, mu = 0.3, vt = 0.05;
  Real a = 1e-5;
  for (int k = 0; k < 500; ++k) w.evaluate(sliding(a, vt, mu), h, dt);
  ASSERT_NEAR(h.t.x(), mu * 375 * a, 1e-12);
  for (int k = 0; k < 500; ++k) {
    a *= 1.0005;  // slow loading on the virgin k1 line
    w.evaluate(sliding(a, vt, mu), h, dt);
  }
  EXPECT_NEAR(h.t.x(), mu * 375 * a, 1e-3 * mu * 375 * a);
}
}  // namespace
}  // namespace fz::dem
