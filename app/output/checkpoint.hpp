// Checkpoints: the complete dynamic state of a run (dem::SystemState: particles, contact
// histories, time, wall angles, ledger) plus what the driver needs to continue it exactly (the
// resolved case, the generator state, the driver's counters), in one HDF5 file. Layout: see
// docs/checkpoint.md. Writing is atomic: FILE.tmp-<pid> is written, flushed, fsync'ed and closed,
// then renamed over FILE, so FILE is always either the previous good checkpoint or the new one.
// Reading validates every shape and throws CheckpointError naming the file and what is wrong.
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/core/particles.hpp"
#include "dem/engine/system_state.hpp"

namespace fz::coupling {

// 2: ledger masses; 3: the observers' scalars by name (format 2's positional arrays are read
// too: kOldestCheckpointFormatVersion).
inline constexpr int kCheckpointFormatVersion = 3;
inline constexpr int kOldestCheckpointFormatVersion = 2;

struct CheckpointMeta {
  std::string feedzone_version;
  std::string case_path;  // as given on the command line when the run started
  std::string case_hash;  // Case::hash() of case_text
  std::string case_text;  // Case::resolved_toml(): every applicable key with its value
  std::string law;        // the contact law the histories belong to
  std::array<std::uint64_t, 4> rng_state{};  // dem::Random::state() of the run's generator
  bool rng_in_use = false;                   // false: the run has no generator after set-up
  // The driver's counters, by name (name ends in its unit: "_s", "_rad", "_J"; "" for counts),
  // e.g. next output time, screw angle, the run's start and end step.
  std::map<std::string, double> reals;
  std::map<std::string, std::int64_t> integers;
  std::map<std::string, std::string> strings;
  // Observers' accumulated state (time series so far, profile sums), by name: /driver/arrays.
  std::map<std::string, std::vector<double>> arrays;

  bool operator==(const CheckpointMeta&) const = default;
};

struct CheckpointData {
  dem::SystemState state;
  CheckpointMeta meta;
};

// The file could not be read as a feedzone checkpoint; what() names the file and the problem.
struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws CheckpointError when the file cannot be written (the previous FILE is then untouched).
void write_checkpoint(const std::filesystem::path& file, const dem::SystemState& state,
                      const CheckpointMeta& meta);

CheckpointData read_checkpoint(const std::filesystem::path& file);

// FNV-1a 64 over the bytes of id, x, v and w of every particle, in storage order: equal for two
// runs whose final states are equal bit for bit. 16 lowercase hex digits.
std::string state_hash(const dem::Particles& p);

}  // namespace fz::coupling
