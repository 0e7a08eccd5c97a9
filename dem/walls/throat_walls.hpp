// The four walls of a rectangular hopper throat standing on the barrel, as one piece of geometry
// shared by the barrel (which must know where the throat takes over from it) and the throat walls
// themselves: walls x = x_h ∓ l/2 (|y| ≤ w/2) and y = ∓w/2 (|x − x_h| ≤ l/2), each from where it
// meets the barrel cylinder r = R_b (a circular arc for the x walls, the straight line z = z_e for
// the y walls, z_e = sqrt(R_b² − w²/4)) upwards WITHOUT a top: for contacts the throat is a
// chimney. The region the pellets live in, barrel ∪ column, is then closed: a pellet thrown up
// out of the fed part of the hopper falls back into the column instead of leaving over the walls'
// top edge (hopper.height is where the feed inserts and how high the walls are drawn).
//
// nearest(): exact closest point of the four wall regions (the in-plane projection when it lands
// in a wall's region, else the nearest point of its boundary: the two vertical side lines and,
// for the x walls, the bottom arc), the nearest wall winning (first one on a tie).
#pragma once
#include "dem/core/vec3.hpp"

namespace fz::dem {

class ThroatWalls {
 public:
  enum Wall : int { kUpstream = 0, kDownstream = 1, kMinusY = 2, kPlusY = 3 };
  struct Nearest {
    Real d2 = 0;           // squared distance [m²]
    Vec3 q = Vec3::Zero();  // the closest point
    int wall = 0;          // Wall
    bool face = false;     // inside the wall's region (not on its boundary)
    bool bottom = false;   // on the bottom edge (where the wall meets the barrel: the rim)
  };

  ThroatWalls() = default;
  // Needs 0 < width < 2 radius and length > 0 (the owners check).
  ThroatWalls(Real barrel_radius, Real x, Real length, Real width);

  Nearest nearest(const Vec3& p) const;
  // Inside the column |x − x_h| < l/2, |y| < w/2, z > 0 (open strictly).
  bool in_column(const Vec3& p) const;
  // Unit normal of a wall, pointing into the column.
  static Vec3 inward(int wall);

  Real half_length() const { return hl_; }
  Real half_width() const { return hw_; }
  Real rim_height() const { return ze_; }  // z_e

 private:
  Real R_ = 0, x_ = 0, hl_ = 0, hw_ = 0, ze_ = 0, th_e_ = 0;
};

}  // namespace fz::dem
