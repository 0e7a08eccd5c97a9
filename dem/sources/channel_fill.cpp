// Channel fill by random sequential addition with a hash grid (periodic in x when the system is).
#include "dem/sources/channel_fill.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace fz::dem {


namespace {
struct Grid {
  Real h;
  Real period;  // > 0: wrap cell x index
  std::int64_t nx = 0;
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> cells;
  std::vector<Vec3> x;
  std::vector<Real> r;

  std::int64_t ix(Real v) const {
    std::int64_t i = static_cast<std::int64_t>(std::floor(v / h));
    if (nx > 0) i = ((i % nx) + nx) % nx;
    return i;
  }
  static std::int64_t key(std::int64_t i, std::int64_t j, std::int64_t k) {
    return (i * 73856093) ^ (j * 19349663) ^ (k * 83492791);
  }
  void add(const Vec3& p, Real rad) {
    cells[key(ix(p.x()), ix(p.y()), ix(p.z()))].push_back(static_cast<std::uint32_t>(x.size()));
    x.push_back(p);
    r.push_back(rad);
  }
  bool free(const Vec3& p, Real rad) const {
    const std::int64_t ci = static_cast<std::int64_t>(std::floor(p.x() / h));
    const std::int64_t cj = ix(p.y()), ck = ix(p.z());
    for (std::int64_t i = ci - 1; i <= ci + 1; ++i)
      for (std::int64_t j = cj - 1; j <= cj + 1; ++j)
        for (std::int64_t k = ck - 1; k <= ck + 1; ++k) {
          const std::int64_t ii = nx > 0 ? ((i % nx) + nx) % nx : i;
          const auto it = cells.find(key(ii, j, k));
          if (it == cells.end()) continue;
          for (auto q : it->second) {
            Vec3 d = x[q] - p;
            if (period > 0) d.x() -= period * std::nearbyint(d.x() / period);
            const Real c = rad + r[q];
            if (d.squaredNorm() < c * c) return false;
          }
        }
    return true;
  }
};
}  // namespace

InsertResult fill_channel(System& sys, const ChannelFillRequest& req, Random& rng) {
  const Real rmax = 0.5 * req.diameter * (1 + req.spread);
  const auto& p = sys.particles();
  Real hmax = rmax;
  for (std::size_t k = 0; k < p.size(); ++k) hmax = std::max(hmax, p.radius[k]);
  const Real period = sys.settings().period;
  Grid grid{2 * hmax, period, 0, {}, {}, {}};
  if (period > 0) {
    // Whole cells per period, so that the x index wraps exactly.
    grid.nx = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(period / grid.h)));
    grid.h = period / static_cast<Real>(grid.nx);
    if (grid.nx < 3) throw std::invalid_argument("fill_channel: period below three pellet diameters");
  }
  auto wrap = [&](Vec3 v) {
    if (period > 0) {
      const Real x0 = sys.settings().period_x0;
      v.x() -= period * std::floor((v.x() - x0) / period);
    }
    return v;
  };
  for (std::size_t k = 0; k < p.size(); ++k) grid.add(wrap(p.x[k]), p.radius[k]);

  InsertResult res;
  for (std::uint64_t n = 0; n < req.count; ++n) {
    const Real rad = 0.5 * req.diameter * (1 + req.spread * rng.uniform(-1, 1));
    const Real ri = req.inner_radius + rad, ro = req.outer_radius - rad;
    bool placed = false;
    for (std::uint64_t a = 0; a < req.max_attempts && !placed; ++a) {
      ++res.attempts;
      // Uniform in the annulus' volume: r^2 uniform.
      const Real rr = std::sqrt(rng.uniform(ri * ri, ro * ro));
      const Real th = rng.uniform(0, 2 * std::numbers::pi);
      const Real xx = period > 0 ? rng.uniform(req.x0, req.x1) : rng.uniform(req.x0 + rad, req.x1 - rad);
      const Vec3 c = wrap(Vec3(xx, rr * std::cos(th), rr * std::sin(th)));
      bool clear = true;
      for (const auto& w : sys.walls())
        if (wall_gap(w, c) < rad) {
          clear = false;
          break;
        }
      if (!clear || !grid.free(c, rad)) continue;
      sys.add_particle(c, req.velocity, rad, req.density);
      grid.add(c, rad);
      placed = true;
    }
    if (!placed) break;
    ++res.inserted;
  }
  return res;
}

}  // namespace fz::dem
