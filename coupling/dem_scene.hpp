// Builds the DEM system a case declares: contact law, walls, time step, and the initial
// insertion. Only what the case declares is built. Every inconsistency between keys (a time
// step above the stable limit, an insertion region too small for the particles) is an
// InputError naming the key, found before anything is written.
#pragma once
#include <string>

#include "coupling/case/case.hpp"
#include "dem/engine/system.hpp"

namespace fz::coupling {

struct TimeStepInfo {
  double dt = 0;            // the step used [s]
  double stable_limit = 0;  // 2 sqrt(m_eff,min / k_stiff) [s]
  double contact_time = 0;  // pi sqrt(m_eff,min / k_stiff) [s]
  bool automatic = false;
};

struct DemScene {
  dem::System system;
  TimeStepInfo time_step;
  std::string law;
};

DemScene build_dem_scene(const Case& c);

}  // namespace fz::coupling
