// Derivative-free minimisers for the brute-force references of the wall-geometry tests: golden-
// section search on an interval, and the distance from a point to a parametrised curve (a fine
// grid, then golden section around the best sample). Independent of the code under test.
#pragma once
#include <algorithm>
#include <cmath>

#include "dem/core/vec3.hpp"

namespace fz::test {

using dem::Real;
using dem::Vec3;

// Minimum of f on [lo, hi] after `iters` golden-section reductions; its argument in *arg if given.
template <class F>
Real golden(F&& f, Real lo, Real hi, int iters, Real* arg = nullptr) {
  const Real g = 0.5 * (std::sqrt(5.0) - 1);
  Real a = lo, b = hi, c = b - g * (b - a), d = a + g * (b - a);
  Real fc = f(c), fd = f(d);
  for (int i = 0; i < iters; ++i) {
    if (fc < fd) {
      b = d, d = c, fd = fc, c = b - g * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd, d = a + g * (b - a), fd = f(d);
    }
  }
  if (arg) *arg = fc < fd ? c : d;
  return std::min(fc, fd);
}

// min over s in [0, 1] of |p - curve(s)|: `samples` grid points, then golden section around the
// best one.
template <class C>
Real curve_min(const C& curve, const Vec3& p, int samples) {
  Real best = 1e300;
  int bi = 0;
  for (int i = 0; i <= samples; ++i) {
    const Real d = (p - curve(Real(i) / samples)).norm();
    if (d < best) best = d, bi = i;
  }
  return std::min(best, golden([&](Real s) { return (p - curve(s)).norm(); },
                               std::max<Real>(0, (bi - 1.0) / samples),
                               std::min<Real>(1, (bi + 1.0) / samples), 60));
}

}  // namespace fz::test
