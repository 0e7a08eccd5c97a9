// Random sequential insertion with a hash grid for the overlap test.
#include "dem/engine/insertion.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/engine/free_space_grid.hpp"

namespace fz::dem {

namespace {
Vec3 sample(const BoxRegion& b, Real rad, Random& rng) {
  return {rng.uniform(b.lo.x() + rad, b.hi.x() - rad), rng.uniform(b.lo.y() + rad, b.hi.y() - rad),
          rng.uniform(b.lo.z() + rad, b.hi.z() - rad)};
}
Vec3 sample(const CylinderRegion& c, Real rad, Random& rng) {
  const Real rmax = c.radius - rad;
  for (;;) {  // rejection from the bounding square keeps the density uniform
    const Real u = rng.uniform(-rmax, rmax), v = rng.uniform(-rmax, rmax);
    if (u * u + v * v <= rmax * rmax)
      return c.base + Vec3(u, v, rng.uniform(rad, c.height - rad));
  }
}
}  // namespace

Real region_volume(const InsertRegion& region) {
  return std::visit(
      [](const auto& g) -> Real {
        using G = std::decay_t<decltype(g)>;
        if constexpr (std::is_same_v<G, BoxRegion>)
          return (g.hi - g.lo).prod();
        else
          return std::numbers::pi * g.radius * g.radius * g.height;
      },
      region);
}

InsertResult insert_random(System& sys, const InsertRequest& req, Random& rng) {
  const Real rmax = 0.5 * req.diameter * (1 + req.spread);
  const Particles& p = sys.particles();
  Real existing_max = 0;
  for (std::size_t k = 0; k < p.size(); ++k) existing_max = std::max(existing_max, p.radius[k]);
  FreeSpaceGrid grid(2 * std::max(rmax, existing_max));
  for (std::size_t k = 0; k < p.size(); ++k) grid.add(p.x[k], p.radius[k]);

  InsertResult res;
  if (req.clump) {
    // The largest clump must fit the region whole (sample() draws its centre inset by its reach).
    const Real reach =
        req.clump->scaled_to_volume(4.0 / 3.0 * std::numbers::pi * rmax * rmax * rmax).bounding_radius;
    const bool fits = std::visit(
        [&](const auto& g) {
          using G = std::decay_t<decltype(g)>;
          if constexpr (std::is_same_v<G, BoxRegion>)
            return (g.hi - g.lo).minCoeff() > 2 * reach;
          else
            return g.radius > reach && g.height > 2 * reach;
        },
        req.region);
    if (!fits)
      throw std::invalid_argument("insert: the region is smaller than a clump pellet (reach " +
                                  std::to_string(reach) + " m from its centre)");
    for (std::uint64_t n = 0; n < req.count; ++n) {
      const Real rad = 0.5 * req.diameter * (1 + req.spread * rng.uniform(-1, 1));
      const ClumpShape shape = req.clump->scaled_to_volume(4.0 / 3.0 * std::numbers::pi * rad * rad * rad);
      bool placed = false;
      for (std::uint64_t a = 0; a < req.max_attempts && !placed; ++a) {
        ++res.attempts;
        const Vec3 x =
            std::visit([&](const auto& g) { return sample(g, shape.bounding_radius, rng); }, req.region);
        const Quat q = uniform_rotation(rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1));
        const Eigen::Matrix3d R = q.toRotationMatrix();
        bool free = true;
        for (std::size_t s = 0; s < shape.size() && free; ++s)
          free = grid.free(x + R * shape.offset[s], shape.radius[s]);
        if (!free) continue;
        for (std::size_t s = 0; s < shape.size(); ++s) grid.add(x + R * shape.offset[s], shape.radius[s]);
        sys.add_clump(x, req.velocity, q, Vec3::Zero(), shape, req.density);
        placed = true;
      }
      if (!placed) break;
      ++res.inserted;
    }
    return res;
  }
  for (std::uint64_t n = 0; n < req.count; ++n) {
    const Real rad = 0.5 * req.diameter * (1 + req.spread * rng.uniform(-1, 1));
    bool placed = false;
    for (std::uint64_t a = 0; a < req.max_attempts && !placed; ++a) {
      ++res.attempts;
      const Vec3 x = std::visit([&](const auto& g) { return sample(g, rad, rng); }, req.region);
      if (grid.free(x, rad)) {
        grid.add(x, rad);
        sys.add_particle(x, req.velocity, rad, req.density);
        placed = true;
      }
    }
    if (!placed) break;
    ++res.inserted;
  }
  return res;
}

}  // namespace fz::dem
