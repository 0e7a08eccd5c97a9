// The contact observers on states with a closed-form answer: the Love–Weber stress of a static,
// compressed simple-cubic lattice equals the load the walls apply; coordination numbers of the
// lattice are 6 inside, fewer on faces; the section flow counter gives the exact mass flow of
// pellets crossing a plane at a known speed, backward crossings subtracting.
#include <gtest/gtest.h>

#include "collision_helpers.hpp"
#include "dem/observers/contact_fields.hpp"
#include "dem/observers/section_flow.hpp"

namespace fz::test {
namespace {

dem::Wall plane_wall(const Vec3& point, const Vec3& normal) {
  dem::Wall w;
  w.name = "plane";
  w.shape = dem::Plane{point, normal};
  w.mu = 0.3;
  return w;
}

TEST(LoveWeber, CompressedCubicLatticeCarriesTheAppliedLoad) {
  // N^3 spheres on a cubic lattice of spacing a = 2R - δ inside a box of six planes at R - δ from
  // the outer centres: every pair and wall contact overlaps by δ and, at rest with the linear law,
  // carries F = k δ. Box edge = (N - 1) a + 2 (R - δ). Per column of N spheres the moments sum to
  // (N - 1) a F + 2 (R - δ) F = F · edge, so σ = N^2 F edge / edge^3 = N^2 F / edge^2, the wall's
  // load over its area.
  const int N = 5;
  const Real R = kRadius, delta = 0.01 * R, a = 2 * R - delta;
  const auto law = linear_law(0.5);
  dem::SystemSettings s;
  s.gravity = Vec3::Zero();
  s.dt = 1e-6;
  s.skin = 0.1 * R;
  dem::System sys(law, s);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      for (int k = 0; k < N; ++k) sys.add_particle(Vec3(i * a, j * a, k * a), Vec3::Zero(), R, kDensity);
  const Real lo = -(R - delta), hi = (N - 1) * a + (R - delta), edge = hi - lo;
  for (int d = 0; d < 3; ++d) {
    sys.add_wall(plane_wall(Vec3::Unit(d) * lo, Vec3::Unit(d)));
    sys.add_wall(plane_wall(Vec3::Unit(d) * hi, -Vec3::Unit(d)));
  }
  sys.record_contacts_next_step();
  sys.compute_forces();
  const auto& rec = sys.contact_record();
  ASSERT_TRUE(rec.valid);
  EXPECT_EQ(rec.pairs.size(), static_cast<std::size_t>(3 * N * N * (N - 1)));
  EXPECT_EQ(rec.walls.size(), static_cast<std::size_t>(6 * N * N));

  const auto& p = sys.particles();
  const auto m = dem::love_weber_moments(p.size(), rec, p.x);
  dem::Mat3 sum = dem::Mat3::Zero();
  for (const auto& mi : m) sum += mi;
  const dem::Mat3 sigma = sum / (edge * edge * edge);
  // The load the +x wall applies, over its area.
  const Real wall_stress = sys.walls()[1].reaction_force.norm() / (edge * edge);
  const Real F = kStiffness * delta;
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(-sigma(d, d), wall_stress, 1e-9 * wall_stress) << d;
    EXPECT_NEAR(-sigma(d, d), N * N * F / (edge * edge), 1e-9 * wall_stress) << d;
    for (int e = 0; e < 3; ++e) {
      if (e != d) {
        EXPECT_NEAR(sigma(d, e), 0.0, 1e-12 * wall_stress);
      }
    }
  }

  const auto c = dem::coordination(p.size(), rec);
  int interior = 0, corner_walls = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(c.pairs[i] + c.walls[i], 6) << i;  // every sphere has six load-bearing contacts
    interior += c.walls[i] == 0;
    corner_walls = std::max<int>(corner_walls, c.walls[i]);
  }
  EXPECT_EQ(interior, (N - 2) * (N - 2) * (N - 2));
  EXPECT_EQ(corner_walls, 3);
  const auto f = dem::coordination_distribution(c, 8, false);
  EXPECT_NEAR(f[6], static_cast<double>(interior) / (N * N * N), 1e-15);
  EXPECT_NEAR(f[3], 8.0 / (N * N * N), 1e-15);  // corners: three pellet neighbours
}

TEST(SectionFlow, ExactMassFlowOfPelletsCrossingAtKnownSpeed) {
  // Spheres far apart (no contacts) moving along x at known speeds through x_s = 0.05; a sink at
  // x = 0.1 removes them; one sphere moves backwards through the section.
  const auto sys = make_system(linear_law(0.5), 0.5 * sphere_mass(), 1.0 / 50);
  dem::SystemSettings s = sys.settings();
  s.gravity = Vec3::Zero();
  dem::System free(linear_law(0.5), s);
  free.add_sink(dem::Plane{Vec3(0.1, 0, 0), -Vec3::UnitX()});
  const Real vx = 0.2;
  for (int k = 0; k < 10; ++k)  // forward, crossing x_s at t = (0.05 - x0)/vx
    free.add_particle(Vec3(0.04 - 0.002 * k, 0.01 * k, 0), Vec3(vx, 0, 0), kRadius, kDensity);
  free.add_particle(Vec3(0.06, -0.02, 0), Vec3(-vx, 0, 0), 2 * kRadius, kDensity);  // backward
  const dem::SectionFlow flow(0.05);
  const auto r0 = flow.read(free);
  while (free.time() < 0.4) free.step();  // all forward ones cross and most leave by the sink
  const auto r1 = flow.read(free);
  const Real m1 = sphere_mass(), m2 = 8 * sphere_mass();
  EXPECT_NEAR(r1.mass_beyond - r0.mass_beyond, 10 * m1 - m2, 1e-12 * m1);
  EXPECT_NEAR(r1.count_beyond - r0.count_beyond, 9.0, 1e-12);
  EXPECT_GT(free.ledger().discharged, 0u);  // the sink's share is counted too
  EXPECT_NEAR(dem::SectionFlow::mass_flow(r0, r1), (10 * m1 - m2) / (r1.time - r0.time), 1e-12);
}

}  // namespace
}  // namespace fz::test
