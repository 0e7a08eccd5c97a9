// The checks of a case before anything is built (check_config.hpp).
#include "app/run/check_config.hpp"

#include "app/config/case.hpp"
#include "app/config/case_config.hpp"
#include "app/observe/measurements.hpp"
#include "app/run/checkpointing.hpp"
#include "app/run/coupled_run.hpp"
#include "app/scene/dem_scene.hpp"
#include "app/scene/extruder_scene.hpp"

namespace fz::coupling {

bool plug_only(const Case& c) { return read_config(c).plug_only(); }

void check_config(const Case& c, const std::filesystem::path& from) {
  const CaseConfig k = read_config(c);
  if (k.plug_only()) return;
  check_dem_case(c);
  if (k.screw)
    check_measuring_sections(c, measuring_frame(c, flight_params(c)), k.barrel.value().diameter);
  if (k.coupling) (void)coupling_setup(c);
  if (!from.empty()) check_start_from(c, from);
}

}  // namespace fz::coupling
