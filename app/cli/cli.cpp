// The feedzone command line. Every command is one row of the table in `commands()`: its name,
// a one-line description, the function that declares its options and the one that runs it.
#include "app/cli/cli.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <span>
#include <string>
#include <vector>

#include "app/config/case.hpp"
#include "app/config/schema.hpp"
#include "app/config/plausibility.hpp"
#include "app/run/checkpointing.hpp"
#include "app/cli/export_command.hpp"
#include "app/output/output_dir.hpp"
#include "app/output/figures.hpp"
#include "app/cli/transition_command.hpp"
#include "app/run/run_case.hpp"
#include "app/run/study.hpp"
#include "app/run/sweep.hpp"
#include "app/version.hpp"

#if __has_include("app/run/plug_alone.hpp")
#include "app/run/plug_alone.hpp"
#define FZ_HAVE_PLUG_COMMAND 1
#else
// TODO: app/run/plug_alone.hpp is being written; `feedzone plug` is registered once it exists
// (touch this file to rebuild). Its declaration, for reference:
namespace fz::coupling {
int run_plug_command(const std::filesystem::path& case_file, const std::filesystem::path& out_dir,
                     bool force, const std::vector<std::string>& overrides);
}
#define FZ_HAVE_PLUG_COMMAND 0
#endif

#if __has_include("app/cli/bench_command.hpp")
#include "app/cli/bench_command.hpp"
#define FZ_HAVE_BENCH_COMMAND 1
#else
// TODO: app/cli/bench_command.hpp is being written; `feedzone bench` is registered once it
// exists (touch this file to rebuild). Its declaration, for reference:
namespace fz::coupling {
int run_bench_command(const std::vector<std::string>& args);
}
#define FZ_HAVE_BENCH_COMMAND 0
#endif

namespace fz::coupling {

namespace {

// Everything any command can be given; each command declares the options it takes.
struct CommandArgs {
  std::string case_file;
  std::string out;
  std::vector<std::string> sets;
  int threads = 0;
  bool force = false;
  std::vector<std::string> rest;  // unparsed arguments (bench)
  std::string from;               // run --from FILE.h5
  std::string resume;             // run --resume DIR
  std::string dir;                // plot DIR
  bool no_plot = false;           // sweep, study --no-plot
  std::vector<std::string> knobs;       // study --knob KEY=v1,v2,...
  std::vector<std::string> references;  // study --reference KEY=v
  std::vector<std::string> dirs;        // transition DIR...
  std::string csv;                      // transition --csv FILE
};

struct Command {
  const char* name;
  const char* description;
  void (*declare)(CLI::App& sub, CommandArgs& a);
  int (*run)(const CommandArgs& a);
};

void add_case(CLI::App& sub, CommandArgs& a) {
  sub.add_option("CASE", a.case_file, "Case file (TOML)")->required();
}
void add_sets(CLI::App& sub, CommandArgs& a) {
  sub.add_option("--set", a.sets,
                 "Override a key: section.key=value (repeatable), validated like the file")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
}
void add_out(CLI::App& sub, CommandArgs& a) {
  sub.add_option("--out", a.out, "Output folder (default results/<case file stem>)");
}
void add_force(CLI::App& sub, CommandArgs& a) {
  sub.add_flag("--force", a.force, "Replace an existing, non-empty output folder");
}

std::filesystem::path out_dir(const CommandArgs& a) {
  return a.out.empty() ? default_out_dir(a.case_file) : std::filesystem::path(a.out);
}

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
                 "checkpoint.h5) with its own case, to its original end")
      ->type_name("DIR");
}
int run_run(const CommandArgs& a) {
  RunOptions opt;
  opt.threads = a.threads;
  opt.force = a.force;
  if (!a.resume.empty()) {
    std::vector<std::string> refused;
    if (!a.case_file.empty()) refused.push_back("a CASE");
    if (!a.from.empty()) refused.push_back("--from");
    if (!a.sets.empty()) refused.push_back("--set");
    if (!a.out.empty()) refused.push_back("--out");
    if (!refused.empty())
      throw InputError({fmt::format(
          "run --resume {} continues the run with its own case and output folder: it takes no {}",
          a.resume, fmt::join(refused, ", "))});
    return resume_run(a.resume, opt);
  }
  if (a.case_file.empty())
    throw InputError({"run needs a CASE file (or --resume DIR to continue a stopped run)"});
  const Case c = Case::load(a.case_file, a.sets);
  opt.out_dir = out_dir(a);
  opt.case_path = a.case_file;
  opt.from = a.from;
  OutputDir::check(opt.out_dir, opt.force);  // refuse before any set-up or simulation
  return run_case(c, opt);
}

void declare_check(CLI::App& sub, CommandArgs& a) {
  add_case(sub, a);
  add_sets(sub, a);
}
int run_check(const CommandArgs& a) {
  const Case c = Case::load(a.case_file, a.sets);
  // The set-up `feedzone run` does before its first step: what run refuses, check refuses.
  std::string plan;
  const bool dem = check_run_set_up(c, &plan);
  for (const auto& w : unit_slip_warnings(c)) std::cerr << "feedzone: warning: " << w << "\n";
  if (!dem)
    std::cerr << "feedzone: note: a case of the plug model only (no DEM sections): checked against "
                 "the schema; run it with feedzone plug\n";
  std::cout << "ok " << c.hash() << "\n" << plan;
  return 0;
}

void declare_schema(CLI::App& sub, CommandArgs& a) {
  sub.add_option("--out", a.out, "Output file, e.g. docs/parameters.md (default: standard output)");
}
int run_schema(const CommandArgs& a) {
  if (a.out.empty()) {  // a command that prints: nothing is written unless asked for
    std::cout << schema_markdown();
    return 0;
  }
  const std::filesystem::path file(a.out);
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << schema_markdown();
  out.flush();
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", file.string()));
  std::cout << "wrote " << file.string() << "\n";
  return 0;
}

#if FZ_HAVE_PLUG_COMMAND
void declare_plug(CLI::App& sub, CommandArgs& a) {
  add_case(sub, a);
  add_out(sub, a);
  add_sets(sub, a);
  add_force(sub, a);
}
int run_plug(const CommandArgs& a) {
  return run_plug_command(a.case_file, out_dir(a), a.force, a.sets);
}
#endif

#if FZ_HAVE_BENCH_COMMAND
void declare_bench(CLI::App& sub, CommandArgs&) {
  sub.prefix_command();
  sub.allow_extras();
  sub.set_help_flag();  // `feedzone bench --help` is the benchmark's own
}
int run_bench(const CommandArgs& a) { return run_bench_command(a.rest); }
#endif

void declare_export(CLI::App& sub, CommandArgs&) {  // options parsed by export_command.cpp
  sub.prefix_command();
  sub.allow_extras();
  sub.set_help_flag();
}
int run_export(const CommandArgs& a) { return run_export_command(a.rest); }

// The options of a batch of runs (sweep, study): where they start from, threads, the folder.
void add_batch_options(CLI::App& sub, CommandArgs& a, const std::string& threads_help,
                       const std::string& out_help, const std::string& figure) {
  sub.add_option("--from", a.from, "Start every run from this checkpoint (e.g. a pre-fill's)")
      ->type_name("FILE.h5");
  sub.add_option("--threads", a.threads, threads_help)->check(CLI::Range(0, 4096));
  sub.add_option("--out", a.out, out_help)->required();
  sub.add_flag("--force", a.force, "Run every value again, replacing earlier results");
  sub.add_flag("--no-plot", a.no_plot, "Do not draw " + figure);
}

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

void declare_plot(CLI::App& sub, CommandArgs& a) {
  sub.add_option("DIR", a.dir, "A run folder (results.h5) or a sweep folder (sweep.json)")
      ->required();
}
int run_plot(const CommandArgs& a) { return run_plot_command(a.dir); }

void declare_transition(CLI::App& sub, CommandArgs& a) {
  sub.add_option("DIR", a.dirs, "Finished coupled run folders, or sweep folders (their runs)")
      ->required();
  sub.add_option("--set", a.sets, "Another criterion: coupling.key=value (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  sub.add_option("--csv", a.csv, "Also write the table to this CSV file");
}
int run_transition(const CommandArgs& a) {
  std::vector<std::filesystem::path> dirs(a.dirs.begin(), a.dirs.end());
  return run_transition_command(dirs, a.sets, a.csv);
}

// The one table of commands, in the order --help lists them.
std::span<const Command> commands() {
  static const Command table[] = {
    {"run", "Run a case: DEM (and what the case declares), results into the output folder",
     declare_run, run_run},
    {"check", "Validate a case file (and overrides) as run's set-up does; prints ok and the hash",
     declare_check, run_check},
    {"schema", "Print (or --out FILE: write) the parameter reference generated from the schema", declare_schema,
     run_schema},
    {"sweep", "Run a case once per value of one or more keys; tables and the output-speed fit",
     declare_sweep, run_sweep_cmd},
    {"study", "Measure speed against accuracy: vary each knob alone, compare with its reference",
     declare_study, run_study_cmd},
    {"plot", "Draw the figures of a run folder (results.h5) or a sweep folder (sweep.json)",
     declare_plot, run_plot},
    {"transition",
     "Detect the transition again on finished coupled runs, with other criteria (no DEM run)",
     declare_transition, run_transition},
    {"export", "Write a run's pellets (a snapshot or the final state) as a LIGGGHTS data file or "
     "a CSV", declare_export, run_export},
#if FZ_HAVE_PLUG_COMMAND
    {"plug", "Run the plug model alone on a case", declare_plug, run_plug},
#endif
#if FZ_HAVE_BENCH_COMMAND
    {"bench", "Benchmarks (arguments are passed on; see feedzone bench --help)", declare_bench,
     run_bench},
#endif
  };
  return table;
}

void print_error_lines(const std::string& text) {
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto end = text.find('\n', start);
    const std::string line =
        text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!line.empty()) std::cerr << "feedzone: error: " << line << "\n";
    if (end == std::string::npos) break;
    start = end + 1;
  }
}

}  // namespace

std::filesystem::path default_out_dir(const std::filesystem::path& case_file) {
  return std::filesystem::path("results") / case_file.stem();
}

int run_cli(int argc, char** argv) {
  CLI::App app{"feedzone: DEM + plug model of the feed section of a single-screw extruder"};
  app.name("feedzone");
  app.set_version_flag("--version", fz::version, "Print the version and exit");
  app.require_subcommand(1);

  CommandArgs args;
  std::vector<std::pair<CLI::App*, const Command*>> subs;
  for (const auto& cmd : commands()) {
    CLI::App* sub = app.add_subcommand(cmd.name, cmd.description);
    cmd.declare(*sub, args);
    subs.emplace_back(sub, &cmd);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    print_error_lines(e.what());
    std::cerr << "run 'feedzone --help' for usage\n";
    return 2;
  }

  try {
    for (const auto& [sub, cmd] : subs)
      if (sub->parsed()) {
        args.rest = sub->remaining();
        return cmd->run(args);
      }
    return 2;
  } catch (const InputError& e) {
    for (const auto& line : e.errors()) print_error_lines(line);
    return 2;
  } catch (const std::exception& e) {
    print_error_lines(e.what());
    return 1;
  }
}

}  // namespace fz::coupling
