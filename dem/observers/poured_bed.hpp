// The bed a pour leaves in a vertical cylinder on a floor: its surface height, bulk density,
// packing and the slope of its surface. These are what a user measures on the bench (a cylinder
// filled by pouring and weighed; a heap's angle of repose) to calibrate the pellets' rolling
// friction (docs/contact-laws.md), so the pour case reports them in the same terms.
#pragma once
#include <optional>

#include "dem/engine/system.hpp"

namespace fz::dem {

struct PouredBed {
  Real radius = 0;            // the cylinder's [m]
  Real surface_height = 0;    // mean height of the surface above the floor [m]
  Real bulk_density = 0;      // mass of the bed / (pi R^2 surface_height) [kg/m^3]
  Real packing_fraction = 0;  // solid volume / (pi R^2 surface_height)
  Real core_packing = 0;  // solid fraction 3 d clear of wall, floor and surface (0: too shallow)
  Real surface_angle_deg = 0;  // slope of the surface from the axis to the wall, > 0 for a heap
  std::size_t pellets = 0;     // pellets in the bed
};

// The bed inside the first wall of `sys` that is a cylinder_inside with its axis along gravity,
// standing on a plane wall facing up; nullopt when there is no such pair or no pellet.
// Surface: rings of one mean diameter in width, each cut into sectors about two diameters long;
// a sector's height is its highest pellet top (z + R), a ring's the mean of its sectors. The mean
// surface height weighs the rings by area; the angle is the least-squares slope of ring height
// against radius between 2 d from the axis and 2 d from the wall.
std::optional<PouredBed> measure_poured_bed(const System& sys);

}  // namespace fz::dem
