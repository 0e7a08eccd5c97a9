// Every particle is in exactly one ledger entry: a sink removes and counts particles past its
// plane, and a periodic domain wraps particles and counts net crossings of the period, with
// collisions across the periodic boundary as if it were not there.
#include <gtest/gtest.h>

#include "collision_helpers.hpp"

namespace fz::test {
namespace {

TEST(Ledger, SinkRemovesAndCountsEveryParticlePastItsPlane) {
  auto sys = make_system(wb_law(0.5), 0.5 * sphere_mass(), 1.0 / 50);
  sys.add_sink(dem::Plane{Vec3(0.05, 0, 0), -Vec3::UnitX()});  // domain is x < 0.05
  for (int k = 0; k < 40; ++k)
    sys.add_particle(Vec3(0, 0.004 * k, 0), Vec3(0.3 + 0.01 * k, 0, 0), kRadius, kDensity);
  std::uint64_t steps = 0, integrated = 0;
  while (sys.time() < 0.5) {
    integrated += sys.particles().size();  // the particles this step integrates
    sys.step();
    ++steps;
    ASSERT_EQ(sys.ledger().inserted, sys.particles().size() + sys.ledger().discharged);
  }
  EXPECT_EQ(sys.ledger().discharged, 40u);
  EXPECT_EQ(sys.particles().size(), 0u);
  // The throughput counter sums the particles actually integrated (not final count x steps).
  EXPECT_EQ(sys.stats().particle_steps, integrated);
  EXPECT_LT(integrated, 40 * steps);
}

TEST(Ledger, PeriodicDomainWrapsCountsAndCollidesAcrossTheBoundary) {
  const auto law = wb_law(1.0);
  dem::SystemSettings s;
  s.gravity = Vec3::Zero();
  s.mu = 0;
  s.dt = dem::stiff_contact_time(law, 0.5 * sphere_mass()) / 50;
  s.skin = 0.2 * kRadius;
  s.period_x0 = 0;
  s.period = 0.03;
  dem::System sys(law, s);
  // Two spheres approaching each other across the boundary at x = 0 / 0.03.
  sys.add_particle(Vec3(0.03 - 2 * kRadius, 0, 0), Vec3(0.2, 0, 0), kRadius, kDensity);
  sys.add_particle(Vec3(2 * kRadius, 0, 0), Vec3(-0.2, 0, 0), kRadius, kDensity);
  while (sys.time() < 0.05) sys.step();
  // Elastic head-on collision of equal masses: the velocities are exchanged.
  const auto& p = sys.particles();
  for (std::size_t k = 0; k < 2; ++k) {
    const Real expect = p.id[k] == 0 ? -0.2 : 0.2;
    EXPECT_NEAR(p.v[k].x(), expect, 1e-3);
  }
  // Then a single sphere crossing the period five times forward.
  dem::System one(law, s);
  one.add_particle(Vec3(0.01, 0, 0), Vec3(1.0, 0, 0), kRadius, kDensity);
  while (one.time() < 0.155) one.step();
  one.compute_forces();  // wraps at the (possibly pending) rebuild
  EXPECT_EQ(one.ledger().period_crossings, 5);
  EXPECT_GE(one.particles().x[0].x(), -0.5 * s.skin);
  EXPECT_LT(one.particles().x[0].x(), 0.03 + 0.5 * s.skin);
}

}  // namespace
}  // namespace fz::test
