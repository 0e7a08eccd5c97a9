// `feedzone run CASE` (or --resume DIR): one run of a case into its output folder (app/run/).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/cli/command.hpp"
#include "app/config/case.hpp"
#include "app/output/output_dir.hpp"
#include "app/output/run_log.hpp"
#include "app/run/checkpointing.hpp"
#include "app/run/run_case.hpp"

namespace fz::coupling {

namespace {

void declare_run(CLI::App& sub, CommandArgs& a) {
  sub.add_option("CASE", a.case_file, "Case file (TOML); not with --resume");
  add_out(sub, a);
  add_sets(sub, a);
  sub.add_option("--threads", a.threads, "OpenMP threads (0 = the runtime's default)")
      ->check(CLI::Range(0, 4096));
  add_force(sub, a);
  sub.add_option("--from", a.from,
                 "Start from this checkpoint (e.g. a pre-fill's checkpoint.h5) and run "
                 "run.duration more")
      ->type_name("FILE.h5");
  sub.add_option("--resume", a.resume,
                 "Continue the stopped run whose output folder is DIR (from DIR.partial/"
                 "checkpoint.h5) with its own case, to its original end; with --set "
                 "run.duration=T a stopped or finished run goes on to the later end T")
      ->type_name("DIR");
}
int run_run(const CommandArgs& a) {
  // DIR/log.txt: what the run printed, from its first warning on (kept for a run that started:
  // in DIR, or in DIR.partial/ for one that failed or was stopped; a refusal keeps none).
  RunLog log;
  RunOptions opt;
  opt.threads = a.threads;
  opt.force = a.force;
  if (!a.resume.empty()) {
    std::vector<std::string> refused;
    if (!a.case_file.empty()) refused.push_back("a CASE");
    if (!a.from.empty()) refused.push_back("--from");
    if (!a.out.empty()) refused.push_back("--out");
    if (!refused.empty())
      throw InputError({fmt::format(
          "run --resume {} continues the run with its own case and output folder: it takes no {}",
          a.resume, fmt::join(refused, ", "))});
    opt.resume_sets = a.sets;  // only run.duration, to a later end (resume_run says so)
    const int rc = resume_run(a.resume, opt);
    if (rc != 2) log.keep(rc == 0 ? std::filesystem::path(a.resume) : staging_path(a.resume));
    return rc;
  }
  if (a.case_file.empty())
    throw InputError({"run needs a CASE file (or --resume DIR to continue a stopped run)"});
  const Case c = Case::load(a.case_file, a.sets);
  opt.out_dir = out_dir(a);
  opt.case_path = a.case_file;
  opt.from = a.from;
  OutputDir::check(opt.out_dir, opt.force);  // refuse before any set-up or simulation
  const int rc = run_case(c, opt);
  if (rc != 2) log.keep(rc == 0 ? opt.out_dir : staging_path(opt.out_dir));
  return rc;
}

}  // namespace

const Command& run_command_row() {
  static const Command row{
      "run", "Run a case: DEM (and what the case declares), results into the output folder",
      declare_run, run_run};
  return row;
}

}  // namespace fz::coupling
