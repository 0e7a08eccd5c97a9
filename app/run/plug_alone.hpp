// `feedzone plug CASE.toml [--out DIR] [--force] [--set key=value ...]`: solves the solid-plug
// section alone (Darnell–Mol or Tadmor–Klein, plug/), prints the open-discharge output and the
// pressure profile, and writes summary.json, profile.csv, profile.h5 and pressure.png.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "app/config/plug_case.hpp"

namespace fz::coupling {

// The command body. Returns 0 on success, 2 for bad input (message on stderr), 1 for failures.
int run_plug_command(const std::filesystem::path& case_file, const std::filesystem::path& out_dir,
                     bool force, const std::vector<std::string>& overrides);

}  // namespace fz::coupling
