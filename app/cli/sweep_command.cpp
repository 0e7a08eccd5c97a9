// `feedzone sweep CASE --set KEY=v1,v2,...`: one run per value (app/run/sweep.hpp).
#include "app/cli/command.hpp"
#include "app/run/sweep.hpp"

namespace fz::coupling {

namespace {

void declare_sweep(CLI::App& sub, CommandArgs& a) {
  add_case(sub, a);
  sub.add_option("--set", a.sets,
                 "Swept key and its values: section.key=v1,v2,... (repeatable; runs are the "
                 "product of the swept keys; a single value applies to every run)")
      ->allow_extra_args(false)
      ->type_name("KEY=V1,V2,...");
  add_batch_options(sub, a, "OpenMP threads per run (0 = the runtime's default)",
                    "Sweep folder: one run folder per value, sweep.csv, sweep.json", "sweep.png");
}
int run_sweep_cmd(const CommandArgs& a) {
  SweepOptions opt;
  opt.case_file = a.case_file;
  opt.sets = a.sets;
  opt.from = a.from;
  opt.threads = a.threads;
  opt.out_dir = a.out;
  opt.force = a.force;
  opt.plot = !a.no_plot;
  return run_sweep(opt);
}

}  // namespace

const Command& sweep_command_row() {
  static const Command row{
      "sweep", "Run a case once per value of one or more keys; tables and the output-speed fit",
      declare_sweep, run_sweep_cmd};
  return row;
}

}  // namespace fz::coupling
