// The channel's dense packing: the channel volume integrates to the annulus less the axial
// flight's share e/L; the clipped FCC lattice's sites are pairwise at least a diameter apart
// (minimum image across the period) and clear of every wall by a radius; in a wide channel the
// site count approaches the bulk FCC density sqrt(2)/d^3 over the annulus shrunk by a radius; the
// lattice fill takes the lowest sites and is the same for the same seed. Clumps on their own
// lattice: each clump's mass is the union's (dumbbell: closed form), no member overlaps a wall or
// another clump's member, and the best spacing places at least the clumps whose bounding spheres
// stack on the touching lattice.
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

// Volume of the union of two spheres of radius r whose centres are s apart (s < 2r): two balls
// less the lens they share, pi (4r + s)(2r - s)^2 / 12.
Real dumbbell_volume(Real r, Real s) {
  return 2 * 4.0 / 3.0 * kPi * r * r * r - kPi * (4 * r + s) * (2 * r - s) * (2 * r - s) / 12;
}

void check_clump_fill(const dem::ClumpShape& unit, Real union_volume_of_unit) {
  const Real P = kLead;
  auto sys = screw_system(P, true);
  dem::ClumpLatticeRequest req;
  req.channel = channel(P);
  req.shape = &unit;
  req.diameter = kD;
  const dem::Random rng(7);
  const auto plan = dem::plan_clump_lattice(sys, req, rng);
  const dem::ClumpShape shape = unit.scaled_to_volume(kPi / 6 * kD * kD * kD);
  const Real scale3 = shape.volume / unit.volume;  // length scale cubed
  ASSERT_GT(plan.size(), 300u);
  const auto n = dem::fill_channel_clumps(sys, plan, unit, plan.size(), kRho, Vec3::Zero());
  ASSERT_EQ(n, plan.size());
  ASSERT_EQ(sys.clumps().size(), n);
  ASSERT_EQ(sys.particles().size(), n * unit.size());
  // The pellets' solid: count x the union volume (not the members' sum), mass = rho x that.
  const Real v = union_volume_of_unit * scale3;
  EXPECT_NEAR(plan.solid_volume, static_cast<Real>(n) * v, 5e-5 * static_cast<Real>(n) * v);
  Real mass = 0;
  for (Real m : sys.particles().mass) mass += m;
  EXPECT_NEAR(mass, static_cast<Real>(n) * kRho * v, 5e-5 * mass);
  EXPECT_NEAR(kPi / 6 * kD * kD * kD, v, 5e-5 * v);  // scaled to the sphere's volume
  // Clear of the walls and of every other clump's members (minimum image across the period).
  const auto& p = sys.particles();
  const auto& c = sys.clumps();
  std::vector<std::size_t> body(p.size());
  for (std::size_t k = 0; k < c.size(); ++k)
    for (auto s = c.first[k]; s < c.first[k + 1]; ++s) body[s] = k;  // members in insertion order
  Real worst_wall = 1, worst_pair = 1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (const auto& w : sys.walls())
      worst_wall = std::min(worst_wall, dem::wall_gap(w, p.x[i]) / p.radius[i] - 1);
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      if (body[i] == body[j]) continue;
      Vec3 d = p.x[j] - p.x[i];
      d.x() -= P * std::nearbyint(d.x() / P);
      worst_pair = std::min(worst_pair, d.norm() / (p.radius[i] + p.radius[j]) - 1);
    }
  }
  EXPECT_GE(worst_wall, -1e-12);
  EXPECT_GE(worst_pair, -1e-12);
  // The best spacing places at least every clump of the bounding-sphere lattice (f = 1, offset
  // 0), where any orientation fits.
  const Real db = 2 * shape.bounding_radius;
  const auto bounding =
      dem::channel_lattice_sites(sys, req.channel, db, 0.5 * db, Vec3::Zero()).size();
  EXPECT_GE(plan.size(), bounding);
  EXPECT_GE(plan.spacing_fraction, 0.80 - 1e-12);
  EXPECT_LE(plan.spacing_fraction, 1.0 + 1e-12);
  // The same seed, the same placement.
  const auto again = dem::plan_clump_lattice(screw_system(P, true), req, rng);
  ASSERT_EQ(again.size(), plan.size());
  EXPECT_EQ(again.x.back(), plan.x.back());
  EXPECT_EQ(again.q.back().coeffs(), plan.q.back().coeffs());
}

TEST(ChannelPacking, ClumpLatticeFillIsClearAndHoldsTheUnionsMass) {
  // cylinder_clump(2, 1.6): unit members, centres s = 1.2 apart (length s + 2 = 1.6 x 2).
  check_clump_fill(dem::cylinder_clump(2, 1.6), dumbbell_volume(1.0, 1.2));
  const auto lentil = dem::lentil_clump(3, 0.6);
  check_clump_fill(lentil, lentil.volume);  // its quadrature volume (docs: within 5e-5)
}

}  // namespace
}  // namespace fz::test::extruder
