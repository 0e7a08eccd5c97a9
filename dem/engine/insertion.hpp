// Random sequential insertion: places spheres at uniformly random, mutually non-overlapping
// positions inside a region (also clear of the particles already there), from a seeded generator,
// so the same seed gives the same packing. With a clump shape, each pellet is a rigid clump of
// that shape, scaled to the volume of a sphere of the drawn diameter, turned to a uniformly random
// orientation, whole inside the region and clear of everything there.
#pragma once
#include <cstdint>
#include <variant>

#include "dem/core/random.hpp"
#include "dem/engine/system.hpp"

namespace fz::dem {

struct BoxRegion {
  Vec3 lo, hi;  // [m]
};
struct CylinderRegion {  // axis along +z
  Vec3 base;             // centre of the bottom face [m]
  Real radius, height;   // [m]
};
using InsertRegion = std::variant<BoxRegion, CylinderRegion>;

struct InsertRequest {
  InsertRegion region;
  std::uint64_t count = 0;
  Real diameter = 3e-3;      // mean diameter [m]
  Real spread = 0;           // relative half-width of a uniform diameter distribution
  Real density = 945;        // [kg/m^3]
  Vec3 velocity = Vec3::Zero();
  std::uint64_t max_attempts = 1000;  // per particle
  const ClumpShape* clump = nullptr;  // pellet shape (any scale); null: spheres
};

struct InsertResult {
  std::uint64_t inserted = 0;
  std::uint64_t attempts = 0;
};

// Inserts up to req.count spheres whole inside the region. Stops early (returning how many were
// placed) when a sphere finds no free place in max_attempts tries.
InsertResult insert_random(System& sys, const InsertRequest& req, Random& rng);

// Volume of a region [m^3].
Real region_volume(const InsertRegion& region);

}  // namespace fz::dem
