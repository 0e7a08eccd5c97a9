// The SIGINT/SIGTERM handlers of a run (see stop_signals.hpp). The handler only stores the
// signal (async-signal-safe); the run loop looks at it between steps.
#include "app/run/stop_signals.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>

namespace fz::coupling {

namespace {

std::atomic<int> g_stop{0};

extern "C" void on_stop_signal(int sig) {
  int expected = 0;
  if (!g_stop.compare_exchange_strong(expected, sig)) {
    // The second signal: stop now. Only async-signal-safe calls here.
    static const char msg[] = "\nfeedzone: second signal: stopped at once\n";
    const auto unused = ::write(STDERR_FILENO, msg, sizeof msg - 1);
    (void)unused;
    ::_exit(128 + sig);
  }
}

}  // namespace

void install_stop_handlers() {
  static const bool installed = [] {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    return true;
  }();
  (void)installed;
}

int stop_requested() { return g_stop.load(std::memory_order_relaxed); }

std::string signal_name(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(signal);
}

}  // namespace fz::coupling
