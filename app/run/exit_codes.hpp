// The one mapping of a failed command to its exit code, with the failure on stderr as
// "feedzone: error: ..." lines (one per line of the message): bad input (fz::coupling::InputError,
// fz::plug::InputError) is 2, anything else that went wrong during the work is 1 (a plug solver
// failure with its CVODE flag and position). Success is 0; a run stopped by a signal returns
// 128 + the signal itself (app/run/stop_signals.hpp).
#pragma once
#include <exception>
#include <string>

namespace fz::coupling {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

// Each line of text on stderr, prefixed "feedzone: error: " (empty lines skipped).
void print_error_lines(const std::string& text);

// Reports the exception (rethrown from e) and returns its exit code.
int report_failure(std::exception_ptr e);

}  // namespace fz::coupling
