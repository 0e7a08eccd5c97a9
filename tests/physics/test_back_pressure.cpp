// The back-pressure zone (dem/boundaries/back_pressure.*): a column of pellets in a closed,
// frictionless-walled box along x, settled under gravity along -x, with the zone at its +x end.
// At rest the wall at x = 0 carries the column's weight plus P*A (within a few %), and, checked
// independently of the zone's own report by differencing the forces around it, the forces the
// zone adds sum to -P(t)*A exactly whenever it holds pellets (and the ramp is linear).
#include <gtest/gtest.h>

#include <memory>

#include "collision_helpers.hpp"
#include "dem/boundaries/back_pressure.hpp"
#include "dem/engine/insertion.hpp"

namespace fz::test {
namespace {

constexpr Real kD = 2 * kRadius;
constexpr Real kHalf = 2.5 * kD;  // box half-width: 5 diameters across, A = (5 d)^2
constexpr Real kLength = 0.08;    // box length along x [m]

dem::System column_system() {
  dem::SystemSettings s;
  s.gravity = Vec3(-9.81, 0, 0);
  s.mu = 0.29;
  s.dt = 1e-5;
  s.skin = 0.3 * kD;
  dem::System sys(linear_law(0.3), s);
  auto wall = [&](const char* name, Vec3 point, Vec3 normal) {
    sys.add_wall({name, dem::Plane{point, normal}, 0.0, {}, {}, {}});  // frictionless walls
  };
  wall("x-", Vec3::Zero(), Vec3::UnitX());
  wall("x+", Vec3(kLength, 0, 0), -Vec3::UnitX());
  wall("y-", Vec3(0, -kHalf, 0), Vec3::UnitY());
  wall("y+", Vec3(0, kHalf, 0), -Vec3::UnitY());
  wall("z-", Vec3(0, 0, -kHalf), Vec3::UnitZ());
  wall("z+", Vec3(0, 0, kHalf), -Vec3::UnitZ());
  dem::Random rng(7);
  dem::InsertRequest req;
  req.region = dem::BoxRegion{Vec3(0, -kHalf, -kHalf), Vec3(kLength, kHalf, kHalf)};
  req.count = 280;
  req.diameter = kD;
  req.density = kDensity;
  EXPECT_EQ(dem::insert_random(sys, req, rng).inserted, req.count);
  return sys;
}

TEST(BackPressure, StaticWallReactionIsWeightPlusPressureTimesAreaAndTheAppliedSumIsExact) {
  auto sys = column_system();
  while (sys.time() < 0.25) sys.step();  // settle against x = 0
  const auto& p = sys.particles();
  Real top = 0, mass = 0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.x[i].x()), mass += p.mass[i];
  ASSERT_GT(top, 8 * kD);  // a column, not a puddle

  dem::BackPressureParams bp;
  bp.pressure = 1000;  // Pa
  bp.x_end = top + kRadius;
  bp.zone_length = 4 * kD;
  bp.area = (2 * kHalf) * (2 * kHalf);
  bp.ramp_time = 0.02;
  const Real t0 = sys.time();
  auto zone = std::make_shared<dem::BackPressureZone>(bp, t0);
  // Independent check of the zone's sum: snapshot the x forces before it, difference after it.
  auto before = std::make_shared<std::vector<Real>>();
  auto added = std::make_shared<Real>(0);
  sys.add_force_field([before](dem::Particles& q, Real) {
    before->resize(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) (*before)[i] = q.f[i].x();
  });
  sys.add_force_field(dem::as_force_field(zone));
  sys.add_force_field([before, added](dem::Particles& q, Real) {
    Real s = 0;
    for (std::size_t i = 0; i < q.size(); ++i) s += q.f[i].x() - (*before)[i];
    *added = s;
  });

  const Real PA = bp.pressure * bp.area;
  Real reaction_sum = 0;
  int samples = 0, checked = 0;
  bool half_ramp_checked = false;
  while (sys.time() < t0 + 0.15) {
    sys.step();
    const auto& r = zone->last();
    ASSERT_GT(r.pellets, 0u) << "the zone emptied at t = " << sys.time();
    // Exact: the differenced sum and the zone's report are -P(t) A to rounding (the zone holds
    // more than a layer of pellets, so its coverage is 1).
    ASSERT_EQ(r.coverage, 1.0);
    ASSERT_NEAR(*added, -r.pressure * bp.area, 1e-12 * PA);
    ASSERT_NEAR(r.applied_force, -r.pressure * bp.area, 1e-12 * PA);
    ++checked;
    if (!half_ramp_checked && r.time >= t0 + 0.5 * bp.ramp_time) {
      const Real expect = bp.pressure * (r.time - t0) / bp.ramp_time;
      EXPECT_NEAR(r.pressure, expect, 1e-9 * bp.pressure);
      EXPECT_LT(r.pressure, 0.6 * bp.pressure);
      half_ramp_checked = true;
    }
    if (sys.time() > t0 + 0.11) {
      reaction_sum += -sys.walls()[0].reaction_force.x();
      ++samples;
    }
  }
  EXPECT_TRUE(half_ramp_checked);
  EXPECT_DOUBLE_EQ(zone->last().pressure, bp.pressure);
  const Real weight = mass * 9.81;
  const Real reaction = reaction_sum / samples;
  const Real carried = reaction - weight;  // what the wall carries beyond the column's weight
  std::printf(
      "back pressure: P A = %.5f N, wall reaction - weight = %.5f N (%.2f %%), zone pellets %zu, "
      "%d exact-sum checks\n",
      PA, carried, 100 * (carried / PA - 1), zone->last().pellets, checked);
  EXPECT_NEAR(carried, PA, 0.03 * PA);
  // No pellet is lost or pushed through a wall.
  EXPECT_EQ(sys.particles().size(), 280u);
}

TEST(BackPressure, EmptyZoneAppliesNothingAndSharesFollowProjectedArea) {
  dem::Particles p;
  p.add(0, Vec3(0.010, 0, 0), Vec3::Zero(), 1e-3, 945);  // outside the zone
  p.add(1, Vec3(0.095, 0, 0), Vec3::Zero(), 1e-3, 945);  // inside
  p.add(2, Vec3(0.098, 0, 0), Vec3::Zero(), 2e-3, 945);  // inside, 4x the projected area
  p.add(3, Vec3(0.101, 0, 0), Vec3::Zero(), 1e-3, 945);  // past x_end: has left
  for (auto& f : p.f) f.setZero();
  dem::BackPressureParams bp;
  bp.pressure = 500;
  bp.x_end = 0.1;
  bp.zone_length = 0.01;
  bp.area = 2e-3;
  dem::BackPressureZone zone(bp);
  zone.apply(p, 0.0);
  EXPECT_EQ(zone.last().pellets, 2u);
  EXPECT_DOUBLE_EQ(p.f[0].x(), 0.0);
  EXPECT_DOUBLE_EQ(p.f[3].x(), 0.0);
  // Two pellets cover far less than the 2e-3 m^2 face: the pressure acts on their own area,
  // total P pi (r1^2 + r2^2) / phi_hex, not P A = 1 N; shares 1:4.
  const Real phi_hex = M_PI / (2 * std::sqrt(3.0));
  const Real total = 500 * M_PI * (1e-6 + 4e-6) / phi_hex;
  EXPECT_NEAR(zone.last().coverage, total / 1.0, 1e-15);
  EXPECT_NEAR(p.f[1].x(), -total * 0.2, 1e-15);
  EXPECT_NEAR(p.f[2].x(), -total * 0.8, 1e-15);
  EXPECT_DOUBLE_EQ(p.f[2].y(), 0.0);

  bp.share = dem::BackPressureParams::Share::equal;
  dem::BackPressureZone equal(bp);
  for (auto& f : p.f) f.setZero();
  equal.apply(p, 0.0);
  EXPECT_NEAR(p.f[1].x(), -0.5 * total, 1e-15);
  EXPECT_NEAR(p.f[2].x(), -0.5 * total, 1e-15);
  // A face they cover: the full P A, whatever their projected area beyond it.
  bp.area = 1e-5;  // < pi (r1^2 + r2^2) / phi_hex = 1.73e-5 m^2
  dem::BackPressureZone covered(bp);
  for (auto& f : p.f) f.setZero();
  covered.apply(p, 0.0);
  EXPECT_EQ(covered.last().coverage, 1.0);
  EXPECT_NEAR(covered.last().applied_force, -500 * 1e-5, 1e-18);
  bp.area = 2e-3;

  dem::Particles far;
  far.add(0, Vec3(0.0, 0, 0), Vec3::Zero(), 1e-3, 945);
  far.f[0].setZero();
  zone.apply(far, 0.0);
  EXPECT_EQ(zone.last().pellets, 0u);
  EXPECT_EQ(zone.last().applied_force, 0.0);
  EXPECT_EQ(far.f[0].x(), 0.0);

  // A new target ramps from the pressure applied at that time.
  bp.ramp_time = 1.0;
  dem::BackPressureZone ramped(bp, 0.0);
  EXPECT_DOUBLE_EQ(ramped.pressure_at(0.25), 125.0);
  ramped.set_pressure(100.0, 0.5);  // from 250 Pa down to 100 Pa over 1 s
  EXPECT_DOUBLE_EQ(ramped.pressure_at(1.0), 175.0);
  EXPECT_DOUBLE_EQ(ramped.pressure_at(2.0), 100.0);
  EXPECT_THROW(dem::BackPressureZone(dem::BackPressureParams{}), std::invalid_argument);
  // Channel area: the flight of axial thickness e on lead L blocks the fraction e/L.
  EXPECT_NEAR(dem::screw_channel_area(0.0254, 0.01524, 0.00508, 1, 0.0508),
              M_PI * (0.0254 * 0.0254 - 0.01524 * 0.01524) * 0.9, 1e-15);
}

}  // namespace
}  // namespace fz::test
