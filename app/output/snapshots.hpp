// Snapshots: the pellets and the walls' surfaces at one moment, one HDF5 file per moment
// (RUN/snapshots/snapshot_NNNNNN.h5, NNNNNN counting from 0), for ParaView through results.xmf
// (xdmf.hpp) and for h5py. Separate files so that a run killed mid-write never damages
// results.h5 or an earlier snapshot (each file is written atomically through write_results), and
// a resumed run keeps the snapshots it already has: SnapshotWriter rebuilds its list from them.
// Layout: docs/results.md.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "dem/engine/system.hpp"

namespace fz::coupling {

struct SnapshotEntry {
  std::string file;             // relative to the run folder: "snapshots/snapshot_000003.h5"
  std::size_t index = 0;        // NNNNNN
  double time_s = 0;            // simulated time [s]
  std::uint64_t step = 0;       // the system's step count
  std::size_t pellets = 0;      // rows of /pellets/*
  std::size_t wall_points = 0;  // rows of /walls/points
  std::size_t wall_cells = 0;   // rows of /walls/cells and /walls/wall
  bool coordination = false;    // /pellets/coordination is present

  bool operator==(const SnapshotEntry&) const = default;
};

// The snapshot file name of an index, relative to the run folder.
std::string snapshot_file_name(std::size_t index);

// Every snapshot already in run_folder/snapshots/ (files snapshot_NNNNNN.h5), sorted by index,
// read from the files themselves. A file of that name that is not a readable snapshot is a
// ResultsError naming it. No folder: an empty list.
std::vector<SnapshotEntry> read_snapshot_entries(const std::filesystem::path& run_folder);

class SnapshotWriter {
 public:
  // Creates run_folder/snapshots/ when missing, removes *.tmp files left by a killed write, and
  // adopts the snapshots already there (a resumed run): entries() lists them, numbering goes on.
  explicit SnapshotWriter(std::filesystem::path run_folder);

  // Writes the next snapshot of sys: pellets (position, velocity, angular velocity, radius, id,
  // and coordination when given: one value per particle, in sys.particles() order) and the
  // walls' triangles at their current angles. Returns its file name relative to the run folder.
  // Throws ResultsError (the snapshot is then not listed).
  std::string write(const dem::System& sys, std::span<const double> coordination = {});

  // For a run resumed from a checkpoint of `step`: removes the snapshots after that step (the
  // resumed run writes them again), so that times stay increasing and none is listed twice.
  void discard_after(std::uint64_t step);

  const std::vector<SnapshotEntry>& entries() const { return entries_; }
  const std::filesystem::path& run_folder() const { return run_folder_; }

 private:
  std::filesystem::path run_folder_;
  std::vector<SnapshotEntry> entries_;
  std::size_t next_index_ = 0;
};

}  // namespace fz::coupling
