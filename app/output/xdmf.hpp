// results.xmf: an XDMF 3 file that points ParaView (its XDMF readers) at the snapshot files. One
// temporal collection; at each snapshot time a spatial collection of two grids: "pellets"
// (Polyvertex, attributes Radius, Velocity, AngularVelocity, Id and Coordination when present) and
// "walls" (Triangle topology, cell attribute Wall = wall index). Dataset paths are relative to
// the .xmf, so the run folder can be moved as a whole. Written atomically (FILE.tmp, rename).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "app/output/snapshots.hpp"

namespace fz::coupling {

// entries' file names are relative to the run folder; paths in the .xmf are made relative to
// xmf_file's folder (entries and xmf_file normally share the run folder). Throws ResultsError.
void write_xdmf(const std::filesystem::path& xmf_file, const std::vector<SnapshotEntry>& entries,
                const std::filesystem::path& run_folder = {});

// The XML text write_xdmf writes, with paths prefixed by `prefix` ("" or "../" and the like).
std::string xdmf_text(const std::vector<SnapshotEntry>& entries, const std::string& prefix = "");

}  // namespace fz::coupling
