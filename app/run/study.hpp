// `feedzone study CASE.toml --knob KEY=v1,v2,... [--knob ...] [--reference KEY=v] [--set k=v]...
// [--from PREFILL.h5] [--threads N] --out DIR [--force] [--no-plot]`: measures what the speed
// settings cost in accuracy. Each knob is varied alone around the case's own settings (one run per
// value, not the product of the knobs); the knob's reference run is its first value (the finest)
// unless --reference names another. Per run: CPU and wall time and particle-steps/s, and the
// deviation from the reference in output rate, mean packing fraction, coordination distribution and
// velocity profiles; then DIR/study.csv, study.json, study.md (table and recommendation) and
// pareto.png. Runs go through the sweep's batch machinery (resumable; runs that resolve to the same
// case and thread count are run once and shared). Layout, metrics and tolerances:
// docs/speed-accuracy.md.
#pragma once
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "app/config/case.hpp"
#include "app/run/run_case.hpp"
#include "app/run/sweep.hpp"

namespace fz::coupling {

// Knobs that are not case keys:
//   stiffness_scale=f  contact.stiffness times f, with run.dt = 0 so that the automatic time step
//                      (run.dt_fraction of the contact time) follows the stiffness;
//   turns=n            screw.length = n screw.lead (the measuring sections must stay inside);
//   threads=n          the run's OpenMP thread count (not part of the case).
bool is_pseudo_knob(std::string_view key);

struct Knob {
  std::string key;
  std::vector<std::string> values;  // as given
  std::size_t reference = 0;        // index into values
};

struct StudySpec {
  std::vector<Knob> knobs;         // in the order given
  std::vector<std::string> fixed;  // --set key=value, applied to every run
};

// Throws InputError naming the argument: no '=', an empty key or value, a key that is neither a
// case key nor a pseudo-knob, a knob given twice or with fewer than two values, a value given
// twice, a pseudo-knob value out of range (stiffness_scale > 0, turns > 0, threads an integer
// >= 1), a --reference for no knob or with a value not among the knob's, a --set of a knob's key.
StudySpec parse_study_args(const std::vector<std::string>& knobs,
                           const std::vector<std::string>& references,
                           const std::vector<std::string>& sets);

// One run of the study: a knob at one value, every other setting the base case's.
struct StudyRun {
  std::string knob, value;
  bool reference = false;
  std::vector<std::string> overrides;  // the --set overrides, then this value's
  int threads = 0;
  std::string folder;  // "<knob>=<value>" (sanitised like the sweep's)
};

// The one-at-a-time expansion: for each knob in turn, one run per value. base (the case file with
// the --set overrides) gives contact.stiffness and screw.lead for the pseudo-knobs; threads is the
// run thread count for every knob but `threads`. InputError when a pseudo-knob needs a key the
// case lacks (turns without [screw]).
std::vector<StudyRun> study_runs(const StudySpec& spec, const Case& base, int threads);

// --- Metrics -------------------------------------------------------------------------------------

// Total variation distance 1/2 sum_k |p_k - q_k| between two coordination distributions, each
// given as counts (or frequencies) per contact number and normalised to a sum of 1 here; contact
// numbers present in only one count as 0 in the other. 0 for equal, 1 for disjoint distributions;
// NaN when either has no pellets.
double total_variation(const std::vector<double>& contacts_a, const std::vector<double>& freq_a,
                       const std::vector<double>& contacts_b, const std::vector<double>& freq_b);

// The profile along the channel (results.h5 /profiles/along_channel).
struct AlongProfile {
  std::vector<double> x_LD, packing, v_down, v_cross;
};

// RMS of the run's velocity minus the reference's over the bins both have pellets in (packing >
// 0 in both; bins matched by x_LD, or by index when x_LD is missing), relative to the reference's
// RMS over the same bins: down- and cross-channel alone, and both as one vector
// sqrt(sum(dv_down^2 + dv_cross^2) / sum(v_down^2 + v_cross^2)). NaN when no bin is common or the
// reference's RMS is 0.
struct VelocityDeviation {
  double down = 0, cross = 0, both = 0;
  std::size_t bins = 0;  // bins compared
};
VelocityDeviation velocity_deviation(const AlongProfile& run, const AlongProfile& ref);

// What a study reads from one run folder (summary.json and results.h5).
struct RunFigures {
  bool finished = false;  // summary.json exists
  double wall_seconds = 0, particle_steps_per_second = 0, dt_s = 0, steps = 0;
  double mass_flow_kg_per_h = 0, packing_fraction_mean = 0;  // NaN when not reported
  // CPU seconds of the run as the study measured them (the process's CPU clock across the run;
  // set by the study, not read from the folder; NaN when unknown, e.g. a run kept from before
  // the study kept track). It depends less than wall time on what else the machine runs.
  double cpu_seconds = std::nan("");
  std::vector<double> contacts, frequency_end;  // /coordination
  AlongProfile along;
};
RunFigures read_run_figures(const std::filesystem::path& run_dir);

// A run against its knob's reference. NaN: not comparable (the reference reports no output, an
// empty distribution, no common bin; or the run did not finish).
struct Deviation {
  double output_rel = 0;       // (m - m_ref) / m_ref, mass_flow_kg_per_h
  double packing_abs = 0;      // phi - phi_ref, packing_fraction_mean
  double coordination_tv = 0;  // total_variation of /coordination/frequency_end
  VelocityDeviation velocity;  // along-channel profiles
  double cost_rel = 0;         // run_cost / the reference's
};
Deviation deviation(const RunFigures& run, const RunFigures& ref);

// The cost compared: cpu_seconds when both runs have it, else wall_seconds.
double run_cost(const RunFigures& run, const RunFigures& ref);

// The tolerances of the recommendation, and the least saving of cost (run_cost) that counts as
// cheaper (the times of equal work differ from run to run, see docs/speed-accuracy.md).
struct StudyTolerances {
  double output_rel = 0.02;
  double packing_abs = 0.01;
  double coordination_tv = 0.05;
  double velocity_rel_rms = 0.10;  // on VelocityDeviation::both
  double min_saving = 0.05;
};

// Every comparable quantity within its tolerance (a quantity that is NaN because the reference
// lacks it is not held against the run); false for a run that did not finish.
bool within_tolerances(const RunFigures& run, const Deviation& d, const StudyTolerances& tol);

// The tolerances widened to the run-to-run noise: each the larger of the tolerance and the
// deviation of a run that differs only in run.seed (a NaN deviation leaves its tolerance).
StudyTolerances widened_to_noise(const StudyTolerances& tol, const Deviation& noise);

// The quantities outside their tolerance, "output, velocity" (empty when none).
std::string violations(const Deviation& d, const StudyTolerances& tol);

// Per knob (run.seed, the noise probe, left out): the value with the least cost among those
// within the tolerances, when it saves at least min_saving of the reference's cost; else the
// reference. why says which values were outside which tolerance, and which did not finish.
struct Recommendation {
  std::string knob, value;
  bool reference = false;  // the reference was kept
  double cost_rel = 1;     // its cost over the reference's
  std::string why;
};
std::vector<Recommendation> recommend(const StudySpec& spec, const std::vector<StudyRun>& runs,
                                      const std::vector<RunFigures>& figures,
                                      const std::vector<Deviation>& deviations,
                                      const StudyTolerances& tol);

// --- The command ---------------------------------------------------------------------------------

// The batch's own (case_file, from, out_dir, force; run and resume for tests, default run_case
// and resume_run: app/run/sweep.hpp), and the study's.
struct StudyOptions : BatchOptions {
  StudyOptions() { name = "study"; }
  std::vector<std::string> knobs, references, sets;  // as given on the command line
  int threads = 0;
  bool plot = true;         // pareto.png through scripts/study_report.py (a warning when it fails)
  bool check_setup = true;  // build every run's scene before the first run (the time step check)
  StudyTolerances tolerances;
  bool measure_cpu = true;  // false: compare wall_seconds only (tests, whose runs take no time)
};

// The runs of the study and the jobs they map onto (runs whose cases resolve to the same hash and
// thread count share one job, the first one's folder). Loads and checks every run's case
// (InputError naming the knob value), and with check_setup builds its scene once (a time step
// above the stable limit is refused here, not after the runs before it).
struct StudyPlan {
  StudySpec spec;
  std::vector<StudyRun> runs;
  std::vector<std::size_t> job_of_run;
  std::vector<BatchJob> jobs;
};
StudyPlan plan_study(const StudyOptions& opt);

// Returns 0 when every run finished with 0, else 1 (the tables are written either way). Throws
// InputError for bad arguments and for a case or value that does not validate, before any run.
int run_study(const StudyOptions& opt);

}  // namespace fz::coupling
