// SphereSampling: weights sum to the exact volume; the sub-sampled volume beyond a plane against
// the exact cap formula (axis-normal planes: ≤ 1/(2M) by construction; oblique planes: the
// measured error, printed and bounded); packing fractions of simple cubic and FCC lattices in
// axis-aligned bins that cut spheres against the analytic values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "dem/observers/sphere_sampling.hpp"

using fz::dem::Real;
using fz::dem::sphere_volume;
using fz::dem::sphere_volume_beyond;
using fz::dem::sphere_volume_in_slab;
using fz::dem::SphereSampling;
using fz::dem::Vec3;

namespace {
constexpr Real kPi = std::numbers::pi_v<Real>;

// Largest and rms error of the sampled cap fraction over `dirs` directions and 2001 offsets.
void cap_errors(const SphereSampling& s, const std::vector<Vec3>& dirs, Real& worst, Real& rms) {
  worst = 0;
  Real sum2 = 0;
  long n = 0;
  for (const Vec3& dir : dirs) {
    std::vector<Real> pr;
    for (const Vec3& u : s.unit_points()) pr.push_back(dir.dot(u));
    std::sort(pr.begin(), pr.end());
    for (int j = 0; j <= 2000; ++j) {
      const Real d = -1 + 2.0 * j / 2000;
      const Real above = static_cast<Real>(pr.end() - std::upper_bound(pr.begin(), pr.end(), d));
      const Real e = above / pr.size() - sphere_volume_beyond(1, d) / sphere_volume(1);
      worst = std::max(worst, std::abs(e));
      sum2 += e * e;
      ++n;
    }
  }
  rms = std::sqrt(sum2 / n);
}
}  // namespace

TEST(SphereSampling, CapFormula) {
  EXPECT_DOUBLE_EQ(sphere_volume_beyond(2.0, 0.0), sphere_volume(2.0) / 2);
  EXPECT_DOUBLE_EQ(sphere_volume_beyond(2.0, 2.5), 0.0);
  EXPECT_DOUBLE_EQ(sphere_volume_beyond(2.0, -2.5), sphere_volume(2.0));
  // Cap of height h: π h² (3R − h)/3 against a direct integral of π (R² − t²) dt.
  const Real R = 1.3, d = 0.4;
  Real integral = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const Real t = d + (R - d) * (i + 0.5) / n;
    integral += kPi * (R * R - t * t) * (R - d) / n;
  }
  EXPECT_NEAR(sphere_volume_beyond(R, d), integral, 1e-9);
  EXPECT_NEAR(sphere_volume_in_slab(R, -0.2, 0.4),
              sphere_volume_beyond(R, -0.2) - sphere_volume_beyond(R, 0.4), 1e-15);
}

TEST(SphereSampling, WeightsSumToTheVolumeAndPointsFillTheBall) {
  for (int m : {64, 256, 1024}) {
    const SphereSampling s(m);
    ASSERT_EQ(s.size(), static_cast<std::size_t>(m));
    Real total = 0, rmax = 0;
    Vec3 centroid = Vec3::Zero();
    s.for_each(Vec3(1, 2, 3), 0.5, Eigen::Matrix3d::Identity(), [&](const Vec3& q, Real w) {
      total += w;
      centroid += w * q;
      rmax = std::max(rmax, (q - Vec3(1, 2, 3)).norm() / 0.5);
    });
    EXPECT_NEAR(total, sphere_volume(0.5), 1e-14);
    EXPECT_LT((centroid / total - Vec3(1, 2, 3)).norm(), 1e-12);  // unbiased
    EXPECT_LT(rmax, 1.02);
    std::printf("[ sampling ] M = %d: points reach %.4f R\n", m, rmax);
  }
}

TEST(SphereSampling, SlabVolumeAgainstTheCapFormula) {
  const SphereSampling s;  // default M
  const Real m = static_cast<Real>(s.size());
  // Planes normal to a local axis: stratified, error ≤ 1/(2M) of the sphere volume.
  Real worst_axis, rms_axis;
  cap_errors(s, {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(), -Vec3::UnitX()}, worst_axis,
             rms_axis);
  EXPECT_LE(worst_axis, 0.5 / m + 1e-12);
  EXPECT_LT(worst_axis, 1e-3);
  // Oblique planes: the point set's discrepancy.
  std::mt19937_64 rng(2);
  std::normal_distribution<Real> g;
  std::vector<Vec3> dirs;
  for (int i = 0; i < 200; ++i) dirs.push_back(Vec3(g(rng), g(rng), g(rng)).normalized());
  Real worst, rms;
  cap_errors(s, dirs, worst, rms);
  std::printf(
      "[ sampling ] M = %.0f, cap volume error / sphere volume: axis-normal planes worst "
      "%.2e rms %.2e; oblique planes worst %.2e rms %.2e\n",
      m, worst_axis, rms_axis, worst, rms);
  EXPECT_LT(worst, 3e-2);
  EXPECT_LT(rms, 5e-3);
  // A slab (two axis-normal planes) of a sphere of radius 2 mm at a few positions.
  const Real R = 2e-3;
  for (Real lo : {-1.9e-3, -0.7e-3, 0.3e-3}) {
    Real v = 0;
    s.for_each(Vec3(0.01, 0, 0), R, Eigen::Matrix3d::Identity(), [&](const Vec3& q, Real w) {
      const Real t = q.y();
      if (t > lo && t < lo + 1e-3) v += w;
    });
    EXPECT_LT(std::abs(v - sphere_volume_in_slab(R, lo, lo + 1e-3)), 1e-3 * sphere_volume(R));
  }
}

namespace {
// Packing fraction in the box bin [lo, hi]³ of unit-radius spheres at `centres`, by sub-points.
Real sampled_packing(const SphereSampling& s, const std::vector<Vec3>& centres, const Vec3& lo,
                     const Vec3& hi) {
  Real v = 0;
  for (const Vec3& c : centres) {
    if ((c.array() + 1 < lo.array()).any() || (c.array() - 1 > hi.array()).any()) continue;
    const bool whole = (c.array() - 1 >= lo.array()).all() && (c.array() + 1 <= hi.array()).all();
    if (whole) {
      v += sphere_volume(1);
      continue;
    }
    s.for_each(c, 1.0, Eigen::Matrix3d::Identity(), [&](const Vec3& q, Real w) {
      if ((q.array() >= lo.array()).all() && (q.array() < hi.array()).all()) v += w;
    });
  }
  return v / (hi - lo).prod();
}

// Exact packing in the bin: each sphere's volume is separable in a box only through caps, so sum
// the sampled-free value from the slab formula along each axis where only ONE axis cuts a sphere
// (bins chosen so): returns NaN if a sphere is cut by two axes.
Real exact_packing_single_cuts(const std::vector<Vec3>& centres, const Vec3& lo, const Vec3& hi) {
  Real v = 0;
  for (const Vec3& c : centres) {
    int cuts = 0, axis = -1;
    bool out = false;
    for (int a = 0; a < 3; ++a) {
      if (c[a] + 1 <= lo[a] || c[a] - 1 >= hi[a]) out = true;
      if (c[a] - 1 < lo[a] || c[a] + 1 > hi[a]) {
        ++cuts;
        axis = a;
      }
    }
    if (out) continue;
    if (cuts == 0) {
      v += sphere_volume(1);
    } else if (cuts == 1) {
      v += sphere_volume_in_slab(1, lo[axis] - c[axis], hi[axis] - c[axis]);
    } else {
      return std::numeric_limits<Real>::quiet_NaN();
    }
  }
  return v / (hi - lo).prod();
}

std::vector<Vec3> lattice(bool fcc, Real spacing, int n) {
  std::vector<Vec3> c;
  std::vector<Vec3> basis = {Vec3::Zero()};
  if (fcc) basis = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = -n; k <= n; ++k)
        for (const Vec3& b : basis) c.push_back(spacing * (Vec3(i, j, k) + b));
  return c;
}
}  // namespace

TEST(SphereSampling, LatticePackingFractionsInCuttingBins) {
  const SphereSampling s;
  // Simple cubic, touching unit spheres: spacing 2, φ = π/6. FCC, touching: cube edge 2√2,
  // φ = π/(3√2). Bins span whole periods in every direction but are offset so that their faces
  // cut spheres (at unequal depths): the analytic fraction is then exact.
  struct Case {
    bool fcc;
    Real spacing, phi;
  };
  for (const Case& k :
       {Case{false, 2.0, kPi / 6}, Case{true, 2 * std::sqrt(2.0), kPi / (3 * std::sqrt(2.0))}}) {
    const std::vector<Vec3> centres = lattice(k.fcc, k.spacing, 6);
    for (const Vec3& off : {Vec3(0.37, -0.81, 0.52), Vec3(-0.2, 0.45, 0.9), Vec3(0.7, 0.1, -0.3)}) {
      for (int periods : {2, 3}) {
        const Vec3 lo = off, hi = off + Vec3::Constant(periods * k.spacing);
        const Real phi = sampled_packing(s, centres, lo, hi);
        EXPECT_NEAR(phi, k.phi, 1e-3) << (k.fcc ? "fcc" : "sc") << " periods " << periods;
      }
    }
  }
  // Slab bins (one axis cut, whole periods in the others) of non-integer width: the exact
  // fraction from the cap formula, not π/6, and the sub-points match it.
  const std::vector<Vec3> sc = lattice(false, 2.0, 6);
  for (Real width : {1.3, 2.7, 4.55}) {
    const Vec3 lo(0.31, -4.0 + 1.0, -4.0 + 1.0), hi(0.31 + width, 4.0 + 1.0, 4.0 + 1.0);
    const Real exact = exact_packing_single_cuts(sc, lo, hi);
    ASSERT_FALSE(std::isnan(exact));
    EXPECT_NEAR(sampled_packing(s, sc, lo, hi), exact, 1e-3) << "width " << width;
  }
}
