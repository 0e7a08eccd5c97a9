// The hopper feed: pellets inserted per 90 degrees of screw rotation equal the declared rate at
// every quarter turn (the seed's 840 per 90 degrees, scaled down), a mass rate gives the declared
// kg/h, a level feed fills its layer to the fraction counting what is in it, and the pellets land
// in the throat without overlaps and fall into the screw.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem/sources/hopper_feed.hpp"
#include "extruder_helpers.hpp"

namespace fz::test::extruder {
namespace {

constexpr Real kPi = std::numbers::pi;

// Barrel with a feed opening over x in [0.0127, 0.0635], the throat 60 mm above the barrel.
dem::System hopper_system(Real omega, dem::HopperFeedParams& feed) {
  dem::SystemSettings s;
  s.dt = 1e-5;
  s.skin = 0.3 * kR;
  dem::System sys(law("linear"), s);
  dem::BarrelParams bp;
  bp.radius = kRb;
  bp.has_opening = true;
  bp.opening_x = 0.0381;
  bp.opening_length = kLead;
  bp.opening_width = 0.04;
  add_screw(sys, 0, 3 * kLead, omega, &bp);
  dem::HopperThroatParams hp{kRb, 0.0381, kLead, 0.04, kRb + 0.06};
  sys.add_wall(make_wall("hopper", dem::HopperThroat(hp), 0.28));
  sys.add_wall(make_wall("drive_end_plate", dem::Plane{Vec3::Zero(), Vec3::UnitX()}, 0.28));
  feed.box = dem::BoxRegion{Vec3(0.0381 - 0.5 * kLead, -0.02, hp.z_top - 0.012),
                            Vec3(0.0381 + 0.5 * kLead, 0.02, hp.z_top)};
  feed.diameter = 2 * kR;
  feed.density = kRho;
  feed.velocity = Vec3(0, 0, -0.5);
  return sys;
}

TEST(ExtruderFeed, PelletsInsertedPerQuarterTurnEqualTheDeclaredRate) {
  const Real omega = rpm_to_omega(100);
  dem::HopperFeedParams fp;
  fp.mode = dem::FeedMode::PerQuarterTurn;
  fp.per_quarter_turn = 42;  // 30 batches per quarter turn: 1.4 per batch, not a whole number
  dem::System sys = hopper_system(omega, fp);
  dem::HopperFeed feed(fp, 3);
  const std::uint64_t interval = 500;
  const auto quarter = static_cast<std::uint64_t>(std::llround(0.5 * kPi / std::abs(omega) / 1e-5));
  ASSERT_EQ(quarter % interval, 0u);  // 15,000 steps: whole batches per quarter turn
  Real turned = 0;
  for (std::uint64_t k = 0; k <= 4 * quarter; ++k) {
    if (k > 0 && k % interval == 0) {
      feed.feed(sys, turned, sys.time());
      ASSERT_EQ(feed.backlog(), 0u);  // the layer always had room
      if (k % quarter == 0) {
        EXPECT_EQ(feed.inserted(), 42 * (k / quarter)) << "after quarter turn " << k / quarter;
      } else {
        // In between: the whole pellets due at the angle reached, never ahead of the rate.
        EXPECT_EQ(feed.inserted(), static_cast<std::uint64_t>(std::floor(
                                       42 * turned / (0.5 * kPi) + 1e-9)));
      }
    }
    if (k == 4 * quarter) break;
    sys.step();
    turned += std::abs(omega) * 1e-5;
  }
  EXPECT_EQ(sys.ledger().inserted, 168u);
  // The first pellets have fallen through the throat into the barrel (below its top, z < R_b).
  std::size_t in_barrel = 0;
  for (const auto& x : sys.particles().x) in_barrel += x.z() < kRb;
  EXPECT_GT(in_barrel, 40u);
}

TEST(ExtruderFeed, MassRateGivesTheDeclaredKilogramsPerHour) {
  dem::HopperFeedParams fp;
  fp.mode = dem::FeedMode::MassRate;
  fp.mass_rate = 36.0 / 3600;  // 36 kg/h
  fp.spread = 0.1;
  dem::System sys = hopper_system(rpm_to_omega(100), fp);
  dem::HopperFeed feed(fp, 5);
  // E[d^3] = d^3 (1 + s^2) for d uniform in [d(1 - s), d(1 + s)].
  EXPECT_NEAR(feed.mean_mass(), kRho * kPi / 6 * 8 * kR * kR * kR * 1.01, 1e-18);
  for (int k = 1; k <= 200; ++k) {
    sys.run(100);
    feed.feed(sys, 0, sys.time());
  }
  const Real t = sys.time();  // 0.2 s: 0.002 kg, 149.7 mean pellets
  EXPECT_EQ(feed.inserted(), static_cast<std::uint64_t>(std::floor(fp.mass_rate * t / feed.mean_mass())));
  EXPECT_NEAR(static_cast<Real>(feed.inserted()) * feed.mean_mass() / t * 3600, 36.0,
              feed.mean_mass() / t * 3600);  // within one pellet
  Real rmin = 1, rmax = 0;
  for (Real r : sys.particles().radius) rmin = std::min(rmin, r), rmax = std::max(rmax, r);
  EXPECT_GE(rmin, 0.9 * kR);
  EXPECT_LE(rmax, 1.1 * kR);
  EXPECT_GT(rmax - rmin, 0.15 * kR);  // the distribution is used
}

// Level mode: each batch fills the insertion layer to level_fraction, counting the pellets whose
// centres are already in it, and inserts nothing while the layer holds that much. At a fraction
// of 0.1 the random insertion places every pellet asked for (the 12 mm layer jams near 0.22), so
// the counts are exact: floor((0.1 V - solid in the layer) / v_pellet).
TEST(ExtruderFeed, LevelFillsTheLayerToItsFractionCountingThePelletsInIt) {
  dem::HopperFeedParams fp;
  fp.mode = dem::FeedMode::Level;
  fp.level_fraction = 0.1;
  dem::System sys = hopper_system(rpm_to_omega(100), fp);
  dem::HopperFeed feed(fp, 2);
  const dem::BoxRegion b = fp.box;
  const Real V = (b.hi - b.lo).prod(), vp = kPi / 6 * 8 * kR * kR * kR;
  auto solid_in_layer = [&] {
    Real solid = 0;
    const auto& p = sys.particles();
    for (std::size_t k = 0; k < p.size(); ++k)
      if ((p.x[k].array() >= b.lo.array()).all() && (p.x[k].array() <= b.hi.array()).all())
        solid += 4.0 / 3.0 * kPi * p.radius[k] * p.radius[k] * p.radius[k];
    return solid;
  };
  const auto first = static_cast<std::uint64_t>(std::floor(0.1 * V / vp));
  EXPECT_EQ(first, 172u);
  EXPECT_EQ(feed.feed(sys, 0, 0), first);
  EXPECT_EQ(feed.feed(sys, 0, 0), 0u);  // full: less than one pellet's room left
  // 10 ms later part of the batch has fallen out of the layer: the room is what those left.
  sys.run(1000);
  const Real solid = solid_in_layer();
  ASSERT_GT(solid, 0.0);
  ASSERT_LT(solid, 0.1 * V - vp);
  const auto second = static_cast<std::uint64_t>((0.1 * V - solid) / vp);
  EXPECT_EQ(feed.feed(sys, 0, sys.time()), second);
  EXPECT_LT(second, first);
  EXPECT_EQ(feed.inserted(), first + second);
  EXPECT_EQ(sys.ledger().inserted, first + second);
  std::printf("level feed at 0.1: %llu, then %llu after 10 ms with %.0f pellets' worth in the layer\n",
              static_cast<unsigned long long>(first), static_cast<unsigned long long>(second),
              solid / vp);
}

TEST(ExtruderFeed, StopsAtTheTotal) {
  dem::HopperFeedParams fp;
  fp.mode = dem::FeedMode::PerQuarterTurn;
  fp.per_quarter_turn = 840;
  fp.total = 100;
  dem::System sys = hopper_system(rpm_to_omega(100), fp);
  dem::HopperFeed feed(fp, 1);
  feed.feed(sys, 0.5 * kPi, 0);  // 840 due, capped at 100
  EXPECT_EQ(feed.inserted(), 100u);
  EXPECT_TRUE(feed.done());
  sys.run(10);
  EXPECT_EQ(feed.feed(sys, 2 * kPi, 0), 0u);
  EXPECT_EQ(sys.ledger().inserted, 100u);
}

}  // namespace
}  // namespace fz::test::extruder
