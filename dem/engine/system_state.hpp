// The complete dynamic state of a System as plain arrays, for checkpoints: every particle, every
// live contact history (keyed by stable ids, so it survives re-sorting), time, step count, wall
// angles and the ledger. Restoring it and stepping gives the same trajectory, bit for bit, as
// never having stopped (for the same thread count).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "dem/bodies/rigid_clumps.hpp"
#include "dem/core/particles.hpp"

namespace fz::dem {

struct ContactHistories {
  std::string law;                  // the law whose History these are
  std::vector<std::string> fields;  // names of the values of one history
  // Pair contacts: ids (owner = smaller id first), and fields.size() values each.
  std::vector<ParticleId> pair_a, pair_b;
  std::vector<double> pair_values;
  std::vector<std::uint8_t> pair_touching;
  // Wall contacts: wall index, particle id, surface patch, and the values.
  std::vector<std::uint32_t> wall_index;
  std::vector<ParticleId> wall_particle;
  std::vector<std::int32_t> wall_patch;
  std::vector<double> wall_values;
};

struct SystemState {
  double time = 0;
  std::uint64_t steps = 0;
  ParticleId next_id = 0;
  std::uint64_t inserted = 0, discharged = 0;
  std::int64_t period_crossings = 0;
  double discharged_mass = 0, period_crossing_mass = 0;  // [kg]
  std::vector<ParticleId> id;
  std::vector<Vec3> x, v, w, f, tq;
  std::vector<double> radius, mass;
  std::vector<double> wall_angle;
  // Where the particles and walls were when the neighbour lists were last built: restoring the
  // lists from these (not from x) keeps the rebuild schedule, and so the rounding, unchanged.
  std::vector<Vec3> x_build;
  std::vector<double> wall_angle_build;
  ContactHistories contacts;
  // Rigid clumps (empty for spheres): bodies and their members, as stored.
  RigidClumps clumps;
};

}  // namespace fz::dem
