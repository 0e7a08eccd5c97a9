// `feedzone plot DIR`: the figures of a run or a sweep folder (app/output/figures.hpp).
#include "app/cli/command.hpp"
#include "app/output/figures.hpp"

namespace fz::coupling {

namespace {

void declare_plot(CLI::App& sub, CommandArgs& a) {
  sub.add_option("DIR", a.dir, "A run folder (results.h5) or a sweep folder (sweep.json)")
      ->required();
}
int run_plot(const CommandArgs& a) { return run_plot_command(a.dir); }

}  // namespace

const Command& plot_command_row() {
  static const Command row{
      "plot", "Draw the figures of a run folder (results.h5) or a sweep folder (sweep.json)",
      declare_plot, run_plot};
  return row;
}

}  // namespace fz::coupling
