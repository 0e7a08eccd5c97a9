// A pellet shape made of overlapping spheres (a clump, or multi-sphere particle): the member
// spheres in the body's principal frame (centre of mass at the origin), the volume of their
// union and its principal moments of inertia, each with a rigorous error bound.
//
// Mass properties of the union (not the sum of the members: overlaps count once) come from a
// bracketing quadrature (union_moments in clump_shape.cpp): the (y, z) bounding rectangle is cut
// into N x N cells; on every line along x through a cell, a member's chord is an interval of fixed
// centre whose half-length lies between its values at the cell's farthest and nearest points, so
// the union of the short chords is inside the body and the union of the long ones contains it, on
// every line of the cell. Each integrand X^p Y^q Z^r, split into its positive and negative parts
// (each monotone in the chord set), gives lower and upper bounds of every zeroth, first and second
// moment about a point (the centre of mass, found in a first pass); interval arithmetic carries
// them to the inertia tensor about the centre of mass, and Weyl's inequality to the principal
// moments (|dI_k| <= ||dI||_F). The value used is the midpoint rule (the union of chords on each
// cell's centre line), which lies inside the bounds. The bounds shrink as O(h) with the cell
// size h, the midpoint value's error faster (measured: tests/physics/test_clump.cpp).
#pragma once
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "dem/core/vec3.hpp"

namespace fz::dem {

using Quat = Eigen::Quaternion<Real>;

struct ClumpShape {
  std::vector<Vec3> offset;   // member centres in the principal frame [m]
  std::vector<Real> radius;   // member radii [m]
  Real volume = 0;            // of the union [m^3]
  Vec3 inertia = Vec3::Zero();  // principal moments per unit density [m^5], ascending
  Real volume_error = 0;      // rigorous bound on |volume - true volume| [m^3]
  Real inertia_error = 0;     // rigorous bound on each principal moment's error [m^5]
  Real bounding_radius = 0;   // max |offset| + radius [m]
  bool exact = false;         // collinear members: closed form (errors are rounding only)

  std::size_t size() const { return radius.size(); }
  // The same shape scaled to hold the given volume [m^3] (lengths by (V/volume)^(1/3)).
  ClumpShape scaled_to_volume(Real target) const;
};

// Mass properties of the union of spheres (centres c, radii r, any frame), moved to the principal
// frame (axes ordered by ascending moment). Collinear centres (a dumbbell, the cylinder preset):
// exact (collinear_clump in clump_shape.cpp: piecewise polynomials integrated exactly), errors 0.
// Otherwise, or with cells > 0: the bracketing quadrature on cells x cells (400 when cells <= 0).
// Throws std::invalid_argument on no sphere, a non-positive radius, or a union that is not
// connected (a member that overlaps no other).
ClumpShape make_clump(const std::vector<Vec3>& centres, const std::vector<Real>& radii,
                      int cells = 0);

// The presets, of unit member radius (scale them with scaled_to_volume):
//  lentil: `spheres` (3 or 4) equal spheres with centres on a circle in a plane; aspect =
//          thickness / diameter of the union, in [0.3, 0.95].
//  cylinder: `spheres` (2 to 4) equal spheres on a line; aspect = length / diameter of the union,
//          in [1.05, 3].
ClumpShape lentil_clump(int spheres, Real aspect);
ClumpShape cylinder_clump(int spheres, Real aspect);

// Lower and upper bounds of the union's moments about a point: volume, first moments and the
// second-moment tensor, each as [lo, value, hi] with the midpoint-rule value between.
struct UnionMoments {
  Vec3 origin = Vec3::Zero();
  Real m0[3]{};                    // lo, value, hi
  Vec3 m1[3];                      // of the integral of (x - origin)
  Eigen::Matrix<Real, 3, 3> m2[3]; // of the integral of (x - origin)(x - origin)^T
};
UnionMoments union_moments(const std::vector<Vec3>& centres, const std::vector<Real>& radii,
                           int cells, const Vec3& origin);

}  // namespace fz::dem
