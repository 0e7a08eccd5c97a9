// The coordination of the load-bearing network (dem/observers/backbone_coordination.hpp): on a
// contact set built by hand (a cascade of rattlers, a zero-force contact, wall contacts) the
// rattlers and counts are the ones worked out below; on random contact sets the queue-based
// pruning agrees pellet by pellet with a brute force that recounts every pellet from scratch
// and removes all those below the threshold at once, until nothing changes.
#include <gtest/gtest.h>

#include <random>

#include "dem/observers/backbone_coordination.hpp"

namespace fz::dem {
namespace {

void pair(ContactRecord& r, std::uint32_t i, std::uint32_t j, double fn = 1.0) {
  PairContactRecord c;
  c.i = i, c.j = j, c.normal = fn;
  r.pairs.push_back(c);
}
void wall(ContactRecord& r, std::uint32_t i, std::uint32_t w = 0, double fn = 1.0) {
  WallContactRecord c;
  c.i = i, c.wall = w, c.normal = fn;
  r.walls.push_back(c);
}

TEST(BackboneCoordination, HandBuiltCascade) {
  ContactRecord r;
  pair(r, 0, 1), pair(r, 1, 2), pair(r, 2, 0);  // a triangle: two contacts each
  pair(r, 2, 3), pair(r, 3, 4), wall(r, 4);     // 3 and 4 hang on 2 and a wall: two each
  pair(r, 4, 5);                                // 5 touches 4 only: a rattler
  pair(r, 6, 7), pair(r, 7, 8), wall(r, 8, 1);  // a chain: 6 goes, then 7, then 8
  pair(r, 0, 6, 0.0);                           // touching without force: does not count
  wall(r, 1, 2, 0.0);
  const auto b = backbone_coordination(9, r, 2);
  const std::vector<std::uint8_t> in = {1, 1, 1, 1, 1, 0, 0, 0, 0};
  const std::vector<std::uint16_t> z = {2, 2, 3, 2, 2, 0, 0, 0, 0};
  EXPECT_EQ(b.in_backbone, in);
  EXPECT_EQ(b.contacts, z);
  EXPECT_EQ(b.rattlers, 4u);
  EXPECT_DOUBLE_EQ(b.mean, 11.0 / 5.0);
  // Threshold 0 keeps everyone with every load-bearing contact; 4 removes the whole set.
  const auto all = backbone_coordination(9, r, 0);
  EXPECT_EQ(all.rattlers, 0u);
  EXPECT_DOUBLE_EQ(all.mean, (2 + 2 + 3 + 2 + 3 + 1 + 1 + 2 + 2) / 9.0);
  EXPECT_EQ(backbone_coordination(9, r, 4).rattlers, 9u);
}

// Recount from scratch, remove everyone below the threshold at once, until stable.
std::vector<int> brute_force(std::size_t n, const ContactRecord& r, int min_contacts,
                             std::vector<std::uint8_t>& in) {
  in.assign(n, 1);
  std::vector<int> z(n);
  for (bool changed = true; changed;) {
    changed = false;
    std::fill(z.begin(), z.end(), 0);
    for (const auto& c : r.pairs)
      if (c.normal > 0 && in[c.i] && in[c.j]) ++z[c.i], ++z[c.j];
    for (const auto& w : r.walls)
      if (w.normal > 0 && in[w.i]) ++z[w.i];
    for (std::size_t i = 0; i < n; ++i)
      if (in[i] && z[i] < min_contacts) in[i] = 0, changed = true;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!in[i]) z[i] = 0;
  return z;
}

TEST(BackboneCoordination, AgreesWithBruteForceOnRandomContactSets) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t n = 50 + trial * 10;
    const double mean_pairs = 1.0 + 0.08 * trial;  // from sparse (mostly rattlers) to dense
    ContactRecord r;
    std::uniform_int_distribution<std::uint32_t> pick(0, static_cast<std::uint32_t>(n - 1));
    std::uniform_real_distribution<double> u(0, 1);
    const auto np = static_cast<std::size_t>(mean_pairs * n / 2);
    for (std::size_t k = 0; k < np; ++k) {
      const auto i = pick(rng), j = pick(rng);
      if (i != j) pair(r, i, j, u(rng) < 0.1 ? 0.0 : u(rng));
    }
    for (std::size_t k = 0; k < n / 5; ++k) wall(r, pick(rng), 0, u(rng) < 0.1 ? 0.0 : 1.0);
    for (int m : {2, 3}) {
      std::vector<std::uint8_t> in;
      const auto z = brute_force(n, r, m, in);
      const auto b = backbone_coordination(n, r, m);
      ASSERT_EQ(b.in_backbone, in) << "trial " << trial << " threshold " << m;
      double sum = 0;
      std::size_t kept = 0;
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_EQ(b.contacts[i], z[i]) << "trial " << trial << " pellet " << i;
        if (in[i]) sum += z[i], ++kept;
      }
      EXPECT_DOUBLE_EQ(b.mean, kept ? sum / kept : 0.0);
    }
  }
}

}  // namespace
}  // namespace fz::dem
