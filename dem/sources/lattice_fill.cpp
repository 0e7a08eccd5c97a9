// Lattice fill (see lattice_fill.hpp): the sites sorted by height, ties (one lattice layer)
// shuffled from the seed.
#include "dem/sources/lattice_fill.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace fz::dem {

LatticeFillResult fill_channel_lattice(System& sys, const LatticeFillRequest& req, Random& rng) {
  LatticeFillResult res;
  const Real dmax = req.diameter * (1 + req.spread);
  res.dense = req.dense ? *req.dense : dense_channel_packing(sys, req.channel, dmax);
  auto sites =
      channel_lattice_sites(sys, req.channel, touching_spacing(dmax), 0.5 * dmax, res.dense.offset);
  // Fisher-Yates from the seed, then a stable sort by layer: a layer's order stays random.
  for (std::size_t k = sites.size(); k > 1; --k) {
    const auto j = static_cast<std::size_t>(rng.uniform() * static_cast<double>(k));
    std::swap(sites[k - 1], sites[std::min(j, k - 1)]);
  }
  const Real layer = 1e-6 * dmax;  // heights within this are one layer
  std::stable_sort(sites.begin(), sites.end(), [&](const Vec3& a, const Vec3& b) {
    return std::llround(a.z() / layer) < std::llround(b.z() / layer);
  });
  const std::uint64_t n = std::min<std::uint64_t>(req.count, sites.size());
  for (std::uint64_t k = 0; k < n; ++k) {
    const Real d = req.diameter * (1 + req.spread * rng.uniform(-1, 1));
    sys.add_particle(sites[k], req.velocity, 0.5 * d, req.density);
  }
  res.inserted = n;
  return res;
}

}  // namespace fz::dem
