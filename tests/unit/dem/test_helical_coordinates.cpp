// HelicalFrame: Cartesian -> helical -> Cartesian round trip, flank surface points (from the
// flight's own exact closest point) on the channel edges ξ = 0 / 1, the s and channel conventions,
// and the velocity split (a pellet riding with the screw is at rest in the screw frame; motion
// along e_l has no cross-channel part).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "dem/observers/helical_coordinates.hpp"
#include "dem/walls/helical_flight.hpp"

using fz::dem::FlightThickness;
using fz::dem::HelicalFlight;
using fz::dem::HelicalFlightParams;
using fz::dem::HelicalFrame;
using fz::dem::HelicalPoint;
using fz::dem::Real;
using fz::dem::Vec3;

namespace {
constexpr Real kPi = std::numbers::pi_v<Real>;

// Table 2 of the seed (D_b 50.8 mm, H 10.16 mm, L 50.8 mm, e 5.08 mm normal), seven leads.
HelicalFlightParams table2(int starts = 1, Real start_angle = 0.3) {
  HelicalFlightParams p;
  p.barrel_radius = 0.0254;
  p.root_radius = 0.0254 - 0.01016;
  p.lead = 0.0508;
  p.thickness = 0.00508;
  p.thickness_kind = FlightThickness::Normal;
  p.starts = starts;
  p.start_angle = start_angle;
  p.x0 = 0.0;
  p.x1 = 7 * 0.0508;
  return p;
}

// A lab point in the channel of `f` (screw turned by `angle`), uniformly at random.
Vec3 random_channel_point(const HelicalFlight& f, Real angle, std::mt19937_64& rng) {
  const auto& p = f.params();
  std::uniform_real_distribution<Real> ux(p.x0, p.x1), ut(-kPi, kPi),
      ur2(p.root_radius * p.root_radius, p.barrel_radius * p.barrel_radius);
  for (;;) {
    const Real r = std::sqrt(ur2(rng)), t = ut(rng);
    const Vec3 lab(ux(rng), r * std::cos(t), r * std::sin(t));
    const Real c = std::cos(-angle), s = std::sin(-angle);
    const Vec3 screw(lab.x(), c * lab.y() - s * lab.z(), s * lab.y() + c * lab.z());
    if (!f.inside(screw)) return lab;
  }
}
}  // namespace

TEST(HelicalCoordinates, RoundTripCartesianHelicalCartesian) {
  for (int starts : {1, 2, 3}) {
    const HelicalFlight flight(table2(starts));
    const HelicalFrame frame(flight);
    std::mt19937_64 rng(11 + starts);
    for (Real angle : {0.0, 1.7, -23.4}) {
      for (int i = 0; i < 2000; ++i) {
        const Vec3 x = random_channel_point(flight, angle, rng);
        const HelicalPoint h = frame.locate(x, angle);
        ASSERT_GE(h.xi, 0.0);
        ASSERT_LE(h.xi, 1.0);
        ASSERT_GE(h.channel, 0);
        ASSERT_LT(h.channel, starts);
        EXPECT_EQ(h.turn, static_cast<int>(std::floor(h.s / (2 * kPi))));
        EXPECT_NEAR(h.depth, h.r - frame.root_radius(), 1e-15);
        EXPECT_NEAR(h.w, h.xi * frame.channel_width(), 1e-15);
        const Vec3 back = frame.to_lab(h, angle);
        ASSERT_LT((back - x).norm(), 1e-12) << "starts " << starts << " angle " << angle;
        // And helical -> Cartesian -> helical.
        const HelicalPoint h2 = frame.locate(back, angle);
        EXPECT_NEAR(h2.s, h.s, 1e-10);
        EXPECT_EQ(h2.channel, h.channel);
        EXPECT_NEAR(h2.xi, h.xi, 1e-10);
      }
    }
  }
}

TEST(HelicalCoordinates, FlankSurfacePointsAreChannelEdges) {
  // Surface points of the flanks, taken from HelicalFlight::closest_exact (q = p − gap n), land
  // on ξ = 1 (pushing) or ξ = 0 (trailing) of the channel they bound.
  for (int starts : {1, 2}) {
    const HelicalFlight flight(table2(starts));
    const HelicalFrame frame(flight);
    std::mt19937_64 rng(5);
    int pushing = 0, trailing = 0;
    for (int i = 0; i < 4000; ++i) {
      const Vec3 p = random_channel_point(flight, 0.0, rng);
      const auto sp = flight.closest_exact(p);
      if (sp.patch != HelicalFlight::kPushingFlank && sp.patch != HelicalFlight::kTrailingFlank)
        continue;
      const Vec3 q = p - sp.gap * sp.normal;
      // Nudge into the open side by 1e-12 m so that the point is in p's channel, not the band.
      const HelicalPoint h = frame.locate(q + 1e-12 * sp.normal, 0.0);
      if (sp.patch == HelicalFlight::kPushingFlank) {
        EXPECT_NEAR(h.xi, 1.0, 1e-9);
        ++pushing;
      } else {
        EXPECT_NEAR(h.xi, 0.0, 1e-9);
        ++trailing;
      }
      EXPECT_EQ(h.channel, frame.locate(p, 0.0).channel);
      // The pushing flank is the +x face of a band: its outward normal has n_x > 0.
      EXPECT_EQ(sp.normal.x() > 0, sp.patch == HelicalFlight::kPushingFlank);
    }
    EXPECT_GT(pushing, 100);
    EXPECT_GT(trailing, 100);
  }
}

TEST(HelicalCoordinates, DownChannelAngleConventions) {
  const HelicalFlight flight(table2(1));
  const HelicalFrame frame(flight);
  const Real b = frame.helix_b(), rm = 0.5 * (frame.root_radius() + frame.barrel_radius());
  // Walking down the channel centre line (ξ = 1/2) s grows with θ', x_c = x0 + b s, and the screw
  // angle rotates the whole picture: the same screw-frame point at a turned screw has the same s.
  for (Real s = 0.1; s < 40; s += 0.7) {
    for (Real angle : {0.0, 2.0}) {
      const Vec3 x = frame.to_lab(s, 0, 0.5, rm, angle);
      EXPECT_NEAR(x.x(), frame.x0() + b * s, 1e-13);
      const HelicalPoint h = frame.locate(x, angle);
      EXPECT_NEAR(h.s, s, 1e-10);
      EXPECT_EQ(h.turn, static_cast<int>(std::floor(s / (2 * kPi))));
    }
  }
  // A lab-fixed point (the barrel's view): as the conveying screw turns (angle decreasing, ω < 0)
  // the point moves, relative to the screw, down the channel (s grows) and across it towards the
  // pushing flank (ξ grows): the barrel's drag of the classical theory.
  const Vec3 fixed(0.1, 0.0, -rm);
  EXPECT_GT(frame.locate(fixed, -0.01).s, frame.locate(fixed, 0.0).s);
  EXPECT_GT(frame.locate(fixed, -0.01).xi, frame.locate(fixed, 0.0).xi);
  // Multi-start: the n channel pieces at one s are 2π/n apart at the same axial position.
  const HelicalFrame f3{HelicalFlight(table2(3))};
  for (int j = 0; j < 3; ++j) {
    const Vec3 x = f3.to_lab(5.0, j, 0.5, rm, 0.0);
    EXPECT_NEAR(x.x(), f3.axial_at_s(5.0), 1e-13);
    EXPECT_EQ(f3.locate(x, 0.0).channel, j);
  }
  EXPECT_NEAR(frame.down_channel_length(2 * kPi, rm), 2 * kPi * std::hypot(rm, b), 1e-15);
}

TEST(HelicalCoordinates, VelocityRidingWithTheScrewIsZeroInTheScrewFrame) {
  const HelicalFlight flight(table2(1));
  const HelicalFrame frame(flight);
  const Real omega = -2 * kPi * 100 / 60;
  std::mt19937_64 rng(3);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 x = random_channel_point(flight, 0.4, rng);
    const Vec3 v = omega * Vec3::UnitX().cross(x);
    const auto cv = frame.velocity(x, v, omega);
    EXPECT_NEAR(cv.screw.radial, 0, 1e-15);
    EXPECT_NEAR(cv.screw.down, 0, 1e-15);
    EXPECT_NEAR(cv.screw.cross, 0, 1e-15);
    // Lab frame: |v| = |ω| r along e_θ, split as −|ω| r (r/N, b/N) on (e_l, e_w).
    const Real r = std::hypot(x.y(), x.z()), n = std::hypot(r, frame.helix_b());
    EXPECT_NEAR(cv.lab.down, omega * r * r / n, 1e-14);
    EXPECT_NEAR(cv.lab.cross, omega * r * frame.helix_b() / n, 1e-14);
    EXPECT_NEAR(cv.lab.radial, 0, 1e-15);
  }
}

TEST(HelicalCoordinates, MotionAlongTheHelixHasNoCrossChannelPart) {
  const HelicalFlight flight(table2(2));
  const HelicalFrame frame(flight);
  std::mt19937_64 rng(8);
  std::normal_distribution<Real> g;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 x = random_channel_point(flight, 0.0, rng);
    const auto e = frame.basis(x);
    // Orthonormal, right-handed as documented (e_l × e_r = e_w), e_w along ∇ξ.
    EXPECT_NEAR(e.e_l.norm(), 1, 1e-15);
    EXPECT_NEAR(e.e_w.norm(), 1, 1e-15);
    EXPECT_NEAR(e.e_l.dot(e.e_w), 0, 1e-15);
    EXPECT_NEAR(e.e_l.dot(e.e_r), 0, 1e-15);
    EXPECT_LT((e.e_l.cross(e.e_r) - e.e_w).norm(), 1e-15);
    const Real h = 1e-7;
    EXPECT_GT(frame.locate(x + h * e.e_w, 0.0).xi, frame.locate(x, 0.0).xi);
    // Moving along e_l keeps ξ (to first order) and adds down-channel angle.
    EXPECT_NEAR(frame.locate(x + h * e.e_l, 0.0).xi, frame.locate(x, 0.0).xi, 1e-9);
    EXPECT_GT(frame.locate(x + h * e.e_l, 0.0).s, frame.locate(x, 0.0).s);
    const Real speed = g(rng);
    for (Real omega : {0.0, -10.0}) {
      const Vec3 v = speed * e.e_l + omega * Vec3::UnitX().cross(x);
      const auto cv = frame.velocity(x, v, omega);
      EXPECT_NEAR(cv.screw.cross, 0, 1e-14);
      EXPECT_NEAR(cv.screw.radial, 0, 1e-14);
      EXPECT_NEAR(cv.screw.down, speed, 1e-14);
    }
  }
}
