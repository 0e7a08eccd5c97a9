// Lattice fill (see lattice_fill.hpp): the sites sorted by height, ties (one lattice layer)
// shuffled from the seed; clumps on a lattice of their own spacing at random orientations.
#include "dem/sources/lattice_fill.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "dem/engine/free_space_grid.hpp"

namespace fz::dem {

namespace {

// Fisher-Yates from the seed, then a stable sort by layer: a layer's order stays random.
void lowest_first(std::vector<Vec3>& sites, Real layer, Random& rng) {
  for (std::size_t k = sites.size(); k > 1; --k) {
    const auto j = static_cast<std::size_t>(rng.uniform() * static_cast<double>(k));
    std::swap(sites[k - 1], sites[std::min(j, k - 1)]);
  }
  std::stable_sort(sites.begin(), sites.end(), [&](const Vec3& a, const Vec3& b) {
    return std::llround(a.z() / layer) < std::llround(b.z() / layer);
  });
}

Real sphere_volume(Real d) { return std::numbers::pi / 6 * d * d * d; }

// One spacing of the clump lattice (see lattice_fill.hpp).
ClumpLatticePlan plan_at(const System& sys, const ClumpLatticeRequest& req, Real fraction,
                         Random rng) {
  const ChannelRegion& ch = req.channel;
  const Real dmax = req.diameter * (1 + req.spread);
  const ClumpShape big = req.shape->scaled_to_volume(sphere_volume(dmax));
  Real rmin = big.radius[0], rmax = big.radius[0];
  for (Real r : big.radius) rmin = std::min(rmin, r), rmax = std::max(rmax, r);
  ClumpLatticePlan plan;
  plan.spacing_fraction = fraction;
  plan.spacing = fraction * 2 * big.bounding_radius;
  // Centres of mass at least the smallest member's radius inside: a pre-filter only, the members
  // are tested one by one below.
  auto sites = channel_lattice_sites(sys, ch, plan.spacing, rmin, Vec3::Zero());
  plan.sites = sites.size();
  lowest_first(sites, 1e-6 * dmax, rng);
  const Real len = ch.x1 - ch.x0;
  FreeSpaceGrid grid(2 * rmax, ch.periodic ? len : 0);
  std::vector<Vec3> at;
  for (const Vec3& c : sites) {
    const Real d = req.diameter * (1 + req.spread * rng.uniform(-1, 1));
    const ClumpShape shape = req.shape->scaled_to_volume(sphere_volume(d));
    for (int t = 0; t < req.tries; ++t) {
      const Quat q = uniform_rotation(rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1));
      const Eigen::Matrix3d R = q.toRotationMatrix();
      at.clear();
      bool ok = true;
      for (std::size_t s = 0; s < shape.size() && ok; ++s) {
        const Vec3 m = c + R * shape.offset[s];
        const Real r = shape.radius[s];
        const Real rho = std::hypot(m.y(), m.z());
        ok = rho >= ch.inner_radius + r && rho <= ch.outer_radius - r &&
             (ch.periodic || (m.x() >= ch.x0 + r && m.x() <= ch.x1 - r));
        const Vec3 g = m - Vec3(ch.x0, 0, 0);
        ok = ok && grid.free(g, r);
        for (std::size_t w = 0; w < sys.walls().size() && ok; ++w)
          ok = wall_gap(sys.walls()[w], m) >= r;
        at.push_back(g);
      }
      if (!ok) continue;
      for (std::size_t s = 0; s < shape.size(); ++s) grid.add(at[s], shape.radius[s]);
      plan.x.push_back(c);
      plan.q.push_back(q);
      plan.diameter.push_back(d);
      plan.solid_volume += shape.volume;
      break;
    }
  }
  return plan;
}

}  // namespace

ClumpLatticePlan plan_clump_lattice(const System& sys, const ClumpLatticeRequest& req,
                                    const Random& rng) {
  if (!req.shape || req.shape->size() == 0)
    throw std::invalid_argument("clump lattice: no clump shape");
  if (req.tries < 1) throw std::invalid_argument("clump lattice: tries < 1");
  ClumpLatticePlan best;
  for (int k = 0; k <= 8; ++k) {  // f = 0.800, 0.825, ..., 1.000
    auto plan = plan_at(sys, req, 0.80 + 0.025 * k, rng);
    if (plan.size() > best.size()) best = std::move(plan);
  }
  return best;
}

std::uint64_t fill_channel_clumps(System& sys, const ClumpLatticePlan& plan, const ClumpShape& shape,
                                  std::uint64_t count, Real density, const Vec3& velocity) {
  const std::uint64_t n = std::min<std::uint64_t>(count, plan.size());
  for (std::uint64_t k = 0; k < n; ++k)
    sys.add_clump(plan.x[k], velocity, plan.q[k], Vec3::Zero(),
                  shape.scaled_to_volume(sphere_volume(plan.diameter[k])), density);
  return n;
}

LatticeFillResult fill_channel_lattice(System& sys, const LatticeFillRequest& req, Random& rng) {
  LatticeFillResult res;
  const Real dmax = req.diameter * (1 + req.spread);
  res.dense = req.dense ? *req.dense : dense_channel_packing(sys, req.channel, dmax);
  auto sites =
      channel_lattice_sites(sys, req.channel, touching_spacing(dmax), 0.5 * dmax, res.dense.offset);
  lowest_first(sites, 1e-6 * dmax, rng);  // heights within 1e-6 dmax are one layer
  const std::uint64_t n = std::min<std::uint64_t>(req.count, sites.size());
  for (std::uint64_t k = 0; k < n; ++k) {
    const Real d = req.diameter * (1 + req.spread * rng.uniform(-1, 1));
    sys.add_particle(sites[k], req.velocity, 0.5 * d, req.density);
  }
  res.inserted = n;
  return res;
}

}  // namespace fz::dem
