// The insertion overlap test finds every placed sphere that a candidate would overlap: against a
// brute-force check on random points, including across the planes y = 0 and z = 0 and across the
// period boundary of a periodic grid (the minimum image).
#include <gtest/gtest.h>

#include <vector>

#include "dem/core/random.hpp"
#include "dem/engine/free_space_grid.hpp"

namespace fz::dem {
namespace {

void check(Real period) {
  Random rng(17);
  const Real r = 1.5e-3, box = 0.03;
  FreeSpaceGrid grid(2 * r, period);
  std::vector<Vec3> placed;
  for (int k = 0; k < 300; ++k) {  // centres around the origin: both signs of y and z
    const Vec3 p(rng.uniform(0, box), rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01));
    grid.add(p, r);
    placed.push_back(p);
  }
  int clashes = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 q(rng.uniform(0, box), rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01));
    bool clear = true;
    for (const auto& p : placed) {
      Vec3 d = p - q;
      if (period > 0) d.x() -= period * std::nearbyint(d.x() / period);
      clear = clear && d.norm() >= 2 * r;
    }
    clashes += !clear;
    ASSERT_EQ(grid.free(q, r), clear) << q.transpose() << " period " << period;
  }
  EXPECT_GT(clashes, 1000);  // the test does probe occupied space
}

TEST(FreeSpaceGrid, MatchesBruteForce) { check(0); }
TEST(FreeSpaceGrid, MatchesMinimumImageBruteForceWhenPeriodic) { check(0.03); }

}  // namespace
}  // namespace fz::dem
