// [run]: how long to simulate, the time step, the random seed, gravity and progress reporting.
#include "app/config/schema.hpp"

namespace fz::coupling {

SectionSpec run_section() {
  using V = std::vector<double>;
  return {
      .name = "run",
      .optional = true,  // a plug-only case has no DEM; feedzone run demands it (dem_scene.cpp)
      .doc = "Simulated time, time step, seed, gravity.",
      .keys =
          {
              {"run.duration", ValueType::Real, "s", std::nullopt, Range::above(0),
               "Simulated time to run."},
              {"run.dt", ValueType::Real, "s", 0.0, Range::at_least(0),
               "Time step; 0 = automatic (dt_fraction times the shortest contact duration, from "
               "the stiffest spring k2 and the smallest mass)."},
              {"run.dt_fraction", ValueType::Real, "", 0.1, Range::open_closed(0, 0.5),
               "Automatic time step as a fraction of the shortest contact duration pi sqrt(m_eff/k2) "
               "(0.1: 2.1e-5 s for 3 mm HDPE at k1 = 375 N/m, e = 0.5; 0.05 gives the seed's 1e-5 "
               "s). 0.1 is the cheapest step within the tolerances of docs/speed-accuracy.md on the "
               "seed's 100 rpm case (output -1.2 %, 53 % of the cost) and the demo."},
              {"run.allow_unstable_dt", ValueType::Boolean, "-", false, Range::any(),
               "Run even when dt exceeds the stable limit (otherwise such a dt is refused)."},
              {"run.seed", ValueType::Integer, "", std::int64_t{1}, Range::at_least(0),
               "Seed of the random number generator (insertion, size distribution)."},
              {"run.gravity", ValueType::RealVector3, "m/s^2", V{0.0, 0.0, -9.81}, Range::any(),
               "Gravitational acceleration."},
              {"run.progress_interval", ValueType::Real, "s", 0.0, Range::at_least(0),
               "Simulated time between progress lines; 0 = 1/20 of the duration."},
              {"run.max_overlap_fraction", ValueType::Real, "-", 0.2, Range::open_closed(0, 1),
               "Stability guard: the run stops (keeping its last good checkpoint) when a contact's "
               "overlap exceeds this fraction of the smaller diameter (the springs are too soft "
               "for the load or the step too large for the impact speed)."},
          },
  };
}

}  // namespace fz::coupling
