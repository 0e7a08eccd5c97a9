// How OpenMP threads wait at a barrier, chosen from the machine's load when a run starts.
//
// Each time step passes several OpenMP barriers. libgomp's default is to spin there before
// sleeping: best on idle cores (95-97 % per-core efficiency on two threads), but beside another
// process that holds a core a 2-thread run took 3.7 times as long as a 1-thread run, where passive
// waiting (OMP_WAIT_POLICY=PASSIVE) kept it to 1.2 times (docs/performance.md, "Threads on a shared
// machine"). libgomp reads the policy only when it loads, so a run that finds the cores it needs
// busy executes itself again with OMP_WAIT_POLICY=PASSIVE. A policy the user set is never changed.
// The policy changes no result (the same state_hash either way).
#pragma once

#include <string>

namespace fz::coupling {

// What the load looked like and what was chosen.
struct WaitPolicyChoice {
  bool passive = false;   // re-execute with OMP_WAIT_POLICY=PASSIVE
  int cores = 1;          // cores this process may use
  int threads = 1;        // OpenMP threads the run will use
  double others = 0;      // other runnable tasks (median of a few samples of /proc/stat)
  double load1 = 0;       // the 1-minute load average
  std::string why;        // one line for the run's header
};

// The rule: passive when the run uses more than one thread and more other tasks are runnable
// (now, or on the 1-minute average) than the cores the run leaves free. `others` and `load1` are
// inputs so that the rule can be tested without a busy machine.
WaitPolicyChoice choose_wait_policy(int cores, int threads, double others, double load1);

// Reads the machine (sched_getaffinity, /proc/stat procs_running, /proc/loadavg) for a run of
// `threads` OpenMP threads (0: the runtime's default) and, where the rule says passive and the
// environment sets no OMP_WAIT_POLICY, executes this program again with argv unchanged and
// OMP_WAIT_POLICY=PASSIVE (it does not return then). FEEDZONE_WAIT_POLICY=keep turns it off,
// FEEDZONE_WAIT_POLICY=passive chooses passive whatever the load (auto, the default, decides);
// any other value is refused (InputError) before anything is written.
void adapt_wait_policy(char** argv, int threads);

// The line a run prints in its header about the wait policy ("" when the default was kept on
// an idle machine).
std::string wait_policy_note();

}  // namespace fz::coupling
