// Builds the DEM system a case declares: contact law, walls, time step, and the initial
// insertion. Only what the case declares is built. Every inconsistency between keys (a time
// step above the stable limit, an insertion region too small for the particles) is an
// InputError naming the key, found before anything is written.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "app/config/case.hpp"
#include "dem/engine/system.hpp"

namespace fz::coupling {

struct TimeStepInfo {
  double dt = 0;            // the step used [s]
  double stable_limit = 0;  // 2 sqrt(m_eff,min / k_stiff) [s]
  double contact_time = 0;  // pi sqrt(m_eff,min / k_stiff) [s]
  bool automatic = false;
};

struct ExtruderScene;  // app/scene/extruder_scene.hpp
class Measurements;    // app/observe/measurements.hpp

struct DemScene {
  dem::System system;
  TimeStepInfo time_step;
  std::string law;
  std::shared_ptr<ExtruderScene> extruder{};  // a case with [screw]: its walls, feed, speed
  std::shared_ptr<Measurements> measurements{};  // the run's observers (set by run_case)
};

// The case's contact law ([contact]).
dem::ContactLaw make_law(const Case& c);

// With [screw] the extruder scene (app/scene/extruder_scene.hpp) instead of [insert].
DemScene build_dem_scene(const Case& c);

// n steps: through the extruder's driver when there is one (screw speed, feed, guard, pre-fill;
// fewer steps when a pre-fill settles), else System::run; the observers around every step when
// the scene has them.
void advance(DemScene& scene, std::uint64_t n);
// A pre-fill that has settled: the run ends here.
bool finished(const DemScene& scene);

}  // namespace fz::coupling
