// A heap poured onto a floor: its surface profile and the angle of repose, as the bench test
// measures it (a funnel pours the pellets onto a plate; the angle is read off the heap's flank).
// This is the measurement a user calibrates the pellets' rolling friction with
// (docs/pellet-shape.md, "Calibrating mu_r from an angle of repose").
#pragma once
#include <optional>
#include <vector>

#include "dem/engine/system.hpp"

namespace fz::dem {

struct HeapProfile {
  Vec3 axis_point = Vec3::Zero();  // the heap's axis: the pellets' centroid, on the floor [m]
  Real ring_width = 0;             // one mean member diameter [m]
  std::vector<Real> ring_height;   // surface height of each ring above the floor [m]
  Real apex_height = 0;            // the highest ring [m]
  Real toe_radius = 0;             // outer edge of the last ring at least one diameter high [m]
  Real angle_deg = 0;              // the angle of repose: the flank's least-squares slope
  Real angle_standard_error_deg = 0;  // of the fitted slope, carried to the angle (NaN: 2 rings)
  int fitted_rings = 0;
  std::size_t pellets = 0;         // members on the floor's side of it
};

// The heap on the first plane wall of `sys` that faces up (against gravity), when there is no
// vertical cylinder_inside round it (that is a poured bed, poured_bed.hpp); nullopt when there is
// no such floor or no pellet. Without two rings on the flank the angle and its error are NaN.
// Surface: rings of one mean diameter d in width about the axis through the pellets' centroid,
// each cut into sectors about 2 d long; a sector's height is its highest pellet top (z + r, 0 when
// empty), a ring's the mean of its sectors. The flank: the rings outside the highest one whose
// height lies below `cap` of the apex height, up to the first ring below the toe: `toe` of the
// apex height or 1.5 d, whichever is higher (the cap's rounding, and the toe's layer one pellet
// thick and its scattered pellets, are left out); the angle is atan(-slope) of their
// least-squares line of height against radius.
std::optional<HeapProfile> measure_heap(const System& sys, Real toe = 0.2, Real cap = 0.8);

// The same profile and fit from pellet positions and radii on a floor at height 0 with `up` = +z
// (the observer above with the walls found; exposed for tests).
std::optional<HeapProfile> heap_profile(const std::vector<Vec3>& x, const std::vector<Real>& radius,
                                        Real toe = 0.2, Real cap = 0.8);

}  // namespace fz::dem
