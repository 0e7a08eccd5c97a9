// The channel's dense packing: the channel volume integrates to the annulus less the axial
// flight's share e/L; the clipped FCC lattice's sites are pairwise at least a diameter apart
// (minimum image across the period) and clear of every wall by a radius; in a wide channel the
// site count approaches the bulk FCC density sqrt(2)/d^3 over the annulus shrunk by a radius; the
// lattice fill takes the lowest sites and is the same for the same seed.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem/sources/channel_packing.hpp"
#include "dem/sources/lattice_fill.hpp"
#include "extruder_helpers.hpp"

namespace fz::test::extruder {
namespace {

constexpr Real kPi = std::numbers::pi;
constexpr Real kD = 2 * kR;

dem::System screw_system(Real period, bool flight) {
  dem::SystemSettings s;
  s.dt = 1e-5;
  s.skin = 0.3 * kD;
  s.period = period;
  dem::System sys(law("linear"), s);
  dem::BarrelParams bp;
  bp.radius = kRb;
  sys.add_wall(make_wall("barrel", dem::Barrel(bp), 0.28));
  sys.add_wall(make_wall("root", dem::ScrewRoot::constant(kRr, -kLead, period + kLead), 0.25));
  if (flight) {
    auto fp = flight_params(-kLead, period + kLead);
    fp.thickness_kind = dem::FlightThickness::Axial;
    sys.add_wall(make_wall("flights", dem::HelicalFlight(fp), 0.25));
  }
  return sys;
}

dem::ChannelRegion channel(Real period) {
  dem::ChannelRegion ch;
  ch.x0 = 0;
  ch.x1 = period;
  ch.inner_radius = kRr;
  ch.outer_radius = kRb;
  ch.periodic = true;
  return ch;
}

TEST(ChannelPacking, VolumeIsTheAnnulusLessTheAxialFlightsShare) {
  const Real P = 2 * kLead;
  const Real annulus = kPi * (kRb * kRb - kRr * kRr) * P;
  const auto bare = screw_system(P, false);
  EXPECT_NEAR(dem::channel_volume(bare, channel(P)), annulus, 1e-12 * annulus);
  const auto sys = screw_system(P, true);
  // An axial thickness e takes e/L of every radius (Rr, Rb): e/L = 0.1 of the annulus.
  EXPECT_NEAR(dem::channel_volume(sys, channel(P)), annulus * (1 - kE / kLead), 2e-3 * annulus);
}

TEST(ChannelPacking, LatticeSitesAreADiameterApartAndClearOfTheWalls) {
  const Real P = kLead;
  const auto sys = screw_system(P, true);
  const dem::DensePacking dense = dem::dense_channel_packing(sys, channel(P), kD);
  const auto sites =
      dem::channel_lattice_sites(sys, channel(P), dem::touching_spacing(kD), kR, dense.offset);
  ASSERT_EQ(sites.size(), dense.sites);
  ASSERT_GT(sites.size(), 1000u);
  Real closest = 1;
  for (std::size_t i = 0; i < sites.size(); ++i) {
    for (const auto& w : sys.walls()) EXPECT_GE(dem::wall_gap(w, sites[i]), kR * (1 - 1e-12));
    for (std::size_t j = i + 1; j < sites.size(); ++j) {
      Vec3 d = sites[j] - sites[i];
      d.x() -= P * std::nearbyint(d.x() / P);
      closest = std::min(closest, d.norm());
    }
  }
  EXPECT_GE(closest, kD * (1 - 1e-12));  // touching at most, across the period too
  EXPECT_LE(closest, kD * 1.01);         // and touching: a lattice, not a loose set
  EXPECT_NEAR(dense.packing_fraction,
              static_cast<Real>(dense.sites) * kPi / 6 * kD * kD * kD / dense.channel_volume,
              1e-15);
  // No offset of the 27 beats the reported one.
  for (int k = 0; k < 27; ++k) {
    const Vec3 off((k / 9) / 3.0, (k / 3 % 3) / 3.0, (k % 3) / 3.0);
    EXPECT_LE(
        dem::channel_lattice_sites(sys, channel(P), dem::touching_spacing(kD), kR, off).size(),
        dense.sites);
  }
}

TEST(ChannelPacking, WideChannelApproachesTheBulkFccDensity) {
  // A channel 60 pellets deep (no flight): the sites per volume of the annulus shrunk by a radius
  // at root and barrel reach sqrt(2)/d^3 (0.7405 packing) to within the layer cut at each wall.
  const Real rr = 0.02, rb = 0.2, P = 7 * kD * std::sqrt(2.0) * (1 + 1e-6);  // 7 cube edges
  dem::SystemSettings s;
  s.period = P;
  dem::System sys(law("linear"), s);
  dem::BarrelParams bp;
  bp.radius = rb;
  sys.add_wall(make_wall("barrel", dem::Barrel(bp), 0.28));
  sys.add_wall(make_wall("root", dem::ScrewRoot::constant(rr, -P, 2 * P), 0.25));
  dem::ChannelRegion ch{0, P, rr, rb, true};
  const auto n = static_cast<Real>(
      dem::channel_lattice_sites(sys, ch, dem::touching_spacing(kD), kR, Vec3::Zero()).size());
  const Real inner = kPi * ((rb - kR) * (rb - kR) - (rr + kR) * (rr + kR)) * P;
  const Real bulk = inner * std::sqrt(2.0) / (kD * kD * kD);
  EXPECT_NEAR(n / bulk, 1.0, 0.01);
}

TEST(ChannelPacking, LatticeFillTakesTheLowestSitesAndRepeatsWithTheSeed) {
  const Real P = kLead;
  auto a = screw_system(P, true), b = screw_system(P, true);
  dem::LatticeFillRequest req;
  req.channel = channel(P);
  req.count = 500;
  req.diameter = kD;
  req.density = kRho;
  dem::Random ra(3), rb(3);
  const auto fa = dem::fill_channel_lattice(a, req, ra);
  dem::fill_channel_lattice(b, req, rb);
  ASSERT_EQ(fa.inserted, 500u);
  ASSERT_EQ(a.particles().size(), 500u);
  Real top = -1;
  for (std::size_t k = 0; k < 500; ++k) {
    EXPECT_EQ(a.particles().x[k], b.particles().x[k]);
    top = std::max(top, a.particles().x[k].z());
  }
  // Every site left empty lies at or above the highest one filled.
  const auto sites =
      dem::channel_lattice_sites(a, req.channel, dem::touching_spacing(kD), kR, fa.dense.offset);
  std::size_t below = 0;
  for (const auto& c : sites)
    if (c.z() < top - 1e-9) ++below;
  EXPECT_LE(below, 500u);
}

}  // namespace
}  // namespace fz::test::extruder
