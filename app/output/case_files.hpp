// The case a run was made with, beside its results, so that a run folder explains itself:
// DIR/case.toml, the case file as given (byte for byte), and DIR/case.resolved.toml, every key
// that applies with the value the run used (overrides and defaults resolved; the text the case
// hash is computed from). Both written atomically.
#pragma once
#include <filesystem>

#include "app/config/case.hpp"

namespace fz::coupling {

void write_case_files(const Case& c, const std::filesystem::path& folder);

}  // namespace fz::coupling
