// A flat wall: the plane through `point` with unit `normal` pointing into the open (particle) side.
#pragma once
#include "dem/walls/surface_point.hpp"

namespace fz::dem {

struct Plane {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  // unit

  int patch_count() const { return 1; }
  bool maybe_within(const Vec3& p, Real cutoff) const { return (p - point).dot(normal) < cutoff; }
  SurfacePoint closest(const Vec3& p) const { return {(p - point).dot(normal), normal, 0}; }
};

}  // namespace fz::dem
