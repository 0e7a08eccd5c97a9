// The poured bed's surface, bulk density, packing and surface slope (see the header).
#include "dem/observers/poured_bed.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace fz::dem {

std::optional<PouredBed> measure_poured_bed(const System& sys) {
  const Vec3 g = sys.settings().gravity;
  if (!(g.norm() > 0)) return std::nullopt;
  const Vec3 up = -g.normalized();
  const CylinderInside* cyl = nullptr;
  const Plane* floor = nullptr;
  for (const auto& w : sys.walls()) {
    if (w.motion.moving()) continue;
    if (const auto* c = std::get_if<CylinderInside>(&w.shape);
        c && !cyl && std::abs(std::abs(c->axis.normalized().dot(up)) - 1) < 1e-9)
      cyl = c;
    if (const auto* p = std::get_if<Plane>(&w.shape);
        p && !floor && p->normal.normalized().dot(up) > 1 - 1e-9)
      floor = p;
  }
  const Particles& p = sys.particles();
  if (!cyl || !floor || p.size() == 0) return std::nullopt;

  const Real R = cyl->radius;
  const Vec3 base = floor->point;
  // Cylindrical coordinates about the cylinder's axis, heights above the floor.
  auto radial = [&](const Vec3& x) {
    const Vec3 d = x - cyl->point;
    return Vec3(d - up * up.dot(d));
  };
  Real d_mean = 0;
  for (std::size_t k = 0; k < p.size(); ++k) d_mean += 2 * p.radius[k];
  d_mean /= static_cast<Real>(p.size());

  const int rings = std::max(1, static_cast<int>(R / d_mean));
  const Real dr = R / rings;
  std::vector<int> sectors(rings);
  std::vector<std::size_t> first(rings + 1, 0);
  for (int r = 0; r < rings; ++r) {
    sectors[r] =
        std::max(1, static_cast<int>(2 * std::numbers::pi * (r + 0.5) * dr / (2 * d_mean)));
    first[r + 1] = first[r] + sectors[r];
  }
  std::vector<Real> top(first[rings], -1);
  PouredBed bed;
  bed.radius = R;
  Real mass = 0, volume = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec3 rv = radial(p.x[k]);
    const Real r = rv.norm();
    const Real h = up.dot(p.x[k] - base);
    if (r >= R || h < 0) continue;  // not in the cylinder
    ++bed.pellets;
    mass += p.mass[k];
    volume += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[k], 3);
    const int ring = std::min(rings - 1, static_cast<int>(r / dr));
    // Angle about the axis from any fixed pair of directions perpendicular to `up`.
    const Vec3 e1 = up.unitOrthogonal(), e2 = up.cross(e1);
    const Real phi = std::atan2(rv.dot(e2), rv.dot(e1)) + std::numbers::pi;  // [0, 2 pi]
    const int s =
        std::min(sectors[ring] - 1, static_cast<int>(phi / (2 * std::numbers::pi) * sectors[ring]));
    Real& t = top[first[ring] + s];
    t = std::max(t, h + p.radius[k]);
  }
  if (bed.pellets == 0) return std::nullopt;

  std::vector<Real> ring_h(rings, 0);
  Real area_h = 0, area = 0;
  for (int r = 0; r < rings; ++r) {
    Real sum = 0;
    for (int s = 0; s < sectors[r]; ++s) sum += std::max(Real(0), top[first[r] + s]);
    ring_h[r] = sum / sectors[r];
    const Real a = std::numbers::pi * ((r + 1) * (r + 1) - r * r) * dr * dr;
    area_h += a * ring_h[r];
    area += a;
  }
  bed.surface_height = area_h / area;
  const Real bed_volume = std::numbers::pi * R * R * bed.surface_height;
  bed.bulk_density = bed_volume > 0 ? mass / bed_volume : 0;
  bed.packing_fraction = bed_volume > 0 ? volume / bed_volume : 0;

  // Least-squares slope of ring height against ring radius, clear of the axis and the wall.
  Real sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (int r = 0; r < rings; ++r) {
    const Real rc = (r + 0.5) * dr;
    if (rc < 2 * d_mean || rc > R - 2 * d_mean) continue;
    sx += rc, sy += ring_h[r], sxx += rc * rc, sxy += rc * ring_h[r], ++n;
  }
  if (n >= 2) {
    const Real slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    bed.surface_angle_deg = std::atan(-slope) * 180 / std::numbers::pi;
  }

  // Core packing: pellets with their centre at least 3 d from the wall, the floor and the surface.
  // (0 when the bed is too shallow for a core two diameters deep: too few pellets to count.)
  const Real clear = 3 * d_mean, rc = R - clear, z0 = clear, z1 = bed.surface_height - clear;
  if (rc > 0 && z1 - z0 >= 2 * d_mean) {
    Real v = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const Real h = up.dot(p.x[k] - base);
      if (radial(p.x[k]).norm() < rc && h > z0 && h < z1)
        v += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[k], 3);
    }
    bed.core_packing = v / (std::numbers::pi * rc * rc * (z1 - z0));
  }
  return bed;
}

}  // namespace fz::dem
