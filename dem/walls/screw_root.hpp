// The screw root: the outside of a surface of revolution r = R(x) about the screw axis (+x) over
// [x0, x1], constant (R0 = R1) or a linear taper R(x) from R0 at x0 to R1 at x1 (a cone frustum), in
// the screw's rotating frame. Only the lateral surface is a wall; its end circles are edges (the
// shank beyond the ends, or an end plate, are other walls). Open side: outside the solid
// {r ≤ R(x), x0 ≤ x ≤ x1}.
//
// Exact closest point: for ρ > 0 the closest point of a surface of revolution lies in the query's
// meridian half-plane, where the surface is the segment (x0, R0)–(x1, R1); project (p_x, ρ) onto it.
#pragma once
#include "dem/core/vec3.hpp"
#include "dem/walls/surface_point.hpp"

namespace fz::dem {

struct ScrewRootParams {
  Real x0 = 0, x1 = 0;            // axial extent [m], x0 < x1
  Real radius0 = 0, radius1 = 0;  // R(x0), R(x1) [m]; equal for a constant root
};

class ScrewRoot {
 public:
  enum Patch : int { kSurface = 0, kStartRim = 1, kEndRim = 2, kPatchCount = 3 };

  explicit ScrewRoot(const ScrewRootParams& params);  // throws std::invalid_argument
  static ScrewRoot constant(Real radius, Real x0, Real x1) {
    return ScrewRoot(ScrewRootParams{x0, x1, radius, radius});
  }
  static ScrewRoot taper(Real x0, Real radius0, Real x1, Real radius1) {
    return ScrewRoot(ScrewRootParams{x0, x1, radius0, radius1});
  }

  bool maybe_within(const Vec3& p, Real cutoff) const;
  SurfacePoint closest(const Vec3& p) const;
  int patch_count() const { return kPatchCount; }

  Real radius_at(Real x) const;  // R(x), x clamped to [x0, x1]
  const ScrewRootParams& params() const { return params_; }

 private:
  ScrewRootParams params_;
  Real len_, tx_, tr_;  // segment length and unit direction (x, r) of the meridian profile
  Real rmin_, rmax_;
};

}  // namespace fz::dem
