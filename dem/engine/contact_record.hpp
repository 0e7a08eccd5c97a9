// The contacts of one time step as plain records, for observers that need the forces themselves
// (coordination numbers, the Love–Weber contact stress, wall loads by position). The force loop
// fills it only on the steps it is asked to (System::record_contacts_next_step), so the normal
// step pays nothing for it. Indices are particle indices of that step (valid until the next
// neighbour-list rebuild re-sorts the particles).
#pragma once
#include <cstdint>
#include <vector>

#include "dem/core/vec3.hpp"

namespace fz::dem {

// Particle i touching particle j (i owns the pair): force on i (the law's total, normal +
// tangential; j gets the opposite), the contact point, the overlap, and the branch d = x_j - x_i
// (minimum image in periodic domains).
struct PairContactRecord {
  std::uint32_t i = 0, j = 0;
  Vec3 force_on_i = Vec3::Zero();  // [N]
  Vec3 point = Vec3::Zero();       // [m], on the line of centres, at R_i - overlap/2 from x_i
  Vec3 branch = Vec3::Zero();      // x_j - x_i [m]
  Real overlap = 0;                // [m]
  Real normal = 0;                 // normal force magnitude [N] (> 0 for a load-bearing contact)
};

// Particle i touching wall `wall`: force on i, the contact point on the wall surface (lab frame).
struct WallContactRecord {
  std::uint32_t i = 0, wall = 0;
  Vec3 force_on_i = Vec3::Zero();  // [N]
  Vec3 point = Vec3::Zero();       // [m]
  Real overlap = 0;                // [m]
  Real normal = 0;                 // [N]
};

struct ContactRecord {
  std::uint64_t step = 0;  // the step whose forces these are
  bool valid = false;      // filled on that step (false until a record was asked for)
  std::vector<PairContactRecord> pairs;  // only overlapping pairs
  std::vector<WallContactRecord> walls;  // only overlapping wall contacts
};

}  // namespace fz::dem
