// The dense packing of a screw channel: how many pellets of one diameter the channel holds when
// they are stacked as densely as a regular packing allows, as a solid fraction of the channel.
// The channel is the annulus between the screw root and the barrel over an axial range, less what
// the walls of a System occupy there (flights, end plates); its volume is integrated by a midpoint
// rule over (x, r^2, theta) against the walls' signed gaps. The packing is a face-centred cubic
// lattice of touching spheres (nearest-neighbour distance = the diameter; the densest packing of
// equal spheres, pi/sqrt(18) = 0.7405 in bulk, Hales 2005) with its cube axes along x, y, z,
// clipped to the sites whose sphere lies clear of every wall, best over a grid of lattice
// offsets. The walls cost the lattice its outermost layers, so a shallow channel's dense packing
// lies well below 0.74 (the seed's screw: about 0.49 for 3 mm pellets). Shared by the channel's
// lattice fill (lattice_fill.hpp) and whoever needs the channel's fill level against its densest
// (a plug criterion, a degree of fill).
#pragma once
#include <cstddef>
#include <vector>

#include "dem/engine/system.hpp"

namespace fz::dem {

struct ChannelRegion {
  Real x0 = 0, x1 = 0;    // axial range [m]; periodic: the period [x0, x1)
  Real inner_radius = 0;  // screw root radius [m]
  Real outer_radius = 0;  // barrel radius [m]
  bool periodic = false;  // the lattice repeats over [x0, x1) (a whole number of cells)
};

// The channel's volume [m^3]: the annulus over [x0, x1) less the points inside any wall of sys
// (wall_gap < 0, at the walls' current angles). n_x, n_r, n_theta: midpoint cells (the default
// resolves a flight of a tenth of a lead to about 0.1 % of the volume).
Real channel_volume(const System& sys, const ChannelRegion& ch, int n_x = 240, int n_r = 12,
                    int n_theta = 180);

// Centres of an FCC lattice of nearest-neighbour distance `spacing` (cube edge spacing sqrt 2,
// shifted by offset in units of the cube edge) whose spheres of radius `radius` lie inside the
// annulus and clear of every wall of sys. With ch.periodic centres lie in [x0, x1) and the sites
// at the upper end that would overlap the periodic images of those at the lower end are left out
// (in order of x: at most the last lattice layer); otherwise centres keep `radius` from x0 and
// x1 as well. Ordered by x.
std::vector<Vec3> channel_lattice_sites(const System& sys, const ChannelRegion& ch, Real spacing,
                                        Real radius, const Vec3& offset);

// The lattice spacing of touching spheres of `diameter`: a part in 1e9 more, so that rounding
// never makes two neighbours overlap.
inline Real touching_spacing(Real diameter) { return diameter * (1 + 1e-9); }

struct DensePacking {
  std::size_t sites = 0;       // lattice sites in the channel (the densest offset)
  Real channel_volume = 0;     // [m^3]
  Real packing_fraction = 0;   // sites x pi d^3 / 6 / channel_volume
  Vec3 offset = Vec3::Zero();  // the densest offset (units of the cube edge)
};

// The channel's dense packing for spheres of `diameter`: the most sites of
// channel_lattice_sites(spacing = touching_spacing(diameter), radius = diameter / 2) over
// offsets_per_axis^3 offsets evenly spaced within a cube (the first of the most, in x-major order).
DensePacking dense_channel_packing(const System& sys, const ChannelRegion& ch, Real diameter,
                                   int offsets_per_axis = 3);

}  // namespace fz::dem
