// Barrel with a feed opening: the rim's closest point against a brute force along each rim curve
// (fine grid + golden section), no sampled barrel-face point closer than the answer, signs (open
// side = inside the barrel or up the throat column), normals and the cheap reject; a point behind
// the barrel that is nearer the throat's walls is left to them (no contact).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "brute_force.hpp"
#include "dem/walls/barrel.hpp"

using fz::dem::Barrel;
using fz::dem::BarrelParams;
using fz::dem::Real;
using fz::dem::Vec3;

namespace {
constexpr Real kPi = std::numbers::pi_v<Real>;
constexpr Real kTol = 3e-9;


BarrelParams table2_barrel() {
  BarrelParams b;
  b.radius = 0.0254;
  b.has_opening = true;
  b.opening_x = 0.03;
  b.opening_length = 0.04;
  b.opening_width = 0.036;
  return b;
}
}  // namespace

TEST(Barrel, NoOpening) {
  BarrelParams prm;
  prm.radius = 0.0254;
  const Barrel b(prm);
  const auto sp = b.closest(Vec3(0.1, 0.0, -0.02));
  EXPECT_NEAR(sp.gap, 0.0054, 1e-15);
  EXPECT_NEAR((sp.normal - Vec3(0, 0, 1)).norm(), 0, 1e-15);
  EXPECT_EQ(b.patch_count(), 1);
  EXPECT_FALSE(b.maybe_within(Vec3(0.1, 0.0, -0.02), 0.005));
  EXPECT_TRUE(b.maybe_within(Vec3(0.1, 0.0, -0.021), 0.005));
}

TEST(Barrel, RimAndFaceAgainstBruteForce) {
  const auto prm = table2_barrel();
  const Barrel b(prm);
  const Real R = prm.radius, hl = prm.opening_length / 2, hw = prm.opening_width / 2;
  const Real ze = std::sqrt(R * R - hw * hw), the = std::acos(hw / R);
  const Real xa = prm.opening_x - hl, xb = prm.opening_x + hl;
  auto line = [&](Real y) { return [=](Real s) { return Vec3(xa + s * (xb - xa), y, ze); }; };
  auto arc = [&](Real x) {
    return [=](Real s) {
      const Real th = the + s * (kPi - 2 * the);
      return Vec3(x, R * std::cos(th), R * std::sin(th));
    };
  };
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<Real> U(0, 1);
  Real max_err = 0;
  int n_rim = 0, n_yield = 0;
  auto rho_open = [&](const Vec3& q) {
    return std::hypot(q.y(), q.z()) < R ||
           (std::abs(q.x() - prm.opening_x) < hl && std::abs(q.y()) < hw && q.z() > 0);
  };
  // Distance to the throat's walls standing on the opening, upwards without a top.
  const Real ztop = 0.2;
  auto throat_walls_brute = [&](const Vec3& q) {
    Real d = 1e300;
    for (Real xw : {xa, xb}) {
      if (std::abs(q.y()) <= hw && q.y() * q.y() + q.z() * q.z() >= R * R && q.z() > 0)
        d = std::min(d, std::abs(q.x() - xw));
      d = std::min(d, fz::test::curve_min(arc(xw), q, 400));
      for (Real yw : {-hw, hw})
        d = std::min(d, fz::test::curve_min([&](Real s) { return Vec3(xw, yw, ze + s * (ztop - ze)); }, q, 400));
    }
    for (Real yw : {-hw, hw}) {
      if (std::abs(q.x() - prm.opening_x) <= hl && q.z() >= ze) d = std::min(d, std::abs(q.y() - yw));
      d = std::min(d, fz::test::curve_min(line(yw), q, 400));
    }
    return d;
  };
  for (int i = 0; i < 1500; ++i) {
    // Around the opening: inside the barrel under it, on the rim, up the throat, beside it.
    const Real x = prm.opening_x + (U(rng) - 0.5) * (prm.opening_length + 0.012);
    const Real th = the - 0.3 + U(rng) * (kPi - 2 * the + 0.6);
    const Real r = R + (U(rng) - 0.6) * 0.01;
    Vec3 p(x, r * std::cos(th), r * std::sin(th));
    if (i % 5 == 0) p.z() += 0.01 * U(rng);  // higher up the throat / beside it
    const auto sp = b.closest(p);
    const bool open = rho_open(p);
    const Real rim = std::min({fz::test::curve_min(line(hw), p, 400), fz::test::curve_min(line(-hw), p, 400),
                               fz::test::curve_min(arc(xa), p, 400), fz::test::curve_min(arc(xb), p, 400)});
    const Real rho = std::hypot(p.y(), p.z());
    const Real pth = std::atan2(p.z(), p.y());
    const bool proj_open = std::abs(x - prm.opening_x) < hl && pth > the && pth < kPi - the;
    const Real expect = proj_open ? rim : std::min(rim, std::abs(R - rho));
    // Behind the barrel and nearer a throat wall (they have no top): the throat takes it.
    if (!open) {
      const Real tw = throat_walls_brute(p);
      if (tw < expect - kTol) {
        ASSERT_TRUE(sp.is_none()) << p.transpose();
        ++n_yield;
        continue;
      }
      if (tw < expect + kTol) continue;  // a tie: either may take it
    }
    const Real err = std::abs(std::abs(sp.gap) - expect);
    max_err = std::max(max_err, err);
    ASSERT_LT(err, kTol) << p.transpose() << " patch " << sp.patch;
    n_rim += sp.patch != Barrel::kSurface;
    // Sampled barrel-face points (outside the opening) are never closer than the answer.
    for (int j = 0; j < 200; ++j) {
      const Real sx = x + (U(rng) - 0.5) * 0.02, sth = pth + (U(rng) - 0.5) * 0.8;
      const Vec3 q(sx, R * std::cos(sth), R * std::sin(sth));
      const bool in_opening = std::abs(sx - prm.opening_x) < hl && std::abs(q.y()) < hw && q.z() > 0;
      if (!in_opening) {
        ASSERT_GE((p - q).norm(), std::abs(sp.gap) - 1e-12);
      }
    }
    ASSERT_EQ(sp.gap > 0, open) << p.transpose();
    ASSERT_NEAR(sp.normal.norm(), 1, 1e-12);
    for (Real cutoff : {0.5e-3, 2e-3})
      if (std::abs(sp.gap) < cutoff) { ASSERT_TRUE(b.maybe_within(p, cutoff)) << p.transpose(); }
  }
  std::printf("[barrel] 1500 points (%d on the rim, %d left to the throat walls): max |gap - brute| "
              "= %.3e m\n", n_rim, n_yield, max_err);
  EXPECT_GT(n_rim, 300);
  EXPECT_GT(n_yield, 20);
}

TEST(Barrel, UnderTheOpeningSeesOnlyTheRim) {
  const Barrel b(table2_barrel());
  // Straight under the opening's centre, 5 mm below the barrel surface: nearest is a rim line.
  const auto sp = b.closest(Vec3(0.03, 0.0, 0.0204));
  EXPECT_GT(sp.gap, 0.0054);
  EXPECT_TRUE(sp.patch == Barrel::kRimLinePlusY || sp.patch == Barrel::kRimLineMinusY);
  EXPECT_THROW(Barrel(BarrelParams{0.0254, true, 0, 0.04, 0.06}), std::invalid_argument);
}
