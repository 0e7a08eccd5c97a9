// A stress-controlled plate: a flat wall (ServoPlate, the shape) whose position along its normal
// follows a force controller (StressServo), so that the pellets pressing on it feel a set total
// force through their contacts, as a die or a melt pool pushes on the face of a bed. The idea is
// that of LIGGGHTS's `fix mesh/surface/stress/servo` (a wall moved along an axis by a controller on
// its contact force, with a speed cap); the controller here is our own:
//
//   e = (F - F_t(t)) / F_set,   u' = clamp(k_p e + k_i ∫e dt, -v_max, v_max),
//
// F = the push of the pellets on the plate along -n (the wall's reaction, n the plate's normal
// into the pellets), F_t the target (ramped linearly from the previous target over ramp_time;
// F_set the larger of the set target and the ramp's start; a zero target lets the plate retreat),
// u the plate's travel from its home along -n (u > 0: retreat, away from the pellets), kept in
// [u_min, u_max]. The caller may scale F_t by the share of the face the pellets cover, so that a
// few pellets touching the plate feel the pressure on their own area, not the whole force. The error is relative, so one gain serves every target: with the plate on a
// bed of contact stiffness K_b [N/m] the loop settles with the time constant F_t / (K_b k_p); a
// case whose spring carries its pressure at a fixed overlap (docs/coupling.md §2.3) has K_b ∝ F_t,
// so the time constant does not change with the pressure. Since the output is a speed, the
// proportional term alone already holds the mean force at the target whenever the plate stands
// still (the position integrates the error); the integral term (anti-windup: it stops growing
// while the speed or the travel is saturated) removes the lag against a bed that moves at a
// steady speed. No pellet is pushed individually: all force goes through contacts.
//
// Neighbour lists: the plate's candidates are the pellets within cutoff + reach of its plane at a
// rebuild; before_step() forces a rebuild when the plate has moved more than `reach` since the
// last one, so no contact is missed (the lists' own skin covers the pellets' motion).
// Units: SI (N, m, s).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "dem/engine/system.hpp"
#include "dem/walls/servo_plate.hpp"

namespace fz::dem {

struct StressServoParams {
  Real target_force = 0;   // F_t [N], >= 0
  Real gain = 0.02;        // k_p [m/s] per unit relative force error, > 0
  Real integral_gain = 0;  // k_i [m/s^2], >= 0
  Real max_speed = 0.05;   // v_max [m/s], > 0
  Real min_travel = 0;     // u_min [m]
  Real max_travel = 0;     // u_max [m], >= u_min
  Real ramp_time = 0;      // [s], >= 0
};

// The controller's state after its last update, and the means since the last reset.
struct StressServoReport {
  Real time = 0;         // [s]
  Real target = 0;       // F_t(t) [N]
  Real force = 0;        // F, the pellets' push along -n [N]
  Real travel = 0;       // u [m]
  Real speed = 0;        // u' [m/s]
  bool saturated = false;  // the speed cap or a travel limit held the plate last step
  // Since reset_means(): sums of F and F_t, steps, and the steps the plate was saturated.
  double force_sum = 0, target_sum = 0, force_sq_sum = 0;
  std::uint64_t samples = 0, saturated_samples = 0;
  Real mean_force() const { return samples ? force_sum / static_cast<double>(samples) : 0; }
  Real mean_target() const { return samples ? target_sum / static_cast<double>(samples) : 0; }
  Real force_std() const {
    if (samples < 2) return 0;
    const double m = mean_force();
    return std::sqrt(std::max(0.0, force_sq_sum / static_cast<double>(samples) - m * m));
  }
};

// What a checkpoint keeps so that a resumed run continues exactly.
struct StressServoState {
  Real travel = 0, integral = 0, ramp_from = 0, ramp_start = 0, target = 0;
  Real travel_at_build = 0;  // u when the lists were last built
  StressServoReport last;
};

class StressServo {
 public:
  // `wall`: the index in `sys` of a wall whose shape is a ServoPlate; its current point is the
  // home (u = 0) shifted by `travel` (u) along -normal. The ramp starts at start_time from 0.
  // Throws std::invalid_argument naming the parameter and its range.
  StressServo(const StressServoParams& params, std::size_t wall, const Vec3& home, Real travel,
              Real start_time)
      : p_(params), wall_(wall), home_(home), u_(travel), ramp_start_(start_time) {
    auto require = [](bool ok, const char* what, const char* range, Real v) {
      if (!ok)
        throw std::invalid_argument(std::string("stress servo: ") + what + " = " +
                                    std::to_string(v) + " must be " + range);
    };
    require(std::isfinite(p_.target_force) && p_.target_force >= 0, "target_force [N]", ">= 0",
            p_.target_force);
    require(std::isfinite(p_.gain) && p_.gain > 0, "gain [m/s]", "> 0", p_.gain);
    require(std::isfinite(p_.integral_gain) && p_.integral_gain >= 0, "integral_gain [m/s^2]",
            ">= 0", p_.integral_gain);
    require(std::isfinite(p_.max_speed) && p_.max_speed > 0, "max_speed [m/s]", "> 0",
            p_.max_speed);
    require(std::isfinite(p_.max_travel) && p_.max_travel >= p_.min_travel, "max_travel [m]",
            ">= min_travel", p_.max_travel);
    require(std::isfinite(p_.ramp_time) && p_.ramp_time >= 0, "ramp_time [s]", ">= 0",
            p_.ramp_time);
    require(u_ >= p_.min_travel && u_ <= p_.max_travel, "travel [m]", "in [min, max]_travel", u_);
    last_.time = start_time;
    last_.travel = u_;
    u_build_ = u_;
  }

  // F_t(t): linear from the target before the last set_target (0 at the start) over ramp_time.
  Real target_at(Real time) const {
    if (p_.ramp_time <= 0 || time >= ramp_start_ + p_.ramp_time) return p_.target_force;
    const Real s = std::max<Real>(0, (time - ramp_start_) / p_.ramp_time);
    return ramp_from_ + s * (p_.target_force - ramp_from_);
  }
  void set_target(Real force, Real time) {
    if (!(std::isfinite(force) && force >= 0))
      throw std::invalid_argument("stress servo: target_force = " + std::to_string(force) +
                                  " must be >= 0");
    ramp_from_ = target_at(time);
    ramp_start_ = time;
    p_.target_force = force;
  }

  // After each System::step(): reads the plate's reaction from that step, moves the plate for
  // the next one (explicit: u += u' dt), and accumulates the means. `coverage` in [0, 1] scales
  // the target: the share of the face the pellets present (1: a bed covers it), so that a few
  // pellets arriving at the plate are pressed with the pressure on their own area, not the
  // whole force.
  void update(System& sys, Real coverage = 1) {
    const Real dt = sys.settings().dt, t = sys.time();
    Wall& w = sys.walls_mut()[wall_];
    auto* plate = std::get_if<ServoPlate>(&w.shape);
    if (!plate) throw std::logic_error("stress servo: wall '" + w.name + "' is not a ServoPlate");
    if (sys.stats().rebuilds != rebuilds_seen_) {  // the lists were built at the current point
      rebuilds_seen_ = sys.stats().rebuilds;
      u_build_ = u_;
    }
    const Real force = -w.reaction_force.dot(plate->normal);
    const Real target = target_at(t) * std::clamp<Real>(coverage, 0, 1);
    // Relative to the set target (not the ramped one), so that the gain is the same during a ramp.
    const Real scale = std::max<Real>({p_.target_force, ramp_from_, Real(1e-12)});
    const Real e = (force - target) / scale;
    Real v = p_.gain * e + p_.integral_gain * integral_;
    const Real vc = std::clamp(v, -p_.max_speed, p_.max_speed);
    Real u = u_ + vc * dt;
    const Real uc = std::clamp(u, p_.min_travel, p_.max_travel);
    const bool saturated = vc != v || uc != u;
    // Anti-windup: the integral grows only while its growth is not held by a limit.
    if (!saturated || (e > 0) != (v > 0)) integral_ += e * dt;
    u_ = uc;
    plate->point = home_ - u_ * plate->normal;
    rebuild_due_ = std::abs(u_ - u_build_) > plate->reach;
    last_.time = t;
    last_.target = target;
    last_.force = force;
    last_.travel = u_;
    last_.speed = (uc - (u - vc * dt)) / dt;
    last_.saturated = saturated;
    last_.force_sum += force;
    last_.force_sq_sum += static_cast<double>(force) * force;
    last_.target_sum += target;
    ++last_.samples;
    if (saturated) ++last_.saturated_samples;
  }

  // Before the next System::step(): when the plate has moved more than its reach since the lists
  // were built, they are rebuilt in that step (not after a step, whose state must stay complete
  // for a checkpoint).
  void before_step(System& sys) {
    if (rebuild_due_) sys.particles_mut();
    rebuild_due_ = false;
  }

  void reset_means() {
    last_.force_sum = last_.target_sum = last_.force_sq_sum = 0;
    last_.samples = last_.saturated_samples = 0;
  }

  StressServoState state() const {
    return {u_, integral_, ramp_from_, ramp_start_, p_.target_force, u_build_, last_};
  }
  // Takes back a state(); with `sys`, also puts the plate where it was when that state's lists
  // were built (do this before System::restore_state, which rebuilds the lists as they were, as
  // it does with the walls' build-time angles), and sync_rebuilds() after it.
  void set_state(const StressServoState& s, System* sys = nullptr) {
    u_ = s.travel;
    integral_ = s.integral;
    ramp_from_ = s.ramp_from;
    ramp_start_ = s.ramp_start;
    p_.target_force = s.target;
    last_ = s.last;
    if (!sys) return;
    Wall& w = sys->walls_mut()[wall_];
    u_build_ = s.travel_at_build;
    if (auto* plate = std::get_if<ServoPlate>(&w.shape)) plate->point = home_ - u_build_ * plate->normal;
  }
  // After System::restore_state: the plate where the state had it, and the rebuild count from
  // here on the System's.
  void sync_rebuilds(System& sys) {
    Wall& w = sys.walls_mut()[wall_];
    if (auto* plate = std::get_if<ServoPlate>(&w.shape)) plate->point = home_ - u_ * plate->normal;
    rebuilds_seen_ = sys.stats().rebuilds;
  }

  const StressServoParams& params() const { return p_; }
  const StressServoReport& last() const { return last_; }
  std::size_t wall() const { return wall_; }
  Real travel() const { return u_; }

 private:
  StressServoParams p_;
  std::size_t wall_;
  Vec3 home_;
  Real u_ = 0, integral_ = 0;
  Real ramp_from_ = 0, ramp_start_ = 0;
  std::uint64_t rebuilds_seen_ = ~std::uint64_t{0};
  Real u_build_ = 0;
  bool rebuild_due_ = false;
  StressServoReport last_;
};

}  // namespace fz::dem
