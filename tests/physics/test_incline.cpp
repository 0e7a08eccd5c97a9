// A sphere on an incline: rolls without slipping (a = 5/7 g sin(theta), omega R = v) when
// mu > (2/7) tan(theta), slides at a = g (sin(theta) - mu cos(theta)) otherwise. The incline is
// the plane z = 0 with gravity tilted by theta. Also: contact histories survive list rebuilds.
#include <gtest/gtest.h>

#include <omp.h>

#include "collision_helpers.hpp"

namespace fz::test {
namespace {

struct Motion {
  Real accel;      // fitted dv_x/dt [m/s^2]
  Real slip;       // |v_x - omega_y R| / v_x at the end
};

dem::System incline_system(Real theta, Real mu, const dem::ContactLaw& law, Real skin_factor) {
  const Real m = sphere_mass();
  dem::SystemSettings s;
  s.gravity = 9.81 * Vec3(std::sin(theta), 0, -std::cos(theta));
  s.mu = mu;
  s.dt = dem::stiff_contact_time(law, m) / 50;
  s.skin = skin_factor * kRadius;
  dem::System sys(law, s);
  sys.add_wall({"incline", dem::Plane{Vec3::Zero(), Vec3::UnitZ()}, mu, {}, {}, {}});
  const Real settle = m * 9.81 * std::cos(theta) / kStiffness;  // static overlap on k1
  sys.add_particle(Vec3(0, 0, kRadius - settle), Vec3::Zero(), kRadius, kDensity);
  return sys;
}

Motion roll(Real theta, Real mu) {
  auto sys = incline_system(theta, mu, wb_law(0.5), 0.3);
  // Least-squares slope of v_x(t) over [0.05, 0.25] s, after the start-up transient.
  Real st = 0, sv = 0, stt = 0, stv = 0;
  int n = 0;
  while (sys.time() < 0.25) {
    sys.step();
    if (sys.time() < 0.05) continue;
    const Real t = sys.time(), v = sys.particles().v[0].x();
    st += t, sv += v, stt += t * t, stv += t * v, ++n;
  }
  const Real a = (n * stv - st * sv) / (n * stt - st * st);
  const auto& p = sys.particles();
  return {a, std::abs(p.v[0].x() - p.w[0].y() * kRadius) / p.v[0].x()};
}

TEST(Incline, RollsWithoutSlippingWhenFrictionSuffices) {
  const Real theta = 20 * M_PI / 180;
  ASSERT_GT(0.3, 2.0 / 7 * std::tan(theta));
  const auto m = roll(theta, 0.3);
  EXPECT_NEAR(m.accel, 5.0 / 7 * 9.81 * std::sin(theta), 0.01 * 5.0 / 7 * 9.81 * std::sin(theta));
  EXPECT_LT(m.slip, 0.01);
}

TEST(Incline, SlidesAtCoulombRateWhenFrictionIsTooLow) {
  const Real theta = 20 * M_PI / 180, mu = 0.05;
  ASSERT_LT(mu, 2.0 / 7 * std::tan(theta));
  const auto m = roll(theta, mu);
  const Real expect = 9.81 * (std::sin(theta) - mu * std::cos(theta));
  EXPECT_NEAR(m.accel, expect, 0.01 * expect);
  EXPECT_GT(m.slip, 0.1);  // the contact point slides
}

// Three spheres in a heap on a tilted floor, with friction: a run that rebuilds its lists (and
// re-sorts the particles) at every step must follow the run that almost never rebuilds. A lost
// tangential history would let the heap slip.
TEST(ContactHistory, SurvivesNeighbourListRebuilds) {
  auto run = [](bool rebuild_every_step) {
    const auto law = wb_law(0.5);
    auto sys = incline_system(10 * M_PI / 180, 0.5, law, 0.3);
    sys.add_particle(Vec3(2.0 * kRadius, 0, kRadius * 0.999), Vec3::Zero(), kRadius, kDensity);
    sys.add_particle(Vec3(1.0 * kRadius, 0, kRadius * 2.72), Vec3::Zero(), kRadius, kDensity);
    while (sys.time() < 0.05) {
      if (rebuild_every_step) sys.particles_mut();  // invalidates the lists
      sys.step();
    }
    std::vector<std::pair<dem::ParticleId, Vec3>> out;
    const auto& p = sys.particles();
    for (std::size_t k = 0; k < p.size(); ++k) out.push_back({p.id[k], p.x[k]});
    std::sort(out.begin(), out.end(), [](auto& a, auto& b) { return a.first < b.first; });
    return std::make_pair(out, sys.stats().rebuilds);
  };
  const auto [few, n_few] = run(false);
  const auto [many, n_many] = run(true);
  EXPECT_GT(n_many, 100 * n_few);
  for (std::size_t k = 0; k < few.size(); ++k)
    EXPECT_LT((few[k].second - many[k].second).norm(), 1e-12) << "particle " << few[k].first;
}

}  // namespace
}  // namespace fz::test
