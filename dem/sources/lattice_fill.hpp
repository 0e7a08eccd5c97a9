// Lattice fill of a screw channel: `count` pellets on the sites of the channel's dense packing
// (channel_packing.hpp: an FCC lattice of touching spheres of the largest diameter, clipped to the
// channel, the densest offset), lowest sites first as a bed under gravity would be, the last,
// partly filled layer chosen at random from the seed. Pellets of a size distribution get their
// diameter at random (uniform, at most the lattice's), so none overlaps. Reaches what random
// placement cannot (random sequential addition jams near 0.38 in bulk, Feder 1980, and lower in a
// shallow channel); the caller settles the bed afterwards.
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

}  // namespace fz::dem
