// HopperThroat: closest point against a brute force (dense grid on each wall region, masked by the
// barrel arc, plus golden refinement along every boundary curve; the walls have no top), signs,
// normals, cheap reject; behind both walls the nearer of barrel and throat takes a point.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "brute_force.hpp"
#include "dem/walls/barrel.hpp"
#include "dem/walls/hopper_throat.hpp"

using fz::dem::HopperThroat;
using fz::dem::HopperThroatParams;
using fz::dem::Real;
using fz::dem::Vec3;

namespace {
constexpr Real kPi = std::numbers::pi_v<Real>;

}  // namespace

TEST(HopperThroat, AgainstBruteForce) {
  const HopperThroatParams prm{0.0254, 0.03, 0.04, 0.036, 0.06};
  const HopperThroat h(prm);
  const fz::dem::Barrel barrel({prm.barrel_radius, true, prm.x, prm.length, prm.width});
  const Real R = prm.barrel_radius, hl = prm.length / 2, hw = prm.width / 2, zt = prm.z_top;
  const Real ze = std::sqrt(R * R - hw * hw), the = std::acos(hw / R);
  const Real xa = prm.x - hl, xb = prm.x + hl;
  const Real zhigh = zt + 0.05;  // the walls go on above z_top: sample their sides that far up
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<Real> U(0, 1);
  Real max_err = 0;
  int n_closed = 0, n_above = 0;
  for (int i = 0; i < 1500; ++i) {
    const Vec3 p(prm.x + (U(rng) - 0.5) * (prm.length + 0.01), (U(rng) - 0.5) * (prm.width + 0.01),
                 ze - 0.006 + U(rng) * (zt - ze + 0.03));
    const auto sp = h.closest(p);
    const bool open = (std::abs(p.x() - prm.x) < hl && std::abs(p.y()) < hw && p.z() > 0) ||
                      std::hypot(p.y(), p.z()) < R;
    if (!open) {
      // Behind both walls the nearer of barrel and throat takes the point (both only on a tie).
      ++n_closed;
      const auto b = barrel.closest(p);
      ASSERT_FALSE(sp.is_none() && b.is_none()) << p.transpose();
      if (!sp.is_none() && !b.is_none()) {
        ASSERT_NEAR(sp.gap, b.gap, 1e-12) << p.transpose();
      }
      if (sp.is_none()) continue;
    }
    n_above += p.z() > zt;
    Real bf = 1e300;
    // Faces: exact projection if inside the region (a plane's nearest point), else the boundary.
    for (Real x : {xa, xb}) {
      const bool in = std::abs(p.y()) <= hw && p.y() * p.y() + p.z() * p.z() >= R * R;
      if (in) bf = std::min(bf, std::abs(p.x() - x));
      for (Real y : {-hw, hw})
        bf = std::min(bf, fz::test::curve_min([&](Real s) { return Vec3(x, y, ze + s * (zhigh - ze)); }, p, 400));
      bf = std::min(bf, fz::test::curve_min([&](Real s) {
        const Real th = the + s * (kPi - 2 * the);
        return Vec3(x, R * std::cos(th), R * std::sin(th));
      }, p, 200));
    }
    for (Real y : {-hw, hw}) {
      if (std::abs(p.x() - prm.x) <= hl && p.z() >= ze) bf = std::min(bf, std::abs(p.y() - y));
      bf = std::min(bf, fz::test::curve_min([&](Real s) { return Vec3(xa + s * (xb - xa), y, ze); }, p, 200));
    }
    // and no sampled face point is closer (checks the region masks)
    for (int j = 0; j < 100; ++j) {
      const Real s = U(rng), t = U(rng);
      const Vec3 qx(j % 2 ? xa : xb, -hw + 2 * hw * s, ze + (zhigh - ze) * t);
      if (qx.y() * qx.y() + qx.z() * qx.z() >= R * R) {
        ASSERT_GE((p - qx).norm(), std::abs(sp.gap) - 1e-12);
      }
      const Vec3 qy(xa + (xb - xa) * s, j % 2 ? hw : -hw, ze + (zhigh - ze) * t);
      ASSERT_GE((p - qy).norm(), std::abs(sp.gap) - 1e-12);
    }
    const Real err = std::abs(std::abs(sp.gap) - bf);
    max_err = std::max(max_err, err);
    ASSERT_LT(err, 3e-9) << p.transpose() << " patch " << sp.patch;
    ASSERT_EQ(sp.gap >= 0, open) << p.transpose();
    ASSERT_NEAR(sp.normal.norm(), 1, 1e-12);
    for (Real cutoff : {0.5e-3, 2e-3})
      if (std::abs(sp.gap) < cutoff) { ASSERT_TRUE(h.maybe_within(p, cutoff)) << p.transpose(); }
  }
  std::printf("[throat] 1500 points (%d behind the walls, %d above z_top): max |gap - brute| = "
              "%.3e m\n", n_closed, n_above, max_err);
  EXPECT_GT(n_closed, 100);
  EXPECT_GT(n_above, 100);
}

TEST(HopperThroat, WallNormalsPointIntoTheThroat) {
  const HopperThroat h({0.0254, 0.03, 0.04, 0.036, 0.06});
  auto sp = h.closest(Vec3(0.012, 0.0, 0.04));
  EXPECT_NEAR(sp.gap, 0.002, 1e-15);
  EXPECT_EQ(sp.patch, HopperThroat::kUpstreamWall);
  EXPECT_NEAR((sp.normal - Vec3(1, 0, 0)).norm(), 0, 1e-15);
  sp = h.closest(Vec3(0.03, 0.0175, 0.04));
  EXPECT_EQ(sp.patch, HopperThroat::kPlusYWall);
  EXPECT_NEAR((sp.normal - Vec3(0, -1, 0)).norm(), 0, 1e-15);
  EXPECT_FALSE(h.maybe_within(Vec3(0.03, 0.0, 0.04), 0.005));
}
