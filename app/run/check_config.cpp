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

bool plug_only(const Case& c) {
  for (const char* s : {"run", "particles", "insert", "contact", "walls", "screw", "barrel",
                        "hopper", "feed", "coupling", "back_pressure", "prefill"})
    if (c.declared(s)) return false;
  for (const char* s : {"plug", "plug_geometry", "plug_operation", "plug_friction",
                        "plug_bulk_density", "plug_stress_ratios", "plug_solver"})
    if (c.declared(s)) return true;
  return false;
}

void check_config(const Case& c, const std::filesystem::path& from) {
  if (plug_only(c)) return;
  check_dem_case(c);
  if (c.declared("screw"))
    check_measuring_sections(c, measuring_frame(c, flight_params(c)),
                             read_barrel(c).diameter);
  if (c.declared("coupling")) (void)coupling_setup(c);
  if (!from.empty()) check_start_from(c, from);
}

}  // namespace fz::coupling
