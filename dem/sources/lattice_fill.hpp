// Lattice fill of a screw channel: `count` pellets on the sites of the channel's dense packing
// (channel_packing.hpp: an FCC lattice of touching spheres of the largest diameter, clipped to the
// channel, the densest offset), lowest sites first as a bed under gravity would be, the last,
// partly filled layer chosen at random from the seed. Pellets of a size distribution get their
// diameter at random (uniform, at most the lattice's), so none overlaps. Reaches what random
// placement cannot (random sequential addition jams near 0.38 in bulk, Feder 1980, and lower in a
// shallow channel); the caller settles the bed afterwards.
//
// Clumps (a rigid pellet shape, dem/core/clump_shape.hpp) get a lattice of their own: an FCC
// lattice whose spacing is a fraction f of the clump's bounding-sphere diameter, f scanned over
// 0.800, 0.825, ..., 1.000 and the spacing that places the most clumps kept (the clump lattice's
// "dense packing"; below f = 0.8 fewer fit: on the seed's channel a lentil's best is near 0.875,
// and 0.6 to 0.75 place a third fewer). On each site, lowest first, the clump is turned to a uniformly random
// orientation (Shoemake, from the seed) and kept at the first of up to `tries` orientations in
// which every member sphere lies inside the annulus, clear of every wall and of every member
// placed before (periodic images included); a site with no such orientation stays empty. At
// f = 1 every orientation fits (the bounding spheres touch); below it the random orientations
// interlock the clumps more densely than their bounding spheres would stack.
#pragma once
#include <cstdint>

#include "dem/core/random.hpp"
#include "dem/engine/system.hpp"
#include "dem/sources/channel_packing.hpp"

namespace fz::dem {

struct LatticeFillRequest {
  ChannelRegion channel;
  std::uint64_t count = 0;
  Real diameter = 3e-3;  // mean diameter [m]
  Real spread = 0;       // relative half-width of a uniform diameter distribution
  Real density = 945;    // [kg/m^3]
  Vec3 velocity = Vec3::Zero();
  const DensePacking* dense = nullptr;  // the channel's, for d (1 + spread), if already measured
};

struct LatticeFillResult {
  std::uint64_t inserted = 0;
  DensePacking dense;  // for the largest diameter, d (1 + spread)
};

// Inserts min(count, dense.sites) pellets.
LatticeFillResult fill_channel_lattice(System& sys, const LatticeFillRequest& req, Random& rng);

// The clump lattice's placements (see above): centres of mass, orientations and the drawn
// volume-equivalent diameters, in the order placed (a prefix is itself a valid placement).
struct ClumpLatticePlan {
  Real spacing = 0;           // the chosen lattice spacing [m]
  Real spacing_fraction = 0;  // of the bounding-sphere diameter of the largest clump
  std::size_t sites = 0;      // lattice sites tried at that spacing
  std::vector<Vec3> x;
  std::vector<Quat> q;
  std::vector<Real> diameter;
  Real solid_volume = 0;      // sum of the placed clumps' union volumes [m^3]
  std::size_t size() const { return x.size(); }
};

struct ClumpLatticeRequest {
  ChannelRegion channel;
  const ClumpShape* shape = nullptr;  // any scale; each clump scaled to its drawn diameter
  Real diameter = 3e-3;               // volume-equivalent mean diameter [m]
  Real spread = 0;                    // relative half-width of a uniform diameter distribution
  int tries = 300;                    // orientations per site (60: 7 % fewer clumps)
};

// The best clump lattice over the spacing fractions (placement order and orientations from rng's
// current state, the same for each spacing). Throws std::invalid_argument without a shape.
ClumpLatticePlan plan_clump_lattice(const System& sys, const ClumpLatticeRequest& req,
                                    const Random& rng);

// Adds the first `count` clumps of the plan (at most its size) at rest; returns how many.
std::uint64_t fill_channel_clumps(System& sys, const ClumpLatticePlan& plan, const ClumpShape& shape,
                                  std::uint64_t count, Real density, const Vec3& velocity);

}  // namespace fz::dem
