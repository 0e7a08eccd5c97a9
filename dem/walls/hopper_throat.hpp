// The hopper throat: four vertical walls of a rectangular throat above the barrel's feed opening,
// seen from the inside, in the LAB frame (same frame as Barrel). Walls x = x_h ∓ l/2 (upstream,
// downstream) and y = ∓w/2, each from where it meets the barrel cylinder r = R_b up to z_top. The
// throat is open at the top. The walls' bottom edges are the barrel's rim: Barrel reports the rim
// as its own patches; here a closest point on a bottom edge carries patch kBottomEdge so that the
// engine can skip it and not count the rim twice.
// Open side: inside the column |x − x_h| < l/2, |y| < w/2, or inside the barrel (r < R_b).
//
// Exact closest point: per wall, the projection onto its plane when it lands in the wall's region,
// else the nearest point of the region's boundary (segments and, for the x walls, the circular
// bottom arc y² + z² = R_b², z > 0, |y| ≤ w/2); the nearest wall wins.
#pragma once
#include "dem/core/vec3.hpp"
#include "dem/walls/surface_point.hpp"

namespace fz::dem {

struct HopperThroatParams {
  Real barrel_radius = 0;  // R_b [m]
  Real x = 0;              // x_h, throat centre along the axis [m]
  Real length = 0;         // l, along x [m]
  Real width = 0;          // w, across (y) [m], < 2 R_b
  Real z_top = 0;          // top of the walls [m], > R_b
};

class HopperThroat {
 public:
  enum Patch : int {
    kUpstreamWall = 0,    // x = x_h − l/2, normal +x
    kDownstreamWall = 1,  // x = x_h + l/2, normal −x
    kMinusYWall = 2,      // y = −w/2, normal +y
    kPlusYWall = 3,       // y = +w/2, normal −y
    kBottomEdge = 4,      // where a wall meets the barrel: the rim, also reported by Barrel
    kPatchCount = 5
  };

  explicit HopperThroat(const HopperThroatParams& params);  // throws std::invalid_argument

  bool maybe_within(const Vec3& p, Real cutoff) const;
  SurfacePoint closest(const Vec3& p) const;
  int patch_count() const { return kPatchCount; }

  bool open_side(const Vec3& p) const;
  const HopperThroatParams& params() const { return params_; }

 private:
  HopperThroatParams params_;
  Real hl_, hw_, ze_, th_e_;
};

}  // namespace fz::dem
