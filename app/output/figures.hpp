// `feedzone plot DIR`: draws DIR/figures/*.png from DIR/results.h5 (a run folder) or DIR/sweep.png
// from DIR/sweep.json (a sweep folder) by running scripts/plot_results.py with /usr/bin/python3
// (matplotlib + h5py; FEEDZONE_PYTHON names another interpreter), and lists the figures.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace fz::coupling {

// The interpreter the plots run with: $FEEDZONE_PYTHON, else /usr/bin/python3.
std::string plot_python();

// scripts/plot_results.py of the source tree this program was built from (or beside the
// executable's folder). Throws std::runtime_error saying where it looked.
std::filesystem::path plot_script();

// Throws std::runtime_error naming the Debian packages (python3-matplotlib python3-h5py) when
// the interpreter is missing or cannot import matplotlib and h5py.
void check_plot_python(const std::string& python);

// Runs the script on dir (a run or a sweep folder); returns the figures it wrote. The script's
// own lines go to stdout. Throws std::runtime_error when it fails.
std::vector<std::filesystem::path> make_plots(const std::filesystem::path& dir);

// The command: make_plots, then "wrote FIGURE" per figure. Returns the exit code.
int run_plot_command(const std::filesystem::path& dir);

}  // namespace fz::coupling
