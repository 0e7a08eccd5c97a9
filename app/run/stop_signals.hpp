// Stopping a run from outside: the first SIGINT or SIGTERM asks the run to stop after the step it
// is in (run_case writes a checkpoint there and says how to resume; exit 128 + the signal, i.e.
// 130 or 143); a second one ends the process at once with the same code (the last periodic
// checkpoint, if any, is what a resume starts from).
#pragma once
#include <stdexcept>
#include <string>

namespace fz::coupling {

// Installs the handlers (once per process; later calls do nothing).
void install_stop_handlers();
// The signal that asked the run to stop (SIGINT, SIGTERM), or 0.
int stop_requested();

// Thrown by the run loop after a stop was requested; run_case turns it into the exit code.
struct Interrupted : std::runtime_error {
  Interrupted(int signal, const std::string& what) : std::runtime_error(what), signal(signal) {}
  int signal;
};

// "SIGINT" or "SIGTERM".
std::string signal_name(int signal);

}  // namespace fz::coupling
