// The entry point of `feedzone run`: simulates a validated case and writes its results
// (summary.json and the rest) into the output folder, through OutputDir's staging rule.
#pragma once
#include <filesystem>
#include <functional>
#include <string>

#include "coupling/case/case.hpp"
#include "dem/engine/system.hpp"

namespace fz::coupling {

struct RunOptions {
  std::filesystem::path out_dir;  // the final output folder (default results/<case stem>)
  int threads = 0;                // OpenMP threads; 0 = the runtime's default
  bool force = false;             // replace an existing, non-empty out_dir
  std::string case_path;          // the case file as given on the command line (for summary.json)
  // Checkpoints (coupling/checkpointing.hpp): --from FILE.h5 restores that state after building
  // the scene and runs run.duration more; resume_file (set by resume_run for --resume) continues
  // a stopped run in its own staging folder.
  std::filesystem::path from;
  std::filesystem::path resume_file;
  // Tests only: called after each periodic checkpoint (a throw here is a run that fails then).
  std::function<void(const dem::System&)> after_checkpoint;
};

// Returns the process exit code (0 on success). Throws InputError for bad input found at set-up
// and other exceptions for failures during the run.
int run_case(const Case& c, const RunOptions& opt);

}  // namespace fz::coupling
