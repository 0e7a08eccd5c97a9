// `feedzone plug CASE`: the plug model alone on a case (app/run/plug_alone.hpp).
#include "app/cli/command.hpp"
#include "app/run/plug_alone.hpp"

namespace fz::coupling {

namespace {

void declare_plug(CLI::App& sub, CommandArgs& a) {
  add_case(sub, a);
  add_out(sub, a);
  add_sets(sub, a);
  add_force(sub, a);
}
int run_plug(const CommandArgs& a) {
  return run_plug_command(a.case_file, out_dir(a), a.force, a.sets);
}

}  // namespace

const Command& plug_command_row() {
  static const Command row{"plug", "Run the plug model alone on a case", declare_plug, run_plug};
  return row;
}

}  // namespace fz::coupling
