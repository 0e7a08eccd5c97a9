// `feedzone plug CASE.toml [--out DIR] [--force] [--set key=value ...]`: solves the solid-plug
// section alone (Darnell–Mol or Tadmor–Klein, plug/), prints the open-discharge output and the
// pressure profile, and writes summary.json, profile.csv, profile.h5 and pressure.png.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "plug/solids_conveying.hpp"

namespace fz::coupling {

// What the [plug] section of a case asks for: the model inputs and which problem to solve.
struct PlugCase {
  enum class Mode { open_discharge, mass_flow, pressure_out };
  fz::plug::PlugInput input;
  Mode mode = Mode::open_discharge;
  double mass_flow = 0.0;     // [kg/s] when mode == mass_flow
  double pressure_out = 0.0;  // [Pa] when mode == pressure_out
};

// Reads and validates the [plug] section of a TOML case file with toml++ (temporary home until
// the plug keys join the schema in coupling/case/). overrides are "plug.key=value" (value parsed
// as TOML, a bare word as a string). Unknown keys, wrong types, missing keys and out-of-range
// values throw fz::plug::InputError listing every problem as "file:line:col: key: ...".
PlugCase load_plug_case(const std::filesystem::path& case_file,
                        const std::vector<std::string>& overrides = {});

// The command body. Returns 0 on success, 2 for bad input (message on stderr), 1 for failures.
int run_plug_command(const std::filesystem::path& case_file, const std::filesystem::path& out_dir,
                     bool force, const std::vector<std::string>& overrides);

}  // namespace fz::coupling
