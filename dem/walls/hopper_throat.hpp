// The hopper throat: four vertical walls of a rectangular throat above the barrel's feed opening,
// seen from the inside, in the LAB frame (same frame as Barrel). Walls x = x_h ∓ l/2 (upstream,
// downstream) and y = ∓w/2, each from where it meets the barrel cylinder r = R_b upwards. For
// contacts the walls have no top (a chimney, throat_walls.hpp): a pellet thrown up above z_top
// falls back into the column. z_top (D_b/2 + hopper.height) is the top of the fed part: the feed
// inserts just below it and the walls are drawn up to it. The walls' bottom edges are the barrel's
// rim: Barrel reports the rim as its own patches; here a closest point on a bottom edge carries
// patch kBottomEdge.
// Open side: inside the column |x − x_h| < l/2, |y| < w/2, z > 0, or inside the barrel (r < R_b).
// One-sided (surface_point.hpp): a point on the closed side gets the negative gap to the nearest
// wall and its normal back into the column, at any depth, unless the barrel is nearer (then the
// barrel takes it and the throat answers no contact; both act only on a tie within rounding).
//
// Exact closest point: per wall, the projection onto its plane when it lands in the wall's region,
// else the nearest point of the region's boundary (the vertical side lines and, for the x walls,
// the circular bottom arc y² + z² = R_b², z > 0, |y| ≤ w/2); the nearest wall wins.
#pragma once
#include "dem/core/vec3.hpp"
#include "dem/walls/barrel.hpp"
#include "dem/walls/surface_point.hpp"
#include "dem/walls/throat_walls.hpp"

namespace fz::dem {

struct HopperThroatParams {
  Real barrel_radius = 0;  // R_b [m]
  Real x = 0;              // x_h, throat centre along the axis [m]
  Real length = 0;         // l, along x [m]
  Real width = 0;          // w, across (y) [m], < 2 R_b
  Real z_top = 0;          // top of the fed part (feed, drawing) [m], > R_b; the walls go on above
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
  static Barrel barrel_for(const HopperThroatParams& prm);

  HopperThroatParams params_;
  ThroatWalls walls_;
  Barrel barrel_;  // the barrel the throat stands on: who takes a point behind both
  Real hl_, hw_, ze_;
};

}  // namespace fz::dem
