// The barrel: the inside of the cylinder r = R_b about the x axis, in the LAB frame (it does not
// turn), endless along x, with an optional rectangular feed opening cut out where a vertical hopper
// throat meets it: centred at x = x_h, length l along x, width w across (in y), on the top (+z).
// The opening is the part of the cylinder with |x − x_h| < l/2, |y| < w/2, z > 0; its rim (the
// curve where the throat walls x = x_h ± l/2 and y = ±w/2 meet the cylinder) is a contact surface:
// two straight lines y = ±w/2, z = z_e = sqrt(R_b² − w²/4) parallel to the axis and two circular arcs
// in the planes x = x_h ± l/2. Open side: r < R_b, plus the throat column above the opening
// (|x − x_h| < l/2, |y| < w/2, z > 0), where a pellet sees no barrel face but only the rim.
//
// Exact closest point: the radial projection when it lands on the barrel (outside the opening);
// otherwise the distance function on the cylinder has no other local minimum, so the closest point
// is on the rim: clamp onto each line, clamp the angle onto each arc, take the nearest.
// Angles: y = r cos θ, z = r sin θ; the opening spans θ ∈ (θ_e, π − θ_e), cos θ_e = w / (2 R_b).
//
// One-sided (surface_point.hpp): a point outside the cylinder and outside the throat column gets
// the negative gap to the barrel and a normal back inwards, at any depth; but where the throat's
// walls (throat_walls.hpp, without a top) are nearer than the barrel, as beside the column above
// the barrel, the point belongs to those walls and the barrel answers no contact. Without this a
// pellet that had crossed a throat wall high up would be pulled down towards the barrel's surface
// tens of millimetres away.
#pragma once
#include "dem/core/vec3.hpp"
#include "dem/walls/surface_point.hpp"
#include "dem/walls/throat_walls.hpp"

namespace fz::dem {

struct BarrelParams {
  Real radius = 0;             // R_b [m]
  bool has_opening = false;
  Real opening_x = 0;          // x_h [m]
  Real opening_length = 0;     // l [m], along x
  Real opening_width = 0;      // w [m], across (y); must be < 2 R_b
};

class Barrel {
 public:
  enum Patch : int {
    kSurface = 0,
    kRimLinePlusY = 1,   // y = +w/2
    kRimLineMinusY = 2,  // y = −w/2
    kRimArcUpstream = 3,    // x = x_h − l/2
    kRimArcDownstream = 4,  // x = x_h + l/2
    kPatchCount = 5
  };

  explicit Barrel(const BarrelParams& params);  // throws std::invalid_argument

  bool maybe_within(const Vec3& p, Real cutoff) const;
  SurfacePoint closest(const Vec3& p) const;
  int patch_count() const { return params_.has_opening ? kPatchCount : 1; }

  bool in_throat_column(const Vec3& p) const;  // above the opening, inside the throat's walls
  bool open_side(const Vec3& p) const;
  const BarrelParams& params() const { return params_; }

 private:
  BarrelParams params_;
  Real ze_, th_e_;
  ThroatWalls throat_;  // the throat standing on the opening (has_opening only)
};

}  // namespace fz::dem
