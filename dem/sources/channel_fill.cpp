// Channel fill by random sequential addition (the free-space grid is periodic in x when the
// system is).
#include "dem/sources/channel_fill.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "dem/engine/free_space_grid.hpp"

namespace fz::dem {

InsertResult fill_channel(System& sys, const ChannelFillRequest& req, Random& rng) {
  const Real rmax = 0.5 * req.diameter * (1 + req.spread);
  const auto& p = sys.particles();
  Real hmax = rmax;
  for (std::size_t k = 0; k < p.size(); ++k) hmax = std::max(hmax, p.radius[k]);
  const Real period = sys.settings().period;
  FreeSpaceGrid grid(2 * hmax, period);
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
