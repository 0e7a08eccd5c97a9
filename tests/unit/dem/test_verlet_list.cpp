// The Verlet list holds exactly the brute-force pair set within R_i + R_j + skin on random
// polydisperse configurations; after small moves (no rebuild needed) it still holds every pair in
// contact, and a move beyond half the skin is detected.
#include <gtest/gtest.h>

#include <set>
#include <utility>

#include "dem/core/random.hpp"
#include "dem/neighbours/verlet_list.hpp"

namespace fz::dem {
namespace {

Particles random_cloud(std::size_t n, Real box, Real rmin, Real rmax, std::uint64_t seed) {
  Random rng(seed);
  Particles p;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 x(rng.uniform(0, box), rng.uniform(0, box), rng.uniform(0, box));
    // Ids deliberately not in array order.
    p.add(static_cast<ParticleId>((k * 7919) % n), x, Vec3::Zero(), rng.uniform(rmin, rmax), 945);
  }
  return p;
}

using PairSet = std::set<std::pair<ParticleId, ParticleId>>;

PairSet brute_force(const Particles& p, Real extra) {
  PairSet s;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const Real c = p.radius[i] + p.radius[j] + extra;
      if ((p.x[i] - p.x[j]).squaredNorm() < c * c)
        s.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    }
  return s;
}

PairSet listed(const Particles& p, const VerletList& l) {
  PairSet s;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (auto q = l.row_start[i]; q < l.row_start[i + 1]; ++q) {
      const ParticleId a = p.id[i], b = p.id[l.partner[q]];
      EXPECT_LT(a, b) << "pair owned by the larger id";
      s.insert({a, b});
    }
  EXPECT_EQ(s.size(), l.pairs()) << "duplicate pairs";
  return s;
}

VerletList build(const Particles& p, Real skin) {
  CellGrid g;
  g.build(p.x, 2 * p.max_radius() + skin);
  VerletList l;
  l.build(p, g, skin);
  return l;
}

TEST(VerletList, EqualsBruteForceOnPolydisperseClouds) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const auto p = random_cloud(1500, 0.03, 0.6e-3, 2.0e-3, seed);
    const Real skin = 0.5e-3;
    const auto l = build(p, skin);
    EXPECT_EQ(listed(p, l), brute_force(p, skin)) << "seed " << seed;
    // Transposed index: each pair appears once under its partner.
    std::size_t rev = 0;
    for (std::size_t j = 0; j < p.size(); ++j)
      for (auto k = l.rev_start[j]; k < l.rev_start[j + 1]; ++k) {
        EXPECT_EQ(l.partner[l.rev_pair[k]], j);
        ++rev;
      }
    EXPECT_EQ(rev, l.pairs());
  }
}

TEST(VerletList, SmallMovesKeepEveryContactLargeMovesTriggerRebuild) {
  auto p = random_cloud(1200, 0.025, 1.0e-3, 1.6e-3, 7);
  const Real skin = 0.6e-3;
  const auto l = build(p, skin);
  const auto pairs = listed(p, l);
  const Vec3 x17 = p.x[17];
  Random rng(99);
  // Random moves just under skin/2 each: no rebuild, and every overlapping pair is listed.
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec3 d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    p.x[k] += d.normalized() * (0.499 * skin * rng.uniform());
  }
  EXPECT_FALSE(l.stale(p));
  for (const auto& pr : brute_force(p, 0.0)) EXPECT_TRUE(pairs.count(pr)) << "missed contact";
  // One particle beyond skin/2: rebuild needed, and the rebuilt list is the brute-force set.
  p.x[17] = x17 + Vec3(0.51 * skin, 0, 0);
  EXPECT_TRUE(l.stale(p));
  EXPECT_EQ(listed(p, build(p, skin)), brute_force(p, skin));
}

}  // namespace
}  // namespace fz::dem

namespace fz::dem {
namespace {
TEST(VerletList, PeriodicAlongXEqualsMinimumImageBruteForce) {
  const Real length = 0.02, skin = 0.5e-3;
  auto p = random_cloud(800, length, 0.8e-3, 1.4e-3, 11);
  PairSet brute;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      Vec3 d = p.x[j] - p.x[i];
      d.x() -= length * std::nearbyint(d.x() / length);
      const Real c = p.radius[i] + p.radius[j] + skin;
      if (d.squaredNorm() < c * c) brute.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    }
  CellGrid g;
  g.build_periodic_x(p.x, 2 * p.max_radius() + skin, 0.0, length);
  VerletList l;
  l.build(p, g, skin, length);
  const auto got = listed(p, l);
  EXPECT_EQ(got, brute);
  // Some pairs really are across the boundary.
  std::size_t across = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (auto q = l.row_start[i]; q < l.row_start[i + 1]; ++q)
      across += std::abs(p.x[l.partner[q]].x() - p.x[i].x()) > 0.5 * length;
  EXPECT_GT(across, 10u);
}
}  // namespace
}  // namespace fz::dem
