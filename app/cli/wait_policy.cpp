// The OpenMP wait policy chosen from the load when a run starts; see wait_policy.hpp.
#include "app/cli/wait_policy.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#include "app/config/case.hpp"

namespace fz::coupling {

namespace {

constexpr const char* kMarker = "FEEDZONE_WAIT_POLICY_CHOSEN";

int usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// Runnable tasks on the machine now, this one left out (/proc/stat, "procs_running").
double runnable_others() {
  std::ifstream in("/proc/stat");
  std::string key;
  double n = 0;
  while (in >> key) {
    if (key == "procs_running") {
      in >> n;
      return std::max(0.0, n - 1);
    }
    in.ignore(1 << 16, '\n');
  }
  return 0;
}

// Executes this program again with passive waiting and `why` for its header line; returns only
// if the exec failed (no /proc), with the environment as it was.
void reexec_passive(char** argv, const std::string& why) {
  setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
  setenv(kMarker, why.c_str(), 1);
  execv("/proc/self/exe", argv);
  unsetenv("OMP_WAIT_POLICY");
  unsetenv(kMarker);
}

double load_average_1min() {
  std::ifstream in("/proc/loadavg");
  double l = 0;
  in >> l;
  return l;
}

}  // namespace

WaitPolicyChoice choose_wait_policy(int cores, int threads, double others, double load1) {
  WaitPolicyChoice c;
  c.cores = std::max(1, cores);
  c.threads = std::max(1, threads);
  c.others = others;
  c.load1 = load1;
  // Cores the run leaves to others; with more runnable tasks than that, some thread of the run
  // shares a core and the others wait for it at every barrier. The 1-minute average counts a
  // task that ran most of the last minute: 0.5 above the free cores.
  const double free_cores = std::max(0, c.cores - c.threads);
  c.passive = c.threads > 1 && (others > free_cores || load1 > free_cores + 0.5);
  if (c.passive)
    c.why = fmt::format(
        "threads wait passively (OMP_WAIT_POLICY=PASSIVE): {} other tasks runnable, load {:.2f} "
        "on {} cores for {} threads; set OMP_WAIT_POLICY yourself to choose",
        others, load1, c.cores, c.threads);
  return c;
}

void adapt_wait_policy(char** argv, int threads) {
  if (std::getenv(kMarker) != nullptr) return;  // chosen already (this is the re-executed run)
  const char* mode_env = std::getenv("FEEDZONE_WAIT_POLICY");
  const std::string mode = mode_env != nullptr ? mode_env : "auto";
  if (mode != "auto" && mode != "keep" && mode != "passive")
    throw InputError({fmt::format("the environment's FEEDZONE_WAIT_POLICY = \"{}\": allowed are "
                                  "\"auto\" (the default), \"keep\" and \"passive\"",
                                  mode)});
  if (mode == "keep") return;
  if (std::getenv("OMP_WAIT_POLICY") != nullptr) return;  // the user's choice
  const int cores = usable_cores();
  const int nt = threads > 0 ? threads : omp_get_max_threads();
  if (nt <= 1) return;
  if (mode == "passive") {
    reexec_passive(argv,
                   "threads wait passively (OMP_WAIT_POLICY=PASSIVE): FEEDZONE_WAIT_POLICY=passive");
    return;
  }
  // Five samples 10 ms apart, the median: a task that runs for an instant is not a busy core.
  std::array<double, 5> s{};
  for (auto& v : s) {
    v = runnable_others();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::nth_element(s.begin(), s.begin() + 2, s.end());
  const WaitPolicyChoice c = choose_wait_policy(cores, nt, s[2], load_average_1min());
  if (c.passive) reexec_passive(argv, c.why);  // if the exec fails: the default policy
}

std::string wait_policy_note() {
  const char* m = std::getenv(kMarker);
  return m != nullptr ? std::string(m) : std::string();
}

}  // namespace fz::coupling
