// Infinite circular cylinders about the axis through `point` along unit `axis`: the inside of a
// cylinder (a barrel: particles live inside) and the outside of one (a shaft: particles live outside).
#pragma once
#include <cmath>

#include "dem/walls/surface_point.hpp"

namespace fz::dem {

namespace detail {
// Radial offset of p from the axis (the component of p - point normal to the axis).
inline Vec3 radial_offset(const Vec3& p, const Vec3& point, const Vec3& axis) {
  const Vec3 d = p - point;
  return d - axis * axis.dot(d);
}
// A unit vector normal to the axis, for a point exactly on the axis (any direction is closest).
inline Vec3 any_normal_to(const Vec3& axis) {
  const Vec3 t = std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return (t - axis * axis.dot(t)).normalized();
}
}  // namespace detail

struct CylinderInside {
  Vec3 point = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();  // unit
  Real radius = 1;

  int patch_count() const { return 1; }
  bool maybe_within(const Vec3& p, Real cutoff) const {
    const Real rr = detail::radial_offset(p, point, axis).norm();
    return radius - rr < cutoff;
  }
  SurfacePoint closest(const Vec3& p) const {
    const Vec3 d = detail::radial_offset(p, point, axis);
    const Real rr = d.norm();
    const Vec3 out = rr > 0 ? Vec3(d / rr) : detail::any_normal_to(axis);
    return {radius - rr, -out, 0};
  }
};

struct CylinderOutside {
  Vec3 point = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();  // unit
  Real radius = 1;

  int patch_count() const { return 1; }
  bool maybe_within(const Vec3& p, Real cutoff) const {
    const Real rr = detail::radial_offset(p, point, axis).norm();
    return rr - radius < cutoff;
  }
  SurfacePoint closest(const Vec3& p) const {
    const Vec3 d = detail::radial_offset(p, point, axis);
    const Real rr = d.norm();
    const Vec3 out = rr > 0 ? Vec3(d / rr) : detail::any_normal_to(axis);
    return {rr - radius, out, 0};
  }
};

}  // namespace fz::dem
