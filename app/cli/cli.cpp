// The feedzone command line. Every command is one row of the table in `commands()` (its name,
// a one-line description, the function that declares its options and the one that runs it),
// defined in its own file app/cli/<name>_command.cpp.
#include "app/cli/cli.hpp"

#include <CLI/CLI.hpp>
#include <iostream>
#include <span>
#include <string>
#include <vector>

#include "app/cli/command.hpp"
#include "app/config/case.hpp"
#include "app/version.hpp"

namespace fz::coupling {

namespace {

// The one table of commands, in the order --help lists them.
std::span<const Command> commands() {
  static const Command table[] = {
      run_command_row(),   check_command_row(), schema_command_row(),     sweep_command_row(),
      study_command_row(), plot_command_row(),  transition_command_row(), export_command_row(),
      plug_command_row(),  bench_command_row(),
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
