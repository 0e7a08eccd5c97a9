// A pour of 2,000 frictional 3 mm spheres (mu = 0.29) into a box settles to the packing fraction
// frictional spheres reach (random loose to close, about 0.57-0.62 for mu ~ 0.3; Silbert, Soft
// Matter 6 (2010) 2918) and comes to rest; and the same run is bit-identical on 1 and 2 threads.
#include <gtest/gtest.h>

#include <omp.h>

#include "collision_helpers.hpp"
#include "dem/engine/insertion.hpp"

namespace fz::test {
namespace {

constexpr Real kHalf = 18e-3;  // box half-width [m] (12 diameters across)

dem::System box_system(Real mu, const dem::ContactLaw& law) {
  dem::SystemSettings s;
  s.mu = mu;
  s.dt = 1e-5;
  s.skin = 0.3 * 2 * kRadius;
  dem::System sys(law, s);
  auto wall = [&](const char* name, Vec3 point, Vec3 normal) {
    sys.add_wall({name, dem::Plane{point, normal}, mu, {}, {}, {}});
  };
  wall("floor", Vec3::Zero(), Vec3::UnitZ());
  wall("x-", Vec3(-kHalf, 0, 0), Vec3::UnitX());
  wall("x+", Vec3(kHalf, 0, 0), -Vec3::UnitX());
  wall("y-", Vec3(0, -kHalf, 0), Vec3::UnitY());
  wall("y+", Vec3(0, kHalf, 0), -Vec3::UnitY());
  return sys;
}

void pour(dem::System& sys, std::uint64_t count, Real height, std::uint64_t seed) {
  dem::Random rng(seed);
  dem::InsertRequest req;
  req.region = dem::BoxRegion{Vec3(-kHalf, -kHalf, 0), Vec3(kHalf, kHalf, height)};
  req.count = count;
  req.diameter = 2 * kRadius;
  req.density = kDensity;
  ASSERT_EQ(dem::insert_random(sys, req, rng).inserted, count);
}

// Packing fraction of the interior of the bed, by point sampling: the fraction of random points
// of a central box that lie inside some sphere (exact in the limit; ~1e-3 standard error here).
Real interior_packing(const dem::System& sys, const Vec3& lo, const Vec3& hi) {
  const auto& p = sys.particles();
  dem::CellGrid grid;
  grid.build(p.x, 2 * kRadius);
  dem::Random rng(12345);
  const int samples = 200000;
  int inside = 0;
  for (int s = 0; s < samples; ++s) {
    const Vec3 q(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()),
                 rng.uniform(lo.z(), hi.z()));
    int ci, cj, ck;
    grid.coords(grid.cell_of(q), ci, cj, ck);
    bool hit = false;
    for (int dk = -1; dk <= 1 && !hit; ++dk)
      for (int dj = -1; dj <= 1 && !hit; ++dj)
        for (int di = -1; di <= 1 && !hit; ++di) {
          const int i = ci + di, j = cj + dj, k = ck + dk;
          if (i < 0 || j < 0 || k < 0 || i >= grid.nx() || j >= grid.ny() || k >= grid.nz())
            continue;
          const auto c = grid.index(i, j, k);
          for (auto s2 = grid.start(c); s2 < grid.start(c + 1) && !hit; ++s2) {
            const auto m = grid.order()[s2];
            hit = (p.x[m] - q).squaredNorm() < p.radius[m] * p.radius[m];
          }
        }
    inside += hit;
  }
  return static_cast<Real>(inside) / samples;
}

class Pour : public ::testing::TestWithParam<const char*> {};

TEST_P(Pour, SettlesToFrictionalRandomPackingAndComesToRest) {
  const bool wb = std::string(GetParam()) == "walton_braun";
  auto sys = box_system(0.29, wb ? wb_law(0.5) : linear_law(0.5));
  pour(sys, 2000, 0.10, 2024);
  Real ke_peak = 0;
  while (sys.time() < 0.45) {
    sys.step();
    if (sys.steps() % 100 == 0) ke_peak = std::max(ke_peak, sys.particles().kinetic_energy());
  }
  const Real ke_end = sys.particles().kinetic_energy();
  EXPECT_LT(ke_end, 1e-4 * ke_peak) << "peak " << ke_peak << " J, end " << ke_end << " J";

  // Bed height from the particle volume; sample away from walls, floor and free surface.
  const auto& p = sys.particles();
  Real top = 0;
  for (const auto& x : p.x) top = std::max(top, x.z());
  const Real d = 2 * kRadius;
  const Real phi = interior_packing(sys, Vec3(-kHalf + 2 * d, -kHalf + 2 * d, 2 * d),
                                    Vec3(kHalf - 2 * d, kHalf - 2 * d, top - 3 * d));
  EXPECT_GT(phi, 0.57);
  EXPECT_LT(phi, 0.62);
  RecordProperty("packing_fraction", std::to_string(phi));
  std::printf("pour (%s): packing fraction %.4f, KE end/peak %.2e, bed top %.1f mm\n", GetParam(), phi,
              ke_end / ke_peak, top * 1e3);
  // At rest the walls carry the whole weight: the sum of their reactions is the bed's weight
  // (the floor alone carries less: the side walls hold part of it by friction, Janssen).
  Vec3 reaction = Vec3::Zero();
  Real mass = 0;
  for (const auto& w : sys.walls()) reaction += w.reaction_force;
  for (const auto m : p.mass) mass += m;
  const Vec3 weight = mass * sys.settings().gravity;
  // (to 1 %: the bed still rings elastically at the 1e-7 kinetic-energy level)
  EXPECT_LT((reaction - weight).norm(), 1e-2 * weight.norm())
      << "reaction " << reaction.transpose() << " weight " << weight.transpose();
  EXPECT_LT(-sys.walls()[0].reaction_force.z(), -weight.z());
  EXPECT_GT(-sys.walls()[0].reaction_force.z(), 0.5 * -weight.z());
  EXPECT_EQ(sys.ledger().inserted, 2000u);
  EXPECT_EQ(sys.particles().size(), 2000u);
}

INSTANTIATE_TEST_SUITE_P(Laws, Pour, ::testing::Values("walton_braun", "linear"));

TEST(Determinism, BitIdenticalForAGivenThreadCount) {
  struct Result {
    std::vector<std::pair<dem::ParticleId, Vec3>> x;
    std::uint64_t contacts;
  };
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    EXPECT_EQ(omp_get_max_threads(), threads);
    auto sys = box_system(0.29, wb_law(0.5));
    // 5,040 spheres on a slightly compressed cubic lattice with random velocities: every sphere
    // is in contact from the first step, and there are more than every parallel threshold.
    dem::Random rng(7);
    const Real a = 0.999 * 2 * kRadius;
    for (int k = 0; k < 35; ++k)
      for (int j = 0; j < 12; ++j)
        for (int i = 0; i < 12; ++i) {
          const Vec3 x(-kHalf + kRadius + i * a, -kHalf + kRadius + j * a, kRadius + k * a);
          const Vec3 v(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
          sys.add_particle(x, v, kRadius, kDensity);
        }
    sys.run(1000);
    omp_set_num_threads(1);
    Result r{{}, sys.stats().contacts};
    const auto& p = sys.particles();
    for (std::size_t k = 0; k < p.size(); ++k) r.x.push_back({p.id[k], p.x[k]});
    return r;
  };
  const auto one = run(1), two = run(2), two_again = run(2);
  ASSERT_GT(two.contacts, 1000u) << "the bed must be in contact for the test to mean anything";
  ASSERT_EQ(one.x.size(), two.x.size());
  Real max_diff = 0;
  for (std::size_t k = 0; k < two.x.size(); ++k) {
    ASSERT_EQ(two.x[k].first, two_again.x[k].first);
    ASSERT_EQ(two.x[k].second, two_again.x[k].second) << "particle " << two.x[k].first;
    ASSERT_EQ(one.x[k].first, two.x[k].first);
    max_diff = std::max(max_diff, (one.x[k].second - two.x[k].second).norm());
  }
  // One and two threads associate the partner sums differently: they agree to rounding, which a
  // dense packing amplifies over the 1,000 steps (docs/design.md: 4e-13 m measured). Exactly 0
  // would mean the two-thread run took the serial path: the force loop splits its rows over
  // omp_get_max_threads() threads above 512 particles, and 5,040 are here.
  EXPECT_GT(max_diff, 0.0) << "1 and 2 threads bit-identical: did two threads run?";
  EXPECT_LT(max_diff, 1e-11);
  std::printf("determinism: %lu contacts, 1 vs 2 threads differ by at most %.3g m\n",
              static_cast<unsigned long>(two.contacts), max_diff);
}

}  // namespace
}  // namespace fz::test
