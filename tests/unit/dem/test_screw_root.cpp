// ScrewRoot: constant and tapered root against a brute-force nearest point (grid on the surface,
// nested golden-section refinement), sign, normals and the cheap reject.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "dem/walls/screw_root.hpp"

using fz::dem::Real;
using fz::dem::ScrewRoot;
using fz::dem::Vec3;

namespace {
constexpr Real kPi = std::numbers::pi_v<Real>;
constexpr Real kTol = 3e-9;  // 1e-6 of a 3 mm pellet

template <class F>
Real golden(F&& f, Real lo, Real hi, int iters, Real* arg) {
  const Real g = 0.5 * (std::sqrt(5.0) - 1);
  Real a = lo, b = hi, c = b - g * (b - a), d = a + g * (b - a), fc = f(c), fd = f(d);
  for (int i = 0; i < iters; ++i) {
    if (fc < fd) { b = d; d = c; fd = fc; c = b - g * (b - a); fc = f(c); }
    else { a = c; c = d; fc = fd; d = a + g * (b - a); fd = f(d); }
  }
  *arg = fc < fd ? c : d;
  return std::min(fc, fd);
}

// Brute force over the lateral surface S(x, θ) = (x, R(x) cos θ, R(x) sin θ).
Real brute(const ScrewRoot& root, const Vec3& p) {
  const auto& prm = root.params();
  auto S = [&](Real x, Real th) {
    const Real r = root.radius_at(x);
    return Vec3(x, r * std::cos(th), r * std::sin(th));
  };
  const int nx = 60, nth = 72;
  Real best = 1e300, bx = 0, bth = 0;
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j < nth; ++j) {
      const Real x = prm.x0 + (prm.x1 - prm.x0) * i / nx, th = 2 * kPi * j / nth;
      const Real d = (p - S(x, th)).norm();
      if (d < best) { best = d; bx = x; bth = th; }
    }
  const Real hx = 1.5 * (prm.x1 - prm.x0) / nx, hth = 1.5 * 2 * kPi / nth;
  Real xa, tha;
  return golden(
      [&](Real th) {
        return golden([&](Real x) { return (p - S(x, th)).norm(); }, std::max(prm.x0, bx - hx),
                      std::min(prm.x1, bx + hx), 50, &xa);
      },
      bth - hth, bth + hth, 50, &tha);
}

void check(const ScrewRoot& root) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<Real> U(0, 1);
  const auto& prm = root.params();
  Real max_err = 0;
  for (int i = 0; i < 600; ++i) {
    const Real x = prm.x0 - 0.005 + (prm.x1 - prm.x0 + 0.01) * U(rng);
    const Real r = (i % 3 == 0 ? 0.004 : 0.012) + 0.012 * U(rng), th = 2 * kPi * U(rng);
    const Vec3 p(x, r * std::cos(th), r * std::sin(th));
    const auto sp = root.closest(p);
    const Real bf = brute(root, p);
    max_err = std::max(max_err, std::abs(std::abs(sp.gap) - bf));
    ASSERT_NEAR(std::abs(sp.gap), bf, kTol) << p.transpose();
    const bool inside = r < root.radius_at(x) && x >= prm.x0 && x <= prm.x1;
    ASSERT_EQ(sp.gap < 0, inside) << p.transpose();
    ASSERT_NEAR(sp.normal.norm(), 1, 1e-12);
    // p − gap n is on the surface (within tolerance)
    const Vec3 q = p - sp.gap * sp.normal;
    ASSERT_NEAR(std::hypot(q.y(), q.z()), root.radius_at(q.x()), 1e-9) << p.transpose();
    for (Real cutoff : {0.5e-3, 2e-3})
      if (std::abs(sp.gap) < cutoff) { ASSERT_TRUE(root.maybe_within(p, cutoff)); }
  }
  std::printf("[root] max |gap - brute| = %.3e m\n", max_err);
}
}  // namespace

TEST(ScrewRoot, ConstantMatchesBruteForce) { check(ScrewRoot::constant(0.01524, 0.0, 0.05)); }

TEST(ScrewRoot, TaperMatchesBruteForce) { check(ScrewRoot::taper(0.0, 0.01524, 0.05, 0.02)); }

TEST(ScrewRoot, FaceGapAndNormal) {
  const auto root = ScrewRoot::constant(0.015, 0, 0.1);
  const auto sp = root.closest(Vec3(0.05, 0, 0.02));
  EXPECT_NEAR(sp.gap, 0.005, 1e-15);
  EXPECT_NEAR((sp.normal - Vec3(0, 0, 1)).norm(), 0, 1e-15);
  EXPECT_EQ(sp.patch, ScrewRoot::kSurface);
  EXPECT_FALSE(root.maybe_within(Vec3(0.05, 0, 0.0205), 0.005));
  EXPECT_THROW(ScrewRoot::constant(0.015, 0.1, 0.0), std::invalid_argument);
}
