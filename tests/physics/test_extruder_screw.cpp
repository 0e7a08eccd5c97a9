// The extruder scene's physics: the turning flight's surface velocity omega x r at the contact
// point enters the contact; a single pellet is pushed round and forward by the flight by one lead
// per revolution less what it climbs; 2,000 pellets at 300 rpm in a periodic section for two
// revolutions never leak through a wall, keep the ledger balanced and are conveyed towards +x.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dem/observers/escape_guard.hpp"
#include "dem/sources/channel_fill.hpp"
#include "extruder_helpers.hpp"

namespace fz::test::extruder {
namespace {

constexpr Real kPi = std::numbers::pi;

Vec3 cyl(Real x, Real r, Real th) { return Vec3(x, r * std::cos(th), r * std::sin(th)); }

// A point ahead of (on the +x side of) the pushing flank at radius r and angle th of the flight
// frame, whose distance to the flight is `gap`.
Vec3 ahead_of_pushing_flank(const dem::HelicalFlight& f, Real r, Real th, Real gap) {
  const Real b = f.helix_b(), a = f.axial_thickness();
  const auto& p = f.params();
  Real x = p.x0 + b * (th - p.start_angle) + 0.5 * a;  // on the flank (mod L)
  while (x < p.x0 + p.lead) x += p.lead;
  Real lo = x, hi = x + 0.5 * (p.lead - a);  // bisection on the gap along x
  for (int i = 0; i < 200; ++i) {
    const Real mid = 0.5 * (lo + hi);
    (f.closest_exact(cyl(mid, r, th)).gap < gap ? lo : hi) = mid;
  }
  return cyl(0.5 * (lo + hi), r, th);
}

TEST(ExtruderScrew, SurfaceVelocityAtAFlightContactIsOmegaCrossR) {
  const auto lin = law("linear");
  dem::SystemSettings s;
  s.gravity = Vec3::Zero();
  s.dt = 1e-5;
  s.skin = 0.3 * kR;
  dem::System sys(lin, s);
  const Real omega = rpm_to_omega(100);
  // Friction 10: the tangential spring stays below the Coulomb cap, so it reads k_t dt v_t.
  sys.add_wall(make_wall("flights", dem::HelicalFlight(flight_params(0, 3 * kLead)), 10, omega));
  const auto& flight = std::get<dem::HelicalFlight>(sys.walls()[0].shape);
  const Real delta = 1e-4;  // overlap [m]
  const Vec3 c = ahead_of_pushing_flank(flight, 0.021, 1.0, kR - delta);
  const dem::SurfacePoint sp = flight.closest_exact(c);
  ASSERT_EQ(sp.patch, dem::HelicalFlight::kPushingFlank);
  ASSERT_NEAR(sp.gap, kR - delta, 1e-12);
  sys.add_particle(c, Vec3::Zero(), kR, kRho);
  sys.compute_forces();

  // Independent expectation: contact point on the flank, its velocity omega e_x x r_c, and the
  // linear law's first evaluation (normal spring + dashpot, tangential spring k_t dt v_t).
  const Vec3 at = c - sp.normal * sp.gap;
  const Vec3 v_wall = Vec3(omega, 0, 0).cross(at);
  const Vec3 n = -sp.normal;  // from the pellet towards the wall
  const auto& lp = std::get<dem::LinearSpringDashpot>(lin).p;
  const Real m = sys.particles().mass[0];
  const Real vn = n.dot(v_wall);
  const Real fn = lp.k * delta - 2 * lp.beta * std::sqrt(lp.k * m) * vn;
  const Vec3 ft = lp.k_t * s.dt * (v_wall - vn * n);
  const Vec3 expected = ft - fn * n;
  const Vec3 got = sys.particles().f[0];
  EXPECT_LT((got - expected).norm(), 1e-12 * expected.norm()) << got.transpose() << " vs "
                                                               << expected.transpose();
  // The test can tell: omega x (pellet centre) instead of the contact point is off by far more.
  const Vec3 v_centre = Vec3(omega, 0, 0).cross(c);
  const Vec3 ft_centre = lp.k_t * s.dt * (v_centre - n.dot(v_centre) * n);
  EXPECT_GT((ft_centre - ft).norm(), 1e3 * 1e-12 * expected.norm());
  EXPECT_NEAR(std::abs(omega) * at.tail<2>().norm(), v_wall.norm(), 1e-15);
  // The wall's reaction torque is the moment of the force on it about the screw axis.
  EXPECT_NEAR(sys.walls()[0].reaction_torque.x(), at.cross(-got).x(), 1e-15);
}

TEST(ExtruderScrew, SinglePelletIsCarriedRoundAndForwardOneLeadPerRevolution) {
  // The screw inclined by 20 degrees, feeding uphill: the axial part of gravity holds the pellet
  // against the pushing flank (a sphere without rolling resistance, once pushed, would otherwise
  // roll on along the barrel and leave the flank, and its position would say nothing).
  const Real tilt = 20 * kPi / 180;
  dem::SystemSettings s;
  s.dt = 2e-5;
  s.skin = 0.3 * kR;
  s.gravity = 9.81 * Vec3(-std::sin(tilt), 0, -std::cos(tilt));
  dem::System sys(law("linear"), s);
  const Real rpm = 10, omega = rpm_to_omega(rpm);
  add_screw(sys, 0, 4 * kLead, omega);
  const auto& flight = std::get<dem::HelicalFlight>(sys.walls()[2].shape);
  // At the bottom of the channel (theta = -pi/2, on the barrel), touching the pushing flank.
  const Real th0 = -0.5 * kPi;
  const Vec3 c = ahead_of_pushing_flank(flight, kRb - kR, th0, kR - 1e-6);
  sys.add_particle(c, Vec3::Zero(), kR, kRho);

  const auto steps = static_cast<std::uint64_t>(std::llround(2 * kPi / std::abs(omega) / s.dt));
  Real th_prev = th0, unwrapped = th0;
  for (std::uint64_t k = 0; k < steps; ++k) {
    sys.step();
    const Vec3& x = sys.particles().x[0];
    const Real th = std::atan2(x.z(), x.y());
    Real d = th - th_prev;
    d -= 2 * kPi * std::round(d / (2 * kPi));
    unwrapped += d;
    th_prev = th;
  }
  ASSERT_NEAR(sys.walls()[2].motion.angle, -2 * kPi, 1e-9);
  const Vec3 x = sys.particles().x[0];
  const Real dx = x.x() - c.x(), dth = unwrapped - th0;
  // In contact with the pushing flank, whose lab-frame trace x = b (theta - angle) + const has
  // advanced by one lead: dx = L + b dtheta (dtheta < 0 when carried round with the screw).
  const Real gap = flight.closest_exact(
                             sys.walls()[2].motion.rotation().transpose() * x)
                       .gap;
  std::printf("single pellet: dx = %.6g m (L = %.6g), dtheta = %.4g rad, gap %.4g m\n", dx, kLead,
              dth, gap);
  EXPECT_LT(std::abs(gap - kR), 0.1 * kR);  // still on the flank
  EXPECT_NEAR(dx, kLead + flight.helix_b() * dth, 0.1 * kR);
  EXPECT_GT(dx, 0.5 * kLead);  // forward, towards +x
  EXPECT_LT(dth, 0.0);         // carried round in the screw's sense of rotation
  EXPECT_NEAR(std::hypot(x.y(), x.z()), kRb - kR, 0.05 * kR);  // still on the barrel
  EXPECT_GT(dth, -0.5 * kPi);  // and near the bottom: friction, not the flank, limits the climb
}

TEST(ExtruderScrew, TwoThousandPelletsAt300RpmNoEscapesLedgerBalancedConveyed) {
  dem::SystemSettings s;
  s.dt = 4e-5;  // 0.3 of the stable limit: deeper overlaps than the seed's 1e-5 s, a harder test
  s.skin = 0.3 * kR;
  s.period_x0 = 0;
  s.period = 2 * kLead;
  dem::System sys(law("walton_braun"), s);
  const Real omega = rpm_to_omega(300);
  // A periodic section of two leads; root and flights reach a lead past each end (no end caps).
  add_screw(sys, -kLead, 3 * kLead, omega);
  dem::ChannelFillRequest fill;
  fill.x0 = 0;
  fill.x1 = 2 * kLead;
  fill.inner_radius = kRr;
  fill.outer_radius = kRb;
  fill.count = 2000;
  fill.diameter = 2 * kR;
  fill.density = kRho;
  dem::Random rng(7);
  ASSERT_EQ(dem::fill_channel(sys, fill, rng).inserted, 2000u);
  dem::EscapeGuard guard({0, 1, 2}, 0.5);
  ASSERT_EQ(guard.check(sys), 0u);

  const auto steps = static_cast<std::uint64_t>(std::llround(4 * kPi / std::abs(omega) / s.dt));
  for (std::uint64_t k = 1; k <= steps; ++k) {
    sys.step();
    if (k % 100 == 0) {
      guard.check(sys);
      ASSERT_EQ(sys.ledger().inserted, sys.particles().size() + sys.ledger().discharged);
    }
  }
  guard.check(sys);
  std::printf("2000 pellets, 2 rev at 300 rpm: %lld period crossings, %zu escaped\n",
              static_cast<long long>(sys.ledger().period_crossings), guard.count());
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_EQ(sys.ledger().inserted, 2000u);
  EXPECT_EQ(sys.particles().size(), 2000u);
  EXPECT_EQ(sys.ledger().discharged, 0u);
  // Conveyed towards +x. Bounds from kinematics: no more than the flights' own axial advance (2
  // leads in 2 revolutions: every pellet crossing the period end once), and, as the single pellet
  // above shows, a pellet held on the barrel by the pushing flank advances L + b dtheta per
  // revolution with a climb |dtheta| < pi/2, at least 3/4 of a lead: 1,500 crossings.
  const auto crossings = sys.ledger().period_crossings;
  EXPECT_GE(crossings, 1500);
  EXPECT_LE(crossings, 2000);
  // Regression value inside those bounds: 1,771 when docs/stability.md was measured, 1,763 after
  // later engine changes with the same inputs (one thread, seed 7). The bed's flow is chaotic:
  // any change of rounding moves the count by a few tenths of a percent, so the band is +-4 %.
  EXPECT_NEAR(static_cast<double>(crossings), 1767.0, 70.0);
}

TEST(ExtruderScrew, EscapeGuardFindsAPelletInsideTheFlight) {
  // The guard must see a centre deep inside a wall (where maybe_within would reject it).
  dem::SystemSettings s;
  s.gravity = Vec3::Zero();
  dem::System sys(law("linear"), s);
  add_screw(sys, 0, 2 * kLead, 0);
  const auto& f = std::get<dem::HelicalFlight>(sys.walls()[2].shape);
  const Vec3 inside = cyl(f.params().x0 + kLead + f.helix_b() * (0.7 - f.params().start_angle),
                          0.02, 0.7);  // the band's centre
  ASSERT_TRUE(f.inside(inside));
  sys.add_particle(ahead_of_pushing_flank(f, 0.02, 2.5, kR + 1e-3), Vec3::Zero(), kR,
                   kRho);  // in the channel: not counted
  sys.add_particle(inside, Vec3::Zero(), kR, kRho);
  sys.add_particle(cyl(0.03, kRb + 0.005, 1.0), Vec3::Zero(), kR, kRho);  // outside the barrel
  dem::EscapeGuard guard({0, 1, 2}, 0.5);
  guard.check(sys);
  ASSERT_EQ(guard.count(), 2u);
  EXPECT_EQ(guard.first_escapes()[0].wall, "flights");
  EXPECT_EQ(guard.first_escapes()[1].wall, "barrel");
  EXPECT_NEAR(guard.first_escapes()[1].depth, 0.005, 1e-12);
}

}  // namespace
}  // namespace fz::test::extruder

