// `feedzone study CASE --knob KEY=v1,v2,...`: speed against accuracy, one knob at a time
// (app/run/study.hpp).
#include "app/cli/command.hpp"
#include "app/run/study.hpp"

namespace fz::coupling {

namespace {

void declare_study(CLI::App& sub, CommandArgs& a) {
  add_case(sub, a);
  sub.add_option("--knob", a.knobs,
                 "A knob and its values, varied alone around the case: KEY=v1,v2,... with KEY a "
                 "case key or stiffness_scale, turns, threads (repeatable; the first value is the "
                 "reference)")
      ->allow_extra_args(false)
      ->type_name("KEY=V1,V2,...")
      ->required();
  sub.add_option("--reference", a.references,
                 "The knob's reference value, if not its first: KEY=v (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=V");
  sub.add_option("--set", a.sets, "Override a key in every run: section.key=value (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  add_batch_options(sub, a,
                    "OpenMP threads per run, but for the threads knob (0 = the runtime's default)",
                    "Study folder: one run folder per distinct run, study.csv, study.json, "
                    "study.md, pareto.png",
                    "pareto.png");
}
int run_study_cmd(const CommandArgs& a) {
  StudyOptions opt;
  opt.case_file = a.case_file;
  opt.knobs = a.knobs;
  opt.references = a.references;
  opt.sets = a.sets;
  opt.from = a.from;
  opt.threads = a.threads;
  opt.out_dir = a.out;
  opt.force = a.force;
  opt.plot = !a.no_plot;
  return run_study(opt);
}

}  // namespace

const Command& study_command_row() {
  static const Command row{
      "study", "Measure speed against accuracy: vary each knob alone, compare with its reference",
      declare_study, run_study_cmd};
  return row;
}

}  // namespace fz::coupling
