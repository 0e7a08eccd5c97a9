// `feedzone export DIR --format liggghts|csv [--time T] [--out FILE] [--force]`: a run's pellets
// as a file another code reads (pellet_files.hpp): the snapshot nearest T, or without --time
// the run's final state (DIR/checkpoint.h5; the last snapshot when there is none). Densities
// come from the checkpoint's masses, else the case's particles.density; a periodic run's box
// spans its period along x. An existing FILE is never replaced without --force.
#pragma once
#include <string>
#include <vector>

namespace fz::coupling {

// args: the words after "export" (parsed here). Exit code: 0, 2 for bad input.
int run_export_command(const std::vector<std::string>& args);

}  // namespace fz::coupling
