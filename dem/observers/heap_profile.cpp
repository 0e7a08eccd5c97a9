// The heap's surface profile and angle of repose (see the header).
#include "dem/observers/heap_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace fz::dem {

std::optional<HeapProfile> heap_profile(const std::vector<Vec3>& x, const std::vector<Real>& radius,
                                        Real toe, Real cap) {
  HeapProfile hp;
  Real d = 0;
  Vec3 c = Vec3::Zero();
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k].z() < 0) continue;
    ++hp.pellets;
    d += 2 * radius[k];
    c += x[k];
  }
  if (hp.pellets == 0) return std::nullopt;
  d /= static_cast<Real>(hp.pellets);
  c /= static_cast<Real>(hp.pellets);
  c.z() = 0;
  hp.axis_point = c;
  hp.ring_width = d;
  Real rmax = 0;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (x[k].z() >= 0) rmax = std::max(rmax, std::hypot(x[k].x() - c.x(), x[k].y() - c.y()));
  const int rings = static_cast<int>(rmax / d) + 1;
  std::vector<int> sectors(rings);
  std::vector<std::size_t> first(rings + 1, 0);
  for (int r = 0; r < rings; ++r) {
    sectors[r] = std::max(1, static_cast<int>(std::lround(std::numbers::pi * (r + 0.5))));
    first[r + 1] = first[r] + sectors[r];
  }
  std::vector<Real> top(first[rings], 0);
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k].z() < 0) continue;
    const Real dx = x[k].x() - c.x(), dy = x[k].y() - c.y();
    const int ring = std::min(rings - 1, static_cast<int>(std::hypot(dx, dy) / d));
    const Real phi = std::atan2(dy, dx) + std::numbers::pi;  // [0, 2 pi]
    const int s = std::min(sectors[ring] - 1,
                           static_cast<int>(phi / (2 * std::numbers::pi) * sectors[ring]));
    Real& t = top[first[ring] + s];
    t = std::max(t, x[k].z() + radius[k]);
  }
  hp.ring_height.assign(rings, 0);
  int apex = 0;
  for (int r = 0; r < rings; ++r) {
    Real sum = 0;
    for (int s = 0; s < sectors[r]; ++s) sum += top[first[r] + s];
    hp.ring_height[r] = sum / sectors[r];
    if (hp.ring_height[r] > hp.ring_height[apex]) apex = r;
  }
  hp.apex_height = hp.ring_height[apex];
  for (int r = apex; r < rings && hp.ring_height[r] >= d; ++r) hp.toe_radius = (r + 1) * d;
  // The flank's least-squares line (rings outside the apex, between toe and cap).
  Real sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  int n = 0;
  // The toe: below toe x apex, or below 1.5 d (a spread layer one pellet thick, its tops at d).
  const Real toe_h = std::max(toe * hp.apex_height, 1.5 * d);
  for (int r = apex; r < rings; ++r) {
    const Real h = hp.ring_height[r];
    if (h < toe_h) break;
    if (h > cap * hp.apex_height) continue;
    const Real rc = (r + 0.5) * d;
    sx += rc, sy += h, sxx += rc * rc, sxy += rc * h, syy += h * h, ++n;
  }
  hp.fitted_rings = n;
  if (n < 2) {  // no flank (a level layer, a heap a ring or two wide): no angle
    hp.angle_deg = hp.angle_standard_error_deg = std::numeric_limits<Real>::quiet_NaN();
    return hp;
  }
  const Real sdx = n * sxx - sx * sx;
  const Real slope = (n * sxy - sx * sy) / sdx;
  hp.angle_deg = std::atan(-slope) * 180 / std::numbers::pi;
  if (n > 2) {  // the slope's standard error from the residuals, through d(atan s)/ds
    const Real icpt = (sy - slope * sx) / n;
    const Real sse = std::max(Real(0), syy - icpt * sy - slope * sxy);
    const Real se = std::sqrt(sse / (n - 2) * n / sdx);
    hp.angle_standard_error_deg = se / (1 + slope * slope) * 180 / std::numbers::pi;
  } else {
    hp.angle_standard_error_deg = std::numeric_limits<Real>::quiet_NaN();
  }
  return hp;
}

std::optional<HeapProfile> measure_heap(const System& sys, Real toe, Real cap) {
  const Vec3 g = sys.settings().gravity;
  if (!(g.norm() > 0)) return std::nullopt;
  const Vec3 up = -g.normalized();
  const Plane* floor = nullptr;
  for (const auto& w : sys.walls()) {
    if (const auto* cyl = std::get_if<CylinderInside>(&w.shape);
        cyl && std::abs(std::abs(cyl->axis.normalized().dot(up)) - 1) < 1e-9)
      return std::nullopt;  // a bed in a cylinder, not a heap
    if (const auto* p = std::get_if<Plane>(&w.shape);
        p && !floor && !w.motion.moving() && p->normal.normalized().dot(up) > 1 - 1e-9)
      floor = p;
  }
  const Particles& p = sys.particles();
  if (!floor || p.size() == 0) return std::nullopt;
  // Coordinates with the floor at z = 0 and z along `up`.
  const Vec3 e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  std::vector<Vec3> x(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec3 r = p.x[k] - floor->point;
    x[k] = Vec3(r.dot(e1), r.dot(e2), r.dot(up));
  }
  auto hp = heap_profile(x, p.radius, toe, cap);
  if (hp) hp->axis_point = floor->point + e1 * hp->axis_point.x() + e2 * hp->axis_point.y();
  return hp;
}

}  // namespace fz::dem
