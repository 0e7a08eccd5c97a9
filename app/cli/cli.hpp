// The feedzone command line: parses argv with CLI11, dispatches to one command from the table
// in cli.cpp, and maps errors to exit codes (0 success, 2 bad input, 1 failure during a run),
// each reported as "feedzone: error: ..." on stderr.
#pragma once
#include <filesystem>

namespace fz::coupling {

int run_cli(int argc, char** argv);

// The default output folder of a case: results/<case file stem>.
std::filesystem::path default_out_dir(const std::filesystem::path& case_file);

}  // namespace fz::coupling
