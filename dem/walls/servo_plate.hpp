// The face of a stress-controlled plate (dem/boundaries/stress_servo.hpp moves it): the plane
// through `point` with unit `normal` into the pellets' side, whose candidate test reaches `reach`
// further than a fixed plane's, the travel the plate may make between neighbour-list rebuilds.
#pragma once
#include "dem/walls/surface_point.hpp"

namespace fz::dem {

struct ServoPlate {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  // unit
  Real reach = 0;               // [m], >= 0

  int patch_count() const { return 1; }
  bool maybe_within(const Vec3& p, Real cutoff) const {
    return (p - point).dot(normal) < cutoff + reach;
  }
  SurfacePoint closest(const Vec3& p) const { return {(p - point).dot(normal), normal, 0}; }
};

}  // namespace fz::dem
