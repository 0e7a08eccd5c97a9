// The back pressure of [back_pressure] boundary = "wall" (the default; docs/coupling.md §2): a
// stress-controlled plate (dem/walls/servo_plate.hpp, dem/boundaries/stress_servo.hpp) across the
// barrel just past the screw's tip, facing upstream, whose axial position follows a force
// controller holding P A on it (A = π (R_b² − R_r²), the annulus it faces; the flights end at the
// tip). It is a relief valve: the flights end at screw.length, the root runs on for a land of two
// pellet diameters to its end x_t (so that no pellet is pinched between a turning flight's end and
// the plate), and the gap h = x_plate − x_t between the root's end and the plate is the only way
// out. While h is below a
// pellet diameter nothing passes; when the bed pushes harder than P A the plate retreats, the gap
// opens, and pellets squeeze radially inwards past the root's rim into the space behind the tip,
// where they are removed and counted as discharged (the throughput). So the bed feels P through
// contacts on its whole face, the face stays covered, and the mass flow is what the screw conveys
// against P: a DEM result, not a rate the boundary imposes.
#pragma once
#include <cstdint>
#include <memory>

#include "app/config/case.hpp"
#include "app/output/checkpoint.hpp"
#include "app/output/summary.hpp"
#include "dem/boundaries/stress_servo.hpp"
#include "dem/engine/system.hpp"

namespace fz::coupling {

struct BackPressureWall {
  std::shared_ptr<dem::StressServo> servo;
  double tip_x = 0;        // x_t: the root's end (screw.length + the land), the plate's home [m]
  double root_radius = 0;  // R_r [m]
  double area = 0;         // A [m^2]
  double pressure = 0;     // P set [Pa]
  std::uint64_t check_interval = 10;  // steps between the removals behind the tip
  std::uint64_t steps = 0;
  std::uint64_t released = 0;  // pellets removed behind the tip in this run
  double max_overlap = 0;      // largest overlap fraction of any step since the start
  double coverage = 0;         // share of the face the pellets touching the plate cover, last step
  // Largest overlap of a pellet on the plate itself is in the System's step statistics.

  // After each System::step(): the controller moves the plate.
  void after_step(dem::System& sys);
  // Before each System::step() (a step's end state stays complete, as a checkpoint needs): the
  // lists' rebuild the plate's travel asks for, and every check_interval steps the removal of the
  // pellets that passed the gap (centre downstream of the tip and inside the root's radius).
  void before_step(dem::System& sys);
  // New target pressure at time t [s], ramped over the case's ramp_time (the two-way iteration).
  void set_pressure(double P, double t);
  // Restarts the controller's ramp from 0 at t (the run's start), keeping the plate where it is.
  void restart(double t);
  void summarise(Summary& s) const;
  void save(CheckpointMeta& m) const;
  // Takes back what save() wrote and puts the plate where it was (before System::restore_state,
  // so that the lists are rebuilt around the plate's saved position). Not `resume` (a new run
  // --from the state): only the plate's position; the target, ramp and means are this run's.
  void restore(const CheckpointMeta& m, dem::System& sys, bool resume);

 private:
  void reset_means(double t);
  double ramp_start_ = 0;  // means count from the end of the ramp that started here [s]
  double force_sum_ = 0, target_sum_ = 0, travel_sum_ = 0, coverage_sum_ = 0;
  std::uint64_t samples_ = 0, saturated_ = 0, wide_open_ = 0;
};

// The land: how far the root runs on past the flights' end [m] (2 particles.diameter).
double back_pressure_land(const Case& c);

// Adds the plate to sys (the last wall), closed (half a diameter past the root's end), and its
// controller from [back_pressure]. Throws InputError for parameters the controller refuses.
std::shared_ptr<BackPressureWall> build_back_pressure_wall(const Case& c, dem::System& sys);

}  // namespace fz::coupling
