// Channel fill: places pellets at uniformly random, non-overlapping positions in the annulus
// between the screw root and the barrel over an axial range, clear of every wall of the system
// (flights included, at their current angle) and of the pellets already there. With a periodic
// system the overlap test uses the minimum image along x. Used for a screw without a hopper
// (a periodic section, a short test screw) at the start of a run.
#pragma once
#include <cstdint>

#include "dem/core/random.hpp"
#include "dem/engine/insertion.hpp"
#include "dem/engine/system.hpp"

namespace fz::dem {

struct ChannelFillRequest {
  Real x0 = 0, x1 = 0;             // axial range of the centres [m]
  Real inner_radius = 0;           // screw root radius R_r [m]
  Real outer_radius = 0;           // barrel radius R_b [m]
  std::uint64_t count = 0;
  Real diameter = 3e-3;            // mean diameter [m]
  Real spread = 0;                 // relative half-width of a uniform diameter distribution
  Real density = 945;              // [kg/m^3]
  Vec3 velocity = Vec3::Zero();
  std::uint64_t max_attempts = 1000;  // per pellet
};

// Inserts up to req.count pellets; stops early when one finds no room in max_attempts tries.
InsertResult fill_channel(System& sys, const ChannelFillRequest& req, Random& rng);

}  // namespace fz::dem
