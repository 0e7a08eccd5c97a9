// The extruder scene of a case that declares [screw]: the barrel (with the feed opening when a
// hopper is declared), the rotating screw root and helical flights, the hopper throat walls, the
// drive-end plate, an open discharge (a sink) or a closed end plate at the screw end, or a
// periodic section of a whole number of leads instead of both ends; the hopper feed or a channel
// fill; the screw speed against time; the escape guard; the seed's pre-fill protocol; and, when
// the case declares [back_pressure], the back-pressure zone at the open discharge
// (dem/boundaries/back_pressure.hpp) as a force field whose handle the coupling keeps. Only
// what the case declares is built. The driver (run_case.cpp) steps the system through advance(),
// which applies the screw speed between steps and runs the feed, the guard and the settling test
// at their intervals. Conventions: docs/extruder-scene.md.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/scene/back_pressure_wall.hpp"
#include "app/config/case.hpp"
#include "app/output/summary.hpp"
#include "dem/boundaries/back_pressure.hpp"
#include "dem/core/random.hpp"
#include "dem/engine/system.hpp"
#include "dem/observers/escape_guard.hpp"
#include "dem/sources/hopper_feed.hpp"

namespace fz::coupling {

struct DemScene;
class Measurements;

// Screw speed [1/min] against time [s]: constant, or piecewise linear through (time, rpm) points,
// held at the end values outside them. Positive conveys towards +x.
struct ScrewSpeed {
  std::vector<double> time;  // strictly increasing; one point = constant
  std::vector<double> rpm;
  double at(double t) const;
};

// Angular velocity about +x of the right-handed screw at `rpm` [rad/s]: -2 pi rpm / 60.
double screw_omega(double rpm);

struct ExtruderScene {
  // Wall indices in the System.
  std::vector<std::size_t> screw_walls;   // rotating: root, flights
  std::vector<std::size_t> guarded_walls;  // barrel, root, flights, hopper
  double barrel_radius = 0, root_radius = 0, lead = 0;
  bool periodic = false;
  bool open_discharge = false;
  ScrewSpeed speed;

  std::optional<dem::HopperFeed> feed;
  std::uint64_t feed_interval = 500;
  dem::EscapeGuard guard{{}, 0.5};
  std::uint64_t guard_interval = 1000;
  double mean_pellet_mass = 0;  // [kg]
  Summary initial_fill;          // how the channel was filled (channel_fill_scene.hpp)
  bool has_initial_fill = false;

  // [back_pressure]: the zone the System applies as a force field (shared with it); null when the
  // case declares none. The two-way coupling calls set_pressure on it between DEM iterations.
  std::shared_ptr<dem::BackPressureZone> back_pressure;
  // [back_pressure] boundary = "wall" (the default): the plate past the tip (back_pressure_wall.hpp);
  // null otherwise. At most one of the two is set.
  std::shared_ptr<BackPressureWall> back_pressure_wall;
  bool has_back_pressure() const { return back_pressure || back_pressure_wall; }
  // New target pressure [Pa] at time t, ramped (the two-way iteration).
  void set_back_pressure(double P, double t);
  // Restarts the zone's ramp from 0 at time t [s] (the run's start: a run --from a checkpoint
  // starts its ramp there, not at the time the scene was built).
  void restart_back_pressure(double t);

  // Pre-fill: feed with the screw turning until the feed is done, stop, settle.
  bool prefill = false;
  double settle_energy = 0;      // [J per pellet]
  double min_settle_time = 0;    // [s]
  std::uint64_t settle_interval = 1000;
  std::string checkpoint_name;

  // Progress.
  double t_start = 0;           // simulated time at the start of the run [s]
  double turned = 0;            // screw rotation since the start, magnitude [rad]
  double rpm_now = 0;
  bool stopped = false;         // pre-fill: the screw has been stopped
  double stop_time = 0;         // when [s]
  bool settled = false;
  double settled_time = 0;
  double torque_sum = 0, power_sum = 0, rotating_time = 0;  // integrals over the run
  double torque_now = 0;
  std::uint64_t steps_run = 0;
  // What the run's summary counts from: pellets discharged and net period crossings before this
  // run (a run --from a checkpoint), escape checks before a resume.
  std::uint64_t discharged_at_start = 0;
  std::int64_t crossings_at_start = 0;
  std::uint64_t escape_checks_before = 0;

  // n steps (fewer when the pre-fill settles first).
  // With `m`, the observers run around every step (app/observe/measurements.hpp).
  void advance(dem::System& sys, std::uint64_t n, Measurements* m = nullptr);
  bool finished() const { return prefill && settled; }
  std::string progress() const;  // "rpm 100.0  turns 2.25  fed 1680"
  // The extruder's keys of summary.json.
  void summarise(const dem::System& sys, Summary& s) const;
  // Non-empty when pellets escaped: names the wall, the pellet, where and when.
  std::string escape_report() const;

  // The driver's state, by name ("extruder.*", with the plate's "back_pressure.*" and the feed's
  // generator): what advance() reads to decide the feed batches, the speed and the pre-fill's
  // stop and settling, and the sums its summary reports, so that a resumed run continues exactly.
  void save(CheckpointMeta& m) const;
  // Takes it back for --resume (InputError naming the file and the missing value; a run whose
  // pellets had escaped is not resumed).
  void restore(const CheckpointMeta& m, const std::filesystem::path& file);

  // At the end of a run, before summary.json is written: the extruder's summary keys and, for a
  // settled pre-fill, its checkpoint in `folder` (app/output/checkpoint.hpp).
  void finish(const Case& c, const dem::System& sys, const std::string& law, Summary& s,
              const std::filesystem::path& folder) const;
  // After the results are committed: 1 (with the reason on stderr) when pellets escaped or a
  // pre-fill did not settle within run.duration, else 0.
  int exit_code() const;
};

// Builds the extruder scene of a case with [screw] into scene (the System with the case's law,
// time step and [[walls]]). Throws InputError for geometry the case cannot have.
void build_extruder(const Case& c, DemScene& scene);

// A case without [screw] must not declare the extruder's other sections; throws InputError
// naming the first such section.
void refuse_extruder_parts_without_screw(const Case& c);

// The screw's flights as the scene builds them from [screw] and [barrel] (over [0, screw.length],
// or a periodic section's period with a lead to spare at each end).
dem::HelicalFlightParams flight_params(const Case& c);

}  // namespace fz::coupling
