// Sub-point set of the unit ball and the exact cap volumes (see sphere_sampling.hpp).
#include "dem/observers/sphere_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace fz::dem {
namespace {
constexpr Real kPi = std::numbers::pi_v<Real>;

// Inverse of the ball's marginal CDF F(t) = (t + 1)² (2 − t)/4 on [−1, 1], by bisection (set-up
// only; F is monotone).
Real marginal_quantile(Real q) {
  Real lo = -1, hi = 1;
  for (int i = 0; i < 60; ++i) {
    const Real m = 0.5 * (lo + hi);
    if ((m + 1) * (m + 1) * (2 - m) / 4 < q) {
      lo = m;
    } else {
      hi = m;
    }
  }
  return 0.5 * (lo + hi);
}
}  // namespace

Real sphere_volume(Real radius) { return 4 * kPi / 3 * radius * radius * radius; }

Real sphere_volume_beyond(Real radius, Real d) {
  if (d >= radius) return 0;
  if (d <= -radius) return sphere_volume(radius);
  const Real h = radius - d;  // cap height
  return kPi * h * h * (3 * radius - h) / 3;
}

Real sphere_volume_in_slab(Real radius, Real d_lo, Real d_hi) {
  if (d_hi <= d_lo) return 0;
  return sphere_volume_beyond(radius, d_lo) - sphere_volume_beyond(radius, d_hi);
}

SphereSampling::SphereSampling(int points) {
  if (points < 8) throw std::invalid_argument("SphereSampling: points must be >= 8");
  const std::size_t m = static_cast<std::size_t>(points);
  // (i + ½)/M and the R2 sequence: φ = the plastic number, the real root of x³ = x + 1.
  const Real phi3 = 1.32471795724474602596;
  const Real g1 = 1 / phi3, g2 = 1 / (phi3 * phi3);
  u_.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    const Real u = (i + 0.5) / m;
    const Real v = std::fmod(0.5 + g1 * i, 1.0), w = std::fmod(0.5 + g2 * i, 1.0);
    const Real r = std::cbrt(u), ct = 1 - 2 * v, st = std::sqrt(std::max<Real>(0, 1 - ct * ct));
    u_[i] = Vec3(r * st * std::cos(2 * kPi * w), r * st * std::sin(2 * kPi * w), r * ct);
  }
  std::vector<Real> quantile(m);
  for (std::size_t i = 0; i < m; ++i) quantile[i] = marginal_quantile((i + 0.5) / m);
  std::vector<std::size_t> order(m);
  constexpr int kPasses = 8;
  for (int pass = 0; pass < kPasses; ++pass) {
    for (int axis = 0; axis < 3; ++axis) {
      std::iota(order.begin(), order.end(), std::size_t{0});
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t i, std::size_t j) { return u_[i][axis] < u_[j][axis]; });
      for (std::size_t k = 0; k < m; ++k) u_[order[k]][axis] = quantile[k];
    }
    if (pass + 1 < kPasses) {
      for (Vec3& u : u_) {
        const Real r = u.norm();
        if (r > 1) u /= r;
      }
    }
  }
  w_ = sphere_volume(1) / static_cast<Real>(m);
}

}  // namespace fz::dem
