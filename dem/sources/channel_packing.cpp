// Channel volume by quadrature and the clipped FCC lattice (see channel_packing.hpp).
#include "dem/sources/channel_packing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dem/engine/free_space_grid.hpp"

namespace fz::dem {

namespace {

bool clear_of_walls(const System& sys, const Vec3& c, Real radius) {
  for (const auto& w : sys.walls())
    if (wall_gap(w, c) < radius) return false;
  return true;
}

}  // namespace

Real channel_volume(const System& sys, const ChannelRegion& ch, int n_x, int n_r, int n_theta) {
  if (!(ch.x1 > ch.x0) || !(ch.outer_radius > ch.inner_radius) || n_x < 1 || n_r < 1 || n_theta < 1)
    throw std::invalid_argument("channel_volume: empty channel or resolution");
  const Real ri2 = ch.inner_radius * ch.inner_radius, ro2 = ch.outer_radius * ch.outer_radius;
  const Real annulus = std::numbers::pi * (ro2 - ri2) * (ch.x1 - ch.x0);
  // Equal-volume cells: uniform in x, r^2 and theta.
  std::size_t open = 0;
  for (int i = 0; i < n_x; ++i) {
    const Real x = ch.x0 + (ch.x1 - ch.x0) * (i + 0.5) / n_x;
    for (int j = 0; j < n_r; ++j) {
      const Real r = std::sqrt(ri2 + (ro2 - ri2) * (j + 0.5) / n_r);
      for (int k = 0; k < n_theta; ++k) {
        const Real th = 2 * std::numbers::pi * (k + 0.5) / n_theta;
        if (clear_of_walls(sys, Vec3(x, r * std::cos(th), r * std::sin(th)), 0)) ++open;
      }
    }
  }
  return annulus * static_cast<Real>(open) / (static_cast<Real>(n_x) * n_r * n_theta);
}

std::vector<Vec3> channel_lattice_sites(const System& sys, const ChannelRegion& ch, Real spacing,
                                        Real radius, const Vec3& offset) {
  if (!(spacing > 0) || !(radius > 0)) throw std::invalid_argument("lattice: spacing, radius");
  const Real a = spacing * std::numbers::sqrt2;  // cube edge of the FCC lattice
  const Real len = ch.x1 - ch.x0;
  const Real ax = a;
  static const Real basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  const Real R = ch.outer_radius;
  const Real rin = ch.inner_radius + radius, rout = ch.outer_radius - radius;
  const auto nx = static_cast<long>(std::ceil(len / ax)) + 1;
  const auto ny = static_cast<long>(std::ceil(2 * R / a)) + 2;
  std::vector<Vec3> out;
  for (long i = -1; i < nx; ++i)
    for (long j = -1; j < ny; ++j)
      for (long k = -1; k < ny; ++k)
        for (const auto& b : basis) {
          const Real x = ch.x0 + (i + b[0] + offset.x()) * ax;
          const Real y = -R + (j + b[1] + offset.y()) * a;
          const Real z = -R + (k + b[2] + offset.z()) * a;
          if (ch.periodic ? (x < ch.x0 || x >= ch.x1) : (x < ch.x0 + radius || x > ch.x1 - radius))
            continue;
          const Real r = std::hypot(y, z);
          if (r < rin || r > rout) continue;
          const Vec3 c(x, y, z);
          if (!clear_of_walls(sys, c, radius)) continue;
          out.push_back(c);
        }
  if (!ch.periodic) return out;
  // Across the period end: in order of x, a site whose sphere would overlap the periodic image
  // of one kept before it is left out (the layers at the upper end that do not fit).
  std::stable_sort(out.begin(), out.end(),
                   [](const Vec3& p, const Vec3& q) { return p.x() < q.x(); });
  FreeSpaceGrid grid(std::max(2 * radius, spacing), len);
  std::vector<Vec3> kept;
  kept.reserve(out.size());
  const Real r_test = 0.5 * spacing * (1 - 1e-9);  // touching neighbours are free
  for (const auto& c : out)
    if (grid.free(c - Vec3(ch.x0, 0, 0), r_test)) {
      grid.add(c - Vec3(ch.x0, 0, 0), r_test);
      kept.push_back(c);
    }
  return kept;
}

DensePacking dense_channel_packing(const System& sys, const ChannelRegion& ch, Real diameter,
                                   int offsets_per_axis) {
  if (offsets_per_axis < 1) throw std::invalid_argument("dense packing: offsets_per_axis");
  DensePacking best;
  const int n = offsets_per_axis;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vec3 off(static_cast<Real>(i) / n, static_cast<Real>(j) / n,
                       static_cast<Real>(k) / n);
        const auto sites =
            channel_lattice_sites(sys, ch, touching_spacing(diameter), 0.5 * diameter, off).size();
        if (sites > best.sites) {
          best.sites = sites;
          best.offset = off;
        }
      }
  best.channel_volume = channel_volume(sys, ch);
  best.packing_fraction = static_cast<Real>(best.sites) * std::numbers::pi / 6 * diameter *
                          diameter * diameter / best.channel_volume;
  return best;
}

}  // namespace fz::dem
