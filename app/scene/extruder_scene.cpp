// Case -> extruder walls, feed, speed, guard; and the per-step driver of the extruder scene.
#include "app/scene/extruder_scene.hpp"
#include "app/output/vtk_scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "app/scene/dem_scene.hpp"
#include "app/config/case_config.hpp"
#include "app/observe/measurements.hpp"
#include "app/version.hpp"
#include "app/output/checkpoint.hpp"
#include "app/scene/channel_fill_scene.hpp"

namespace fz::coupling {

double ScrewSpeed::at(double t) const {
  if (time.empty()) return 0;
  if (t <= time.front()) return rpm.front();
  if (t >= time.back()) return rpm.back();
  const auto hi = static_cast<std::size_t>(std::upper_bound(time.begin(), time.end(), t) -
                                           time.begin());
  const std::size_t lo = hi - 1;
  const double f = (t - time[lo]) / (time[hi] - time[lo]);
  return rpm[lo] + f * (rpm[hi] - rpm[lo]);
}

double screw_omega(double rpm) { return -2 * std::numbers::pi * rpm / 60; }

void refuse_extruder_parts_without_screw(const Case& c) {
  const CaseConfig k = read_config(c);
  const std::pair<const char*, bool> parts[] = {
      {"barrel", k.barrel.has_value()},   {"hopper", k.hopper.has_value()},
      {"feed", k.feed.has_value()},       {"discharge", k.discharge.has_value()},
      {"periodic", k.periodic.has_value()}, {"fill", k.fill.has_value()},
      {"kinematics", k.kinematics.has_value()}, {"prefill", k.prefill.has_value()}};
  for (const auto& [s, declared] : parts)
    if (declared)
      throw InputError({fmt::format(
          "{}: [{}] is part of the extruder scene and needs a [screw] section", c.where(s), s)});
}

namespace {
dem::Wall wall(std::string name, dem::WallShape shape, double mu) {
  dem::Wall w;
  w.name = std::move(name);
  w.shape = std::move(shape);
  w.mu = mu;
  return w;
}
}  // namespace

dem::HelicalFlightParams flight_params(const Case& c) {
  const CaseConfig k = read_config(c);
  const ScrewConfig& s = k.screw.value();
  const double L = s.lead;
  const bool periodic = k.periodic.has_value();
  const double len = periodic ? k.periodic->length : s.length.value();
  dem::HelicalFlightParams fp;
  fp.root_radius = k.root_radius();
  fp.barrel_radius = k.barrel_radius();
  fp.tip_clearance = s.tip_clearance;
  fp.lead = L;
  fp.thickness = s.flight_thickness;
  fp.thickness_kind = s.flight_thickness_kind;
  fp.starts = s.flights;
  fp.start_angle = s.start_angle;
  if (periodic) fp.start_angle -= 2 * std::numbers::pi;  // same helix, started one lead back
  // A periodic section's flights reach one lead beyond each end of the period (as the root).
  fp.x0 = periodic ? -L : 0.0;
  fp.x1 = periodic ? len + L : len;
  fp.distance = s.flight_distance;
  return fp;
}

void build_extruder(const Case& c, DemScene& scene) {
  dem::System& sys = scene.system;
  auto ex = std::make_shared<ExtruderScene>();
  const CaseConfig k = read_config(c);
  const ScrewConfig& screw = k.screw.value();
  const BarrelConfig& barrel_cfg = k.barrel.value();
  const ParticlesConfig& particles = k.particles.value();
  const double Rb = k.barrel_radius();
  const double Rr = k.root_radius();
  const double L = screw.lead;
  ex->barrel_radius = Rb;
  ex->root_radius = Rr;
  ex->lead = L;
  ex->periodic = k.periodic.has_value();
  const bool hopper = k.hopper.has_value();
  // Axial range of the screw; a periodic section's flights and root reach one lead beyond each
  // end of the period, so that no end cap lies inside it.
  const double len = ex->periodic ? k.periodic->length : screw.length.value();
  const double x0 = ex->periodic ? -L : 0.0, x1 = ex->periodic ? len + L : len;

  dem::BarrelParams bp;
  bp.radius = Rb;
  if (hopper) {
    bp.has_opening = true;
    bp.opening_x = k.hopper->position;
    bp.opening_length = k.hopper->length;
    bp.opening_width = k.hopper->width;
  }
  const dem::Wall barrel = wall("barrel", dem::Barrel(bp), barrel_cfg.friction);
  ex->guarded_walls.push_back(sys.add_wall(barrel));

  const double mu_screw = screw.friction;
  // With the back-pressure wall the root runs on past the flights for its land.
  const bool plate = !ex->periodic && k.back_pressure &&
                     k.back_pressure->boundary == BackPressureConfig::Boundary::wall;
  const double root_end = plate ? x1 + back_pressure_land(c) : x1;
  const dem::Wall root = wall("root", dem::ScrewRoot::constant(Rr, x0, root_end), mu_screw);
  const std::size_t iroot = sys.add_wall(root);
  const dem::Wall flights = wall("flights", dem::HelicalFlight(flight_params(c)), mu_screw);
  const std::size_t iflights = sys.add_wall(flights);
  ex->screw_walls = {iroot, iflights};
  ex->guarded_walls.push_back(iroot);
  ex->guarded_walls.push_back(iflights);

  if (hopper) {
    dem::HopperThroatParams hp;
    hp.barrel_radius = Rb;
    hp.x = k.hopper->position;
    hp.length = k.hopper->length;
    hp.width = k.hopper->width;
    hp.z_top = Rb + k.hopper->height;
    const dem::Wall throat = wall("hopper", dem::HopperThroat(hp), k.hopper->friction);
    ex->guarded_walls.push_back(sys.add_wall(throat));
  }
  if (!ex->periodic) {
    sys.add_wall(wall("drive_end_plate", dem::Plane{dem::Vec3::Zero(), dem::Vec3::UnitX()},
                      barrel_cfg.friction));
    const DischargeConfig& discharge = k.discharge.value();
    ex->open_discharge = discharge.type == DischargeConfig::Type::open;
    const dem::Plane end{dem::Vec3(len, 0, 0), -dem::Vec3::UnitX()};
    // The back-pressure wall closes the open end with its plate (and removes what passes it).
    if (ex->open_discharge) {
      if (!plate) sys.add_sink(end);
    } else
      sys.add_wall(wall("end_plate", end, discharge.plate_friction));
  }

  // Screw speed.
  const KinematicsConfig& kinematics = k.kinematics.value();
  if (kinematics.rpm) {
    ex->speed.time = {0.0};
    ex->speed.rpm = {*kinematics.rpm};
  } else {
    ex->speed.time = kinematics.rpm_time;
    ex->speed.rpm = kinematics.rpm_value;
  }
  ex->t_start = sys.time();
  ex->rpm_now = ex->speed.at(0);
  for (auto k : ex->screw_walls) sys.walls_mut()[k].motion.omega = screw_omega(ex->rpm_now);

  // Pellets: fed through the hopper, placed in the channel now, or both.
  const double d = particles.diameter, spread = particles.diameter_spread;
  const double rho = particles.density;
  const std::uint64_t seed = k.run.value().seed;
  if (hopper) {
    dem::HopperFeedParams f;
    const FeedConfig& feed = k.feed.value();
    f.mode = feed.mode;
    if (f.mode == dem::FeedMode::PerQuarterTurn) f.per_quarter_turn = feed.per_quarter_turn.value();
    if (f.mode == dem::FeedMode::MassRate) f.mass_rate = feed.mass_rate.value() / 3600;
    const double xh = k.hopper->position, hl = 0.5 * k.hopper->length;
    const double hw = 0.5 * k.hopper->width;
    const double top = Rb + (f.mode == dem::FeedMode::Level ? feed.level.value() : k.hopper->height);
    const double layer = feed.layer_height * d * (1 + spread);
    f.box = dem::BoxRegion{dem::Vec3(xh - hl, -hw, top - layer), dem::Vec3(xh + hl, hw, top)};
    f.total = particles.count.value();
    f.diameter = d;
    f.spread = spread;
    f.density = rho;
    f.velocity = feed.velocity;
    f.max_attempts = feed.max_attempts;
    f.clump = k.pellet.clump;  // [pellet]: rigid clumps
    ex->feed.emplace(f, seed);
    ex->feed_interval = feed.interval_steps;
    ex->mean_pellet_mass = ex->feed->mean_mass();
  }
  // The channel placed now: a screw without a hopper, or a fed section whose channel starts
  // full ([fill] with [hopper]: the lattice fills the annulus, the feed tops the throat up).
  // An [initial] file instead: build_dem_scene adds it.
  if ((!hopper && !k.initial) || (hopper && k.fill)) {
    dem::ChannelRegion ch;
    ch.x0 = 0;
    ch.x1 = len;
    ch.inner_radius = Rr;
    ch.outer_radius = Rb;
    ch.periodic = ex->periodic;
    ex->initial_fill = fill_screw_channel(c, sys, *ex, ch);
    ex->has_initial_fill = true;
    if (!hopper)
      ex->mean_pellet_mass = rho * std::numbers::pi / 6 * d * d * d * (1 + spread * spread);
  }

  // The back pressure at the open discharge: only a case that declares it pays for it (one force
  // field, a pass over the pellets per step).
  if (k.back_pressure && k.back_pressure->boundary == BackPressureConfig::Boundary::wall) {
    ex->back_pressure_wall = build_back_pressure_wall(c, sys);  // the last wall of the scene
  } else if (k.back_pressure) {
    try {
      ex->back_pressure =
          std::make_shared<dem::BackPressureZone>(k.back_pressure_params(), sys.time());
    } catch (const std::invalid_argument& e) {
      throw InputError({fmt::format("{}: [back_pressure]: {}", c.where("back_pressure"), e.what())});
    }
    sys.add_force_field(dem::as_force_field(ex->back_pressure));
  }

  ex->guard = dem::EscapeGuard(ex->guarded_walls, screw.escape_tolerance);
  ex->guard_interval = static_cast<std::uint64_t>(screw.guard_interval);

  ex->prefill = k.prefill.has_value();
  if (ex->prefill) {
    ex->settle_energy = k.prefill->settle_kinetic_energy * ex->mean_pellet_mass *
                        k.run.value().gravity.norm() * d;
    ex->min_settle_time = k.prefill->min_settle_time;
    ex->settle_interval = k.prefill->check_interval;
    ex->checkpoint_name = k.prefill->checkpoint;
  }
  scene.extruder = std::move(ex);
}

void ExtruderScene::advance(dem::System& sys, std::uint64_t n, Measurements* m) {
  const double dt = sys.settings().dt;
  for (std::uint64_t k = 0; k < n && !finished(); ++k) {
    // A batch goes in before a step, never after one: the state after every step is complete
    // (lists built), as a checkpoint needs.
    if (feed && !stopped && steps_run > 0 && steps_run % feed_interval == 0) {
      feed->feed(sys, turned, sys.time() - t_start);
      if (prefill && feed->done()) {
        stopped = true;  // the seed's pre-fill: the screw stops once every pellet is in
        stop_time = sys.time();
      }
    }
    // The speed at mid-step integrates the angle of a linear ramp exactly.
    rpm_now = stopped ? 0.0 : speed.at(sys.time() + 0.5 * dt - t_start);
    const double omega = screw_omega(rpm_now);
    for (auto w : screw_walls) sys.walls_mut()[w].motion.omega = omega;
    const double turn = std::abs(omega) * dt;  // exactly what `turned` gains below
    if (back_pressure_wall) back_pressure_wall->before_step(sys);
    if (m) m->before_step(sys, turn);
    sys.step();
    ++steps_run;
    double tq = 0;
    for (auto w : screw_walls) tq += sys.walls()[w].reaction_torque.x();
    torque_now = tq;
    torque_sum += tq * dt;
    power_sum += -tq * omega * dt;  // what the drive supplies: the pellets' torque opposes it
    if (omega != 0) rotating_time += dt;
    turned += turn;
    if (back_pressure_wall) back_pressure_wall->after_step(sys);
    if (m) m->after_step(sys, this, turn);

    if (steps_run % guard_interval == 0) guard.check(sys);
    if (prefill && stopped && steps_run % settle_interval == 0 &&
        sys.time() - stop_time >= min_settle_time) {
      const auto np = sys.particles().size();
      if (np > 0 && sys.kinetic_energy() / static_cast<double>(np) < settle_energy) {
        settled = true;
        settled_time = sys.time();
        guard.check(sys);
      }
    }
  }
}

void ExtruderScene::restart_back_pressure(double t) {
  if (back_pressure) *back_pressure = dem::BackPressureZone(back_pressure->params(), t);
  if (back_pressure_wall) back_pressure_wall->restart(t);
}

void ExtruderScene::set_back_pressure(double P, double t) {
  if (back_pressure) back_pressure->set_pressure(P, t);
  if (back_pressure_wall) back_pressure_wall->set_pressure(P, t);
}

std::string ExtruderScene::progress() const {
  std::string s = fmt::format("rpm {:6.1f}  turns {:6.2f}", rpm_now, turned / (2 * std::numbers::pi));
  if (feed) s += fmt::format("  fed {:>6}", feed->inserted());
  if (back_pressure)
    s += fmt::format("  P {:.4g} Pa on {}", back_pressure->last().pressure,
                     back_pressure->last().pellets);
  if (back_pressure_wall) {
    const auto& r = back_pressure_wall->servo->last();
    s += fmt::format("  plate {:.4g}/{:.4g} N gap {:.2f} mm", r.force, r.target, 1e3 * r.travel);
  }
  if (guard.count()) s += fmt::format("  ESCAPED {}", guard.count());
  if (prefill && stopped) s += settled ? "  settled" : "  settling";
  return s;
}

void ExtruderScene::summarise(const dem::System& sys, Summary& s) const {
  const double elapsed = sys.time() - t_start;
  s.set("escaped_through_walls", static_cast<std::uint64_t>(guard.count()));
  s.set("escape_checks", guard.checks() + escape_checks_before);
  if (!guard.first_escapes().empty()) {
    const auto& e = guard.first_escapes().front();
    Summary f;
    f.set("wall", e.wall);
    f.set("particle_id", e.id);
    f.set("time_s", e.time);
    f.set("step", e.step);
    f.set("x_m", e.x.x());
    f.set("y_m", e.x.y());
    f.set("z_m", e.x.z());
    f.set("depth_m", e.depth);
    s.set("first_escape", f);
  }
  if (has_initial_fill) s.set("initial_fill", initial_fill);
  s.set("screw_speed_rpm", rpm_now);
  s.set("screw_turns", turned / (2 * std::numbers::pi));
  Summary tq;
  tq.set("final_Nm", torque_now);
  tq.set("mean_Nm", elapsed > 0 ? torque_sum / elapsed : 0.0);
  tq.set("drive_power_mean_W", elapsed > 0 ? power_sum / elapsed : 0.0);
  tq.set("about", "x component of the pellets' moment on the root and flights (the drive "
                  "supplies the opposite)");
  s.set("screw_torque", tq);
  // Throughput: pellets discharged (open end) or net period crossings in this run, times the
  // mean mass (a run --from a checkpoint counts only its own).
  double out = 0;
  if (open_discharge)
    out = static_cast<double>(sys.ledger().discharged) - static_cast<double>(discharged_at_start);
  if (periodic)
    out = static_cast<double>(sys.ledger().period_crossings) - static_cast<double>(crossings_at_start);
  if (open_discharge || periodic)
    s.set("throughput_kg_per_h", elapsed > 0 ? out * mean_pellet_mass / elapsed * 3600 : 0.0);
  if (back_pressure_wall) back_pressure_wall->summarise(s);
  if (back_pressure) {
    const auto& bp = back_pressure->params();
    const auto& last = back_pressure->last();
    Summary b;
    b.set("boundary", "zone");
    b.set("target_pressure_Pa", bp.pressure);
    b.set("applied_pressure_Pa", last.pressure);
    b.set("pellets_in_zone", last.pellets);
    b.set("applied_force_N", last.applied_force);
    b.set("coverage", last.coverage);
    b.set("at_time_s", last.time);
    b.set("zone_start_m", bp.x_end - bp.zone_length);
    b.set("zone_end_m", bp.x_end);
    b.set("area_m2", bp.area);
    b.set("ramp_time_s", bp.ramp_time);
    b.set("about", "the zone's last step: P(t) applied, pellets whose centres lie in the zone, "
                   "the sum of the axial forces on them (-P A coverage; coverage = min(1, sum pi r^2 / "
                   "(phi_hex A)) of the pellets in the zone)");
    s.set("back_pressure", b);
  }
  if (feed) {
    Summary f;
    f.set("inserted", feed->inserted());
    f.set("backlog", feed->backlog());
    f.set("done", feed->done());
    s.set("feed", f);
  }
  if (prefill) {
    Summary p;
    p.set("settled", settled);
    p.set("screw_stopped_at_s", stopped ? stop_time : -1.0);
    p.set("settled_at_s", settled ? settled_time : -1.0);
    const auto np = sys.particles().size();
    p.set("kinetic_energy_per_pellet_J",
          np ? sys.kinetic_energy() / static_cast<double>(np) : 0.0);
    p.set("threshold_J", settle_energy);
    p.set("checkpoint", checkpoint_name);
    s.set("prefill", p);
  }
}

std::string ExtruderScene::escape_report() const {
  if (guard.count() == 0) return {};
  std::string out = fmt::format("{} pellet(s) escaped through the walls; the first:", guard.count());
  for (const auto& e : guard.first_escapes())
    out += fmt::format("\n  pellet {} inside '{}' by {:.3g} m at t = {:.6g} s (step {}), "
                       "x = [{:.6g}, {:.6g}, {:.6g}] m",
                       e.id, e.wall, e.depth, e.time, e.step, e.x.x(), e.x.y(), e.x.z());
  return out;
}

void ExtruderScene::finish(const Case& c, const dem::System& sys, const std::string& law,
                           Summary& s, const std::filesystem::path& folder) const {
  summarise(sys, s);
  // The screw at its final angle and the pellets, for ParaView (open both files together).
  write_vtk_scene(folder, sys);
  s.set("paraview", "walls.vtk pellets.vtk");
  if (!prefill || !settled) return;
  CheckpointMeta meta;
  meta.feedzone_version = fz::version;
  meta.case_path = c.file().string();
  meta.case_hash = c.hash();
  meta.case_text = c.resolved_toml();
  meta.law = law;
  if (feed) {
    meta.rng_state = feed->rng().state();
    meta.rng_in_use = true;
    meta.integers["feed_inserted"] = static_cast<std::int64_t>(feed->inserted());
  }
  meta.reals["screw_turned_rad"] = turned;
  meta.reals["screw_stopped_at_s"] = stop_time;
  meta.strings["written_by"] = "prefill";
  write_checkpoint(folder / checkpoint_name, sys.save_state(), meta);
  s.set("prefill_checkpoint", checkpoint_name);
}

int ExtruderScene::exit_code() const {
  int rc = 0;
  if (guard.count() > 0) {
    fmt::print(stderr, "feedzone: {}\n", escape_report());
    rc = 1;
  }
  if (prefill && !settled) {
    fmt::print(stderr,
               "feedzone: the pre-fill did not settle within run.duration ({}); raise "
               "run.duration or prefill.settle_kinetic_energy\n",
               stopped ? "the screw had stopped" : "the feed had not finished");
    rc = 1;
  }
  return rc;
}

namespace {

// The driver's real-valued state under its checkpoint names (unit in the name).
constexpr std::pair<const char*, double ExtruderScene::*> kSavedReals[] = {
    {"extruder.t_start_s", &ExtruderScene::t_start},
    {"extruder.turned_rad", &ExtruderScene::turned},
    {"extruder.rpm_now", &ExtruderScene::rpm_now},
    {"extruder.stop_time_s", &ExtruderScene::stop_time},
    {"extruder.settled_time_s", &ExtruderScene::settled_time},
    {"extruder.torque_sum_Nms", &ExtruderScene::torque_sum},
    {"extruder.power_sum_J", &ExtruderScene::power_sum},
    {"extruder.rotating_time_s", &ExtruderScene::rotating_time},
    {"extruder.torque_now_Nm", &ExtruderScene::torque_now},
};

}  // namespace

void ExtruderScene::save(CheckpointMeta& m) const {
  for (const auto& [name, member] : kSavedReals) m.reals[name] = this->*member;
  m.integers["extruder.stopped"] = stopped ? 1 : 0;
  m.integers["extruder.settled"] = settled ? 1 : 0;
  m.integers["extruder.steps_run"] = static_cast<std::int64_t>(steps_run);
  m.integers["extruder.escaped"] = static_cast<std::int64_t>(guard.count());
  m.integers["extruder.escape_checks"] = static_cast<std::int64_t>(guard.checks() + escape_checks_before);
  m.integers["extruder.discharged_at_start"] = static_cast<std::int64_t>(discharged_at_start);
  m.integers["extruder.crossings_at_start"] = crossings_at_start;
  if (back_pressure_wall) back_pressure_wall->save(m);
  if (feed) {
    m.rng_state = feed->rng().state();
    m.rng_in_use = true;
    m.integers["extruder.feed_inserted"] = static_cast<std::int64_t>(feed->inserted());
  }
}

void ExtruderScene::restore(const CheckpointMeta& m, const std::filesystem::path& file) {
  const auto missing = [&](const char* k) {
    return InputError({fmt::format(
        "{}: the checkpoint has no /driver attribute {}: it was not written by `feedzone run`, "
        "so it cannot be resumed (start a run from it with `feedzone run CASE --from FILE`)",
        file.string(), k)});
  };
  const auto integer = [&](const char* k) {
    const auto it = m.integers.find(k);
    if (it == m.integers.end()) throw missing(k);
    return it->second;
  };
  // Kept since format 2 was written by later versions; absent ones count from zero.
  const auto optional = [&](const char* k) {
    const auto it = m.integers.find(k);
    return it == m.integers.end() ? std::int64_t{0} : it->second;
  };
  if (integer("extruder.escaped") > 0)
    throw InputError({fmt::format(
        "{}: {} pellet(s) had escaped through the walls before this checkpoint; the run failed "
        "and is not resumed (start a new one from it with --from if that is wanted)",
        file.string(), integer("extruder.escaped"))});
  for (const auto& [name, member] : kSavedReals) {
    const auto it = m.reals.find(name);
    if (it == m.reals.end()) throw missing(name);
    this->*member = it->second;
  }
  stopped = integer("extruder.stopped") != 0;
  settled = integer("extruder.settled") != 0;
  steps_run = static_cast<std::uint64_t>(integer("extruder.steps_run"));
  escape_checks_before = static_cast<std::uint64_t>(optional("extruder.escape_checks"));
  discharged_at_start = static_cast<std::uint64_t>(optional("extruder.discharged_at_start"));
  crossings_at_start = optional("extruder.crossings_at_start");
  if (feed) {
    if (!m.rng_in_use)
      throw InputError({fmt::format("{}: the case feeds pellets but the checkpoint has no feed "
                                    "generator state",
                                    file.string())});
    feed->rng().set_state(m.rng_state);
    feed->set_inserted(static_cast<std::uint64_t>(integer("extruder.feed_inserted")));
  }
}

}  // namespace fz::coupling
