// [back_pressure] boundary = "wall": the plate past the screw's tip, its controller from the case,
// the removal of the pellets that passed the gap, its summary and its checkpoint entries.
#include "app/scene/back_pressure_wall.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "app/config/case_config.hpp"

namespace fz::coupling {

double back_pressure_land(const Case& c) { return 2 * read_particles(c).diameter; }

std::shared_ptr<BackPressureWall> build_back_pressure_wall(const Case& c, dem::System& sys) {
  const CaseConfig k = read_config(c);
  const BackPressureConfig& bp = k.back_pressure.value();
  auto w = std::make_shared<BackPressureWall>();
  const double Rb = k.barrel_radius();
  const double Rr = k.root_radius();
  const double d = k.particles.value().diameter;
  // The root runs on past the flights' end (screw.length) for a land of two diameters
  // (extruder_scene.cpp builds it so): a pellet between the plate and a flight's end would be
  // pinched by the turning flight, a pellet on the land is pressed only by the bed.
  w->tip_x = k.screw->length.value() + back_pressure_land(c);
  w->root_radius = Rr;
  w->area = std::numbers::pi * (Rb * Rb - Rr * Rr);
  w->pressure = bp.pressure;
  dem::StressServoParams sp;
  sp.target_force = w->pressure * w->area;
  sp.gain = bp.gain;
  sp.integral_gain = bp.integral_gain;
  sp.max_speed = bp.max_speed;
  // Closed: half a diameter past the root's end, too narrow for a pellet to pass the rim.
  sp.min_travel = 0.5 * d;
  sp.max_travel = bp.max_opening.value_or(4 * d);
  sp.ramp_time = bp.ramp_time;
  const dem::Vec3 home(w->tip_x, 0, 0);
  // The plate starts closed, clear of every pellet centred upstream of the flights' end (an open
  // discharge there removed every centre past it).
  const double start = sp.min_travel;
  dem::Wall plate;
  plate.name = "back_pressure_plate";
  plate.shape = dem::ServoPlate{home + start * dem::Vec3::UnitX(), -dem::Vec3::UnitX(),
                                0.5 * sys.settings().skin};
  plate.mu = bp.plate_friction;
  const std::size_t iplate = sys.add_wall(plate);
  try {
    w->servo = std::make_shared<dem::StressServo>(sp, iplate, home, start, sys.time());
  } catch (const std::invalid_argument& e) {
    throw InputError({fmt::format("{}: [back_pressure]: {}", c.where("back_pressure"), e.what())});
  }
  return w;
}

void BackPressureWall::after_step(dem::System& sys) {
  // Coverage of the face: the pellets whose centres lie within 1.5 diameters of touching the
  // plate (a slab 1.5 d thick of a bed at packing phi holds centres whose sum pi r^2 is 1.5 phi A)
  // against discs packed hexagonally, which cover phi_hex = pi / (2 sqrt 3) of a plane:
  // min(1, sum pi r^2 / (phi_hex A)), 1 for a bed of packing 0.6 phi_hex = 0.54 and more (as the
  // zone's coverage, dem/boundaries/back_pressure.hpp).
  const auto& p = sys.particles();
  const double x_plate = tip_x + servo->travel();
  double s_touch = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.x[i].x() > x_plate - 4 * p.radius[i]) s_touch += p.radius[i] * p.radius[i];
  constexpr double kHexDiscs = 0.9068996821171089;  // pi / (2 sqrt 3)
  coverage = std::min(1.0, std::numbers::pi * s_touch / (kHexDiscs * area));
  servo->update(sys, coverage);
  max_overlap = std::max(max_overlap, sys.stats().max_overlap_fraction);
  const auto& r = servo->last();
  const double ramp_end = ramp_start_ + servo->params().ramp_time;
  if (r.time >= ramp_end) {
    force_sum_ += r.force;
    target_sum_ += r.target;
    travel_sum_ += r.travel;
    coverage_sum_ += coverage;
    ++samples_;
    if (r.saturated) ++saturated_;
    if (r.travel >= servo->params().max_travel) ++wide_open_;
  }
}

void BackPressureWall::before_step(dem::System& sys) {
  servo->before_step(sys);
  if (++steps % check_interval != 0) return;
  const auto& p = sys.particles();
  // Past the gap: centre downstream of the tip and inside the root's radius (it went round the
  // root's rim into the space behind the tip). Highest index first: discharge() moves the last.
  const double r2 = root_radius * root_radius;
  for (std::size_t i = p.size(); i-- > 0;) {
    const auto& x = p.x[i];
    if (x.x() > tip_x && x.y() * x.y() + x.z() * x.z() < r2) {
      sys.discharge(i);
      ++released;
    }
  }
}

void BackPressureWall::set_pressure(double P, double t) {
  pressure = P;
  servo->set_target(P * area, t);
  reset_means(t);
}

void BackPressureWall::restart(double t) {
  auto st = servo->state();
  st.ramp_from = 0;
  st.ramp_start = t;
  servo->set_state(st);
  ramp_start_ = t;
}

void BackPressureWall::reset_means(double t) {
  ramp_start_ = t;
  force_sum_ = target_sum_ = travel_sum_ = coverage_sum_ = 0;
  samples_ = saturated_ = wide_open_ = 0;
}

void BackPressureWall::summarise(Summary& s) const {
  const auto& r = servo->last();
  const auto& sp = servo->params();
  const double n = static_cast<double>(samples_);
  Summary b;
  b.set("boundary", "wall");
  b.set("target_pressure_Pa", pressure);
  b.set("target_force_N", sp.target_force);
  b.set("area_m2", area);
  b.set("mean_force_N", samples_ ? force_sum_ / n : 0.0);
  b.set("mean_target_N", samples_ ? target_sum_ / n : 0.0);
  b.set("mean_force_over_target", samples_ && target_sum_ > 0 ? force_sum_ / target_sum_ : 0.0);
  b.set("mean_pressure_Pa", samples_ ? force_sum_ / n / area : 0.0);
  b.set("mean_pressure_bar", samples_ ? force_sum_ / n / area / 1e5 : 0.0);  // 1 bar = 1e5 Pa
  b.set("steps_averaged", samples_);
  b.set("saturated_fraction", samples_ ? static_cast<double>(saturated_) / n : 0.0);
  b.set("wide_open_fraction", samples_ ? static_cast<double>(wide_open_) / n : 0.0);
  b.set("mean_gap_m", samples_ ? travel_sum_ / n : 0.0);
  b.set("final_gap_m", r.travel);
  b.set("final_force_N", r.force);
  b.set("final_coverage", coverage);
  b.set("mean_coverage", samples_ ? coverage_sum_ / n : 0.0);
  b.set("max_gap_m", sp.max_travel);
  b.set("plate_x_m", tip_x + r.travel);
  b.set("released_pellets", released);
  b.set("largest_overlap_fraction", max_overlap);
  b.set("ramp_time_s", sp.ramp_time);
  b.set("about",
        "plate past the screw's tip holding P A through contacts (a relief valve: the gap between "
        "the root's end and the plate opens when the bed pushes harder); target = P A coverage, "
        "coverage = min(1, sum pi r^2 / (phi_hex A)) of the pellets touching it; means over the "
        "steps after the last ramp; released = pellets removed behind the tip (counted as discharged)");
  s.set("back_pressure", b);
}

void BackPressureWall::save(CheckpointMeta& m) const {
  const auto st = servo->state();
  m.reals["back_pressure.travel_m"] = st.travel;
  m.reals["back_pressure.integral_s"] = st.integral;
  m.reals["back_pressure.ramp_from_N"] = st.ramp_from;
  m.reals["back_pressure.ramp_start_s"] = st.ramp_start;
  m.reals["back_pressure.target_N"] = st.target;
  m.reals["back_pressure.pressure_Pa"] = pressure;
  m.reals["back_pressure.max_overlap"] = max_overlap;
  m.reals["back_pressure.means_start_s"] = ramp_start_;
  m.reals["back_pressure.force_sum_N"] = force_sum_;
  m.reals["back_pressure.target_sum_N"] = target_sum_;
  m.reals["back_pressure.travel_sum_m"] = travel_sum_;
  m.reals["back_pressure.coverage_sum"] = coverage_sum_;
  m.reals["back_pressure.coverage"] = coverage;
  m.integers["back_pressure.samples"] = static_cast<std::int64_t>(samples_);
  m.integers["back_pressure.saturated"] = static_cast<std::int64_t>(saturated_);
  m.integers["back_pressure.wide_open"] = static_cast<std::int64_t>(wide_open_);
  m.integers["back_pressure.steps"] = static_cast<std::int64_t>(steps);
  m.integers["back_pressure.released"] = static_cast<std::int64_t>(released);
}

void BackPressureWall::restore(const CheckpointMeta& m, dem::System& sys, bool resume) {
  const auto real = [&](const char* k) {
    const auto it = m.reals.find(k);
    if (it == m.reals.end())
      throw std::runtime_error(fmt::format("the checkpoint has no '{}' (a back-pressure wall's "
                                           "state); it was not written by this scene",
                                           k));
    return it->second;
  };
  const auto integer = [&](const char* k) {
    const auto it = m.integers.find(k);
    return it == m.integers.end() ? std::int64_t{0} : it->second;
  };
  dem::StressServoState st = servo->state();
  st.travel = std::clamp(real("back_pressure.travel_m"), servo->params().min_travel,
                         servo->params().max_travel);
  if (!resume) {  // a new run from a coupled run's state: the plate where it was, this case's target
    servo->set_state(st, &sys);
    return;
  }
  st.integral = real("back_pressure.integral_s");
  st.ramp_from = real("back_pressure.ramp_from_N");
  st.ramp_start = real("back_pressure.ramp_start_s");
  st.target = real("back_pressure.target_N");
  servo->set_state(st, &sys);
  pressure = real("back_pressure.pressure_Pa");
  max_overlap = real("back_pressure.max_overlap");
  ramp_start_ = real("back_pressure.means_start_s");
  force_sum_ = real("back_pressure.force_sum_N");
  target_sum_ = real("back_pressure.target_sum_N");
  travel_sum_ = real("back_pressure.travel_sum_m");
  coverage_sum_ = real("back_pressure.coverage_sum");
  coverage = real("back_pressure.coverage");
  samples_ = static_cast<std::uint64_t>(integer("back_pressure.samples"));
  saturated_ = static_cast<std::uint64_t>(integer("back_pressure.saturated"));
  wide_open_ = static_cast<std::uint64_t>(integer("back_pressure.wide_open"));
  steps = static_cast<std::uint64_t>(integer("back_pressure.steps"));
  released = static_cast<std::uint64_t>(integer("back_pressure.released"));
}

}  // namespace fz::coupling
