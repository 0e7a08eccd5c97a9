// `feedzone run`: builds the case's DEM scene (all input errors surface here, before anything is
// written), runs it for the declared duration with progress lines, and writes summary.json into
// the staging folder, which becomes the output folder only when the run succeeded. A case with
// [coupling] then does the whole feed section (docs/coupling.md §5): the transition detector on
// the DEM's transition windows, the hand-off to the plug model, and in two-way mode further DEM
// runs of the same System at the plug's back pressure until the iteration settles.
#include "coupling/run_case.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/core.h>
#include <omp.h>
#include <unistd.h>

#include "coupling/checkpointing.hpp"
#include "coupling/dem_scene.hpp"
#include "coupling/extruder_scene.hpp"
#include "coupling/feed_section.hpp"
#include "coupling/measurements.hpp"
#include "coupling/plot_command.hpp"
#include "coupling/output/checkpoint.hpp"
#include "coupling/output/output_dir.hpp"
#include "coupling/output/summary.hpp"
#include "coupling/plug_command.hpp"
#include "coupling/version.hpp"
#include "plug/errors.hpp"

namespace fz::coupling {

namespace {

// A run that produced a non-finite position or velocity cannot continue; say where and when.
void check_finite(const dem::System& sys) {
  const auto& p = sys.particles();
  for (std::size_t k = 0; k < p.size(); ++k)
    if (!p.x[k].allFinite() || !p.v[k].allFinite())
      throw std::runtime_error(fmt::format(
          "particle {} has a non-finite state at t = {:.6g} s (step {}): the time step is too "
          "large for the contacts reached, lower run.dt or run.dt_fraction",
          p.id[k], sys.time(), sys.steps()));
}

// Progress on stderr: simulated time, percent done, particle-steps/s, ETA, pellets in the domain
// and the latest output rate; on a terminal one line rewritten in place, otherwise plain lines.
class Progress {
 public:
  Progress(const RunSpan& span, const dem::System& sys)
      : span_(span), tty_(::isatty(::fileno(stderr)) != 0), t0_(std::chrono::steady_clock::now()),
        steps0_(sys.steps()), psteps0_(sys.stats().particle_steps) {}
  void line(const dem::System& sys, double ke, const DemScene& scene) {
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    started_ = true;
    const double total = static_cast<double>(span_.end_step - span_.start_step);
    const double done = static_cast<double>(sys.steps() - span_.start_step);
    const double rate = wall > 0 ? static_cast<double>(sys.stats().particle_steps - psteps0_) / wall : 0;
    const double steps_rate = wall > 0 ? static_cast<double>(sys.steps() - steps0_) / wall : 0;
    const double eta = steps_rate > 0 ? (total - done) / steps_rate : 0;
    std::string flow;
    if (scene.measurements) {
      const double q = scene.measurements->last_mass_flow_kg_per_h();
      if (std::isfinite(q)) flow = fmt::format("  output {:.3g} kg/h", q);
    }
    const std::string text = fmt::format(
        "t = {:.4f} s  {:5.1f} %  {:.3g} particle-steps/s  ETA {}  pellets {}  KE {:.3e} J{}{}",
        sys.time(), total > 0 ? 100 * done / total : 100.0, rate, clock(eta),
        sys.particles().size(), ke, flow,
        scene.extruder ? "  " + scene.extruder->progress() : std::string());
    if (tty_)
      fmt::print(stderr, "\r{}\x1b[K", text);
    else
      fmt::print(stderr, "  {}\n", text);
    std::fflush(stderr);
  }
  ~Progress() {
    if (tty_ && started_) fmt::print(stderr, "\n");
  }

 private:
  static std::string clock(double s) {
    const auto t = static_cast<long>(std::llround(s));
    return fmt::format("{}:{:02}:{:02}", t / 3600, t / 60 % 60, t % 60);
  }
  RunSpan span_;
  bool tty_;
  std::chrono::steady_clock::time_point t0_;
  bool started_ = false;
  std::uint64_t steps0_ = 0, psteps0_ = 0;
};

Summary ledger(const dem::System& sys) {
  Summary l;
  l.set("inserted", sys.ledger().inserted);
  l.set("in_domain", sys.particles().size());
  l.set("discharged", sys.ledger().discharged);
  if (sys.settings().period > 0) l.set("period_crossings", sys.ledger().period_crossings);
  return l;
}


// ---- The whole feed section ([coupling]) ----

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The coupling's set-up, checked before the DEM runs so that a bad criterion or plug input is an
// InputError with nothing written.
struct CouplingSetup {
  TransitionCriteria criteria;
  FeedSectionSettings settings;
  ChannelScale scale;
  double dem_end = 0;     // screw.length [m]: the DEM's downstream boundary
  double pellet_density = 0;
  double revolutions = 0;  // of one further DEM run in two-way mode: windows x window_revolutions
};

CouplingSetup coupling_setup(const Case& c) {
  CouplingSetup k;
  k.criteria = transition_criteria(c);
  k.settings = feed_section_settings(c);
  try {
    k.criteria.validate();
    k.settings.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError({fmt::format("{}: [coupling]: {}", c.where("coupling"), e.what())});
  }
  k.scale = ChannelScale{c.real("barrel.diameter"), c.real("screw.lead"), 0.0};
  k.dem_end = c.real("screw.length");
  k.pellet_density = c.real("particles.density");
  k.revolutions = static_cast<double>(c.integer("coupling.windows")) *
                  c.real("coupling.window_revolutions");
  // Where to hand over when no plug forms inside the DEM: the zone's upstream face, where the
  // bed carries the back pressure by construction. Without a zone there is no such place: the
  // run reports "none inside the DEM domain" and solves no plug section.
  if (c.declared("back_pressure")) {
    const auto bp = back_pressure_params(c);
    k.settings.fallback_interface_position = bp.x_end - bp.zone_length;
  }
  plug_case_from(c, 0.0);  // the [plug*] inputs' own limits, as an InputError now
  return k;
}

// What the run records of one DEM run besides the driver's IterationRecord.
struct DemRecord {
  double back_pressure = 0;     // the zone's target pressure of this run [Pa] (0: no zone)
  DemOutcome outcome;
  Measurements::BinValues bin;  // the interface bin (window means)
  double interface_x = kNaN;    // [m]: the transition, the fallback, or NaN (none)
  std::string source;           // "transition", "fallback" or "none"
  std::size_t windows = 0;
  double t_first = kNaN, t_last = kNaN;  // span of the windows [s]
  double revolutions = 0;                 // screw turns of this DEM run
  double simulated_s = 0, wall_s = 0;
};

// The DEM's outcome from the observers' transition windows.
DemRecord dem_outcome(const CouplingSetup& k, const Measurements& m, const Case& c) {
  const auto profiles = m.axial_profiles();
  if (profiles.empty())
    throw InputError({fmt::format(
        "{}: the run has no complete transition window: a window is coupling.window_revolutions "
        "= {} turns ({} observations), inside the averaging window after "
        "output.average_start_fraction = {} of run.duration; lengthen run.duration or shorten "
        "the windows",
        c.where("run.duration"), c.real("coupling.window_revolutions"),
        m.observations_per_window(), c.real("output.average_start_fraction"))});
  DemRecord r;
  r.windows = profiles.size();
  r.t_first = m.windows_time_first();
  r.t_last = m.windows_time_last();
  r.outcome.transition = detect_transition(profiles, k.criteria, k.scale);
  if (r.outcome.transition.found) {
    r.interface_x = r.outcome.transition.x;
    r.source = "transition";
  } else if (k.settings.fallback_interface_position) {
    r.interface_x = *k.settings.fallback_interface_position;
    r.source = "fallback";
  } else {
    r.source = "none";
  }
  r.bin = m.window_mean_at(std::isfinite(r.interface_x) ? r.interface_x : k.dem_end);
  r.outcome.mass_flow = m.windows_mass_flow();
  r.outcome.bulk_density = r.bin.packing * k.pellet_density;
  r.outcome.interface_stress = r.bin.axial_stress;
  return r;
}

Summary transition_summary(const TransitionResult& t) {
  Summary s;
  s.set("found", t.found);
  s.set("describe", t.describe());
  s.set("x_m", t.found ? t.x : kNaN);
  s.set("x_LD", t.found ? t.x_over_d : kNaN);
  s.set("turns", t.found ? t.turns : kNaN);
  s.set("uncertainty_m", t.found ? t.uncertainty_x : kNaN);
  s.set("uncertainty_LD", t.found ? t.uncertainty_x_over_d : kNaN);
  s.set("half_bin_m", t.half_bin);
  s.set("window_spread_m", t.window_spread);
  s.set("windows", t.windows);
  s.set("windows_found", t.windows_found);
  Summary w;
  for (std::size_t k = 0; k < t.window_x.size(); ++k)
    w.set(std::to_string(k), t.window_x[k] ? *t.window_x[k] : kNaN);
  s.set("window_x_m", w);
  s.set("sustain_length_m", t.sustain_length);
  s.set("max_packing", t.max_packing);
  s.set("max_packing_x_m", t.max_packing_x);
  s.set("max_coordination", t.max_coordination);
  s.set("max_coordination_x_m", t.max_coordination_x);
  return s;
}

Summary open_discharge_summary(const fz::plug::OpenDischarge& o, double bulk_density) {
  Summary s;
  s.set("mass_flow_kg_per_h", o.mass_flow * 3600);
  s.set("specific_output_kg_per_h_per_rpm", o.specific_output);
  s.set("conveying_angle_deg", o.conveying_angle * 180 / std::numbers::pi);
  s.set("bulk_density_kg_per_m3", bulk_density);
  return s;
}

// results.h5 tables of the coupling: the plug's pressure profile, the transition, the history.
std::vector<Table> coupling_tables(const TransitionResult& t, const std::optional<HandoffResult>& h,
                                   const std::vector<IterationRecord>& history) {
  std::vector<Table> out;
  Table tr;
  tr.group = "coupling/transition";
  std::vector<double> wx;
  for (const auto& v : t.window_x) wx.push_back(v ? *v : kNaN);
  tr.columns.push_back(Column::real("window_x_m", "m",
                                    "transition per window (NaN: none in that window)", wx));
  tr.reals["found"] = t.found ? 1.0 : 0.0;
  tr.reals["x_m"] = t.found ? t.x : kNaN;
  tr.reals["x_LD"] = t.found ? t.x_over_d : kNaN;
  tr.reals["turns"] = t.found ? t.turns : kNaN;
  tr.reals["uncertainty_m"] = t.found ? t.uncertainty_x : kNaN;
  tr.reals["uncertainty_LD"] = t.found ? t.uncertainty_x_over_d : kNaN;
  tr.reals["sustain_length_m"] = t.sustain_length;
  tr.reals["max_packing"] = t.max_packing;
  tr.reals["max_packing_x_m"] = t.max_packing_x;
  tr.reals["max_coordination"] = t.max_coordination;
  tr.reals["max_coordination_x_m"] = t.max_coordination_x;
  tr.text["describe"] = t.describe();
  out.push_back(std::move(tr));

  if (h) {
    Table p;
    p.group = "plug/profile";
    std::vector<double> x, l, P, rho, theta, v, depth, torque;
    for (const auto& q : h->solution.profile) {
      x.push_back(h->section_start + q.position);
      l.push_back(q.position);
      P.push_back(q.pressure);
      rho.push_back(q.bulk_density);
      theta.push_back(q.conveying_angle * 180 / std::numbers::pi);
      v.push_back(q.axial_velocity);
      depth.push_back(q.depth);
      torque.push_back(q.screw_torque);
    }
    p.columns.push_back(Column::real("position_m", "m", "axial position from the drive end", x));
    p.columns.push_back(Column::real("l_m", "m", "distance from the interface (the plug's l)", l));
    p.columns.push_back(Column::real("pressure_Pa", "Pa", "plug pressure", P));
    p.columns.push_back(Column::real("bulk_density_kg_per_m3", "kg/m^3", "plug bulk density", rho));
    p.columns.push_back(Column::real("conveying_angle_deg", "deg", "solids conveying angle", theta));
    p.columns.push_back(Column::real("axial_velocity_m_s", "m/s", "plug axial velocity", v));
    p.columns.push_back(Column::real("channel_depth_m", "m", "channel depth", depth));
    p.columns.push_back(Column::real("screw_torque_Nm", "N m", "torque on the screw over [0, l]", torque));
    p.reals["section_start_m"] = h->section_start;
    p.reals["section_end_m"] = h->section_end;
    p.reals["mass_flow_kg_per_s"] = h->solution.mass_flow;
    p.reals["pressure_in_Pa"] = h->solution.pressure_in;
    p.reals["pressure_out_Pa"] = h->solution.pressure_out;
    p.text["about"] = "the plug model from the interface to coupling.solids_conveying_length "
                      "with the DEM's mass flow (docs/coupling.md §3)";
    out.push_back(std::move(p));
  }

  Table it;
  it.group = "coupling/iterations";
  std::vector<double> k, P, G, sig, xi, found, Pp, rp, rg;
  for (const auto& r : history) {
    k.push_back(r.iteration);
    P.push_back(r.back_pressure);
    G.push_back(r.mass_flow);
    sig.push_back(r.interface_stress);
    xi.push_back(r.interface_position);
    found.push_back(r.transition_found ? 1.0 : 0.0);
    Pp.push_back(r.plug_pressure);
    rp.push_back(r.pressure_residual);
    rg.push_back(r.mass_flow_residual);
  }
  it.columns.push_back(Column::real("iteration", "1", "DEM run, from 0", k));
  it.columns.push_back(Column::real("back_pressure_Pa", "Pa", "back pressure applied", P));
  it.columns.push_back(Column::real("mass_flow_kg_per_s", "kg/s", "DEM mass flow", G));
  it.columns.push_back(Column::real("interface_stress_Pa", "Pa", "-sigma_xx at the interface", sig));
  it.columns.push_back(Column::real("interface_position_m", "m", "interface x", xi));
  it.columns.push_back(Column::real("transition_found", "1", "1: a transition, 0: fallback", found));
  it.columns.push_back(Column::real("plug_pressure_Pa", "Pa", "plug pressure at the DEM's end", Pp));
  it.columns.push_back(Column::real("pressure_residual", "1", "relative", rp));
  it.columns.push_back(Column::real("mass_flow_residual", "1", "relative (inf at 0)", rg));
  out.push_back(std::move(it));
  return out;
}

// The coupling's summary keys and tables; the history and the last DEM run whatever the outcome.
void report_coupling(const Case& c, const CouplingSetup& k, const std::vector<DemRecord>& runs,
                     const std::vector<IterationRecord>& history,
                     const std::optional<HandoffResult>& plug, bool converged,
                     const std::string& error, Summary& s) {
  if (runs.empty()) {  // the first DEM run could not be read (e.g. no complete window)
    for (const char* key : {"transition_location_LD", "transition_uncertainty_LD",
                            "pressure_at_transition_Pa", "pressure_end_Pa"})
      s.set(key, kNaN);
    s.set("coupling_iterations", 0);
    Summary o;
    o.set("converged", false);
    o.set("error", error);
    s.set("coupling", o);
    return;
  }
  const DemRecord& last = runs.back();
  const TransitionResult& t = last.outcome.transition;
  const bool two_way = k.settings.mode == FeedSectionSettings::Mode::two_way;
  // The observers' mean over the whole averaging window stays beside the value handed over.
  if (s.contains("mass_flow_kg_per_h") && s.json()["mass_flow_kg_per_h"].is_number())
    s.set("mass_flow_averaging_window_kg_per_h", s.json()["mass_flow_kg_per_h"].get<double>());
  s.set("mass_flow_kg_per_h", last.outcome.mass_flow * 3600);
  s.set("transition_location_LD", t.found ? t.x_over_d : kNaN);
  s.set("transition_uncertainty_LD", t.found ? t.uncertainty_x_over_d : kNaN);
  s.set("pressure_at_transition_Pa", plug ? plug->interface.stress : kNaN);
  s.set("pressure_end_Pa", plug ? plug->pressure_out() : kNaN);
  s.set("coupling_iterations", static_cast<std::int64_t>(history.size()));

  Summary o;
  o.set("mode", two_way ? "two_way" : "one_way");
  o.set("converged", converged);
  if (!error.empty()) o.set("error", error);
  o.set("transition", transition_summary(t));
  Summary iface;
  // The hand-off's own JSON form (interface_from_json reads it back exactly).
  const nlohmann::ordered_json ij =
      plug ? to_json(plug->interface)
           : to_json(InterfaceState{last.outcome.mass_flow, last.outcome.bulk_density,
                                    last.outcome.interface_stress, last.interface_x});
  for (const auto& [key, v] : ij.items()) iface.set(key, v.get<double>());
  iface.set("source", last.source);
  iface.set("packing", last.bin.packing);
  iface.set("coordination", last.bin.coordination);
  iface.set("bin_x_m", last.bin.x_centre);
  iface.set("about", "what the DEM hands over (SI; the plug reads exactly these): mass flow "
                     "through the flow section over the windows, packing x particles.density "
                     "and -sigma_xx of the window-mean bin nearest the interface");
  o.set("interface", iface);
  if (plug) {
    Summary p;
    p.set("section_start_m", plug->section_start);
    p.set("section_end_m", plug->section_end);
    p.set("pressure_in_Pa", plug->solution.pressure_in);
    p.set("pressure_out_Pa", plug->solution.pressure_out);
    p.set("conveying_angle_in_deg", plug->solution.conveying_angle_in * 180 / std::numbers::pi);
    p.set("screw_torque_Nm", plug->solution.screw_torque);
    p.set("warnings", static_cast<std::int64_t>(plug->solution.warnings.size()));
    if (!plug->solution.warnings.empty()) p.set("first_warning", plug->solution.warnings.front());
    o.set("plug", p);
  }
  // DEM against plug theory: the plug model's own open-discharge output for the same extruder,
  // with the case's [plug_bulk_density] law and, after a hand-off, at the DEM's bulk density.
  Summary od;
  double g0 = kNaN;
  try {
    const auto in = plug_case_from(c, 0.0).input;
    const auto o0 = fz::plug::open_discharge(in);
    od.set("case_bulk_density", open_discharge_summary(o0, in.bulk_density.at(in.pressure_in)));
    g0 = o0.mass_flow;
  } catch (const std::exception& e) {
    od.set("case_bulk_density", std::string("none: ") + e.what());
  }
  if (plug && plug->open_discharge) {
    od.set("dem_bulk_density", open_discharge_summary(*plug->open_discharge,
                                                      plug->interface.bulk_density));
    g0 = plug->open_discharge->mass_flow;
  }
  od.set("dem_mass_flow_kg_per_h", last.outcome.mass_flow * 3600);
  od.set("dem_over_plug", std::isfinite(g0) && g0 > 0 ? last.outcome.mass_flow / g0 : kNaN);
  o.set("plug_open_discharge", od);

  Summary h;
  for (std::size_t i = 0; i < history.size(); ++i) {
    const auto& r = history[i];
    Summary e;
    e.set("back_pressure_Pa", r.back_pressure);
    e.set("mass_flow_kg_per_h", r.mass_flow * 3600);
    e.set("interface_stress_Pa", r.interface_stress);
    e.set("interface_position_m", r.interface_position);
    e.set("transition_found", r.transition_found);
    if (i < runs.size()) {
      e.set("transition_LD", runs[i].outcome.transition.found
                                 ? runs[i].outcome.transition.x_over_d
                                 : kNaN);
      e.set("windows", runs[i].windows);
      e.set("revolutions", runs[i].revolutions);
      e.set("simulated_s", runs[i].simulated_s);
      e.set("wall_s", runs[i].wall_s);
    }
    e.set("plug_pressure_Pa", r.plug_pressure);
    e.set("pressure_residual", r.pressure_residual);
    e.set("mass_flow_residual", r.mass_flow_residual);
    h.set(std::to_string(i), e);
  }
  o.set("history", h);
  Summary cost;
  double wall = 0, sim = 0;
  for (std::size_t i = 1; i < runs.size(); ++i) {
    wall += runs[i].wall_s;
    sim += runs[i].simulated_s;
  }
  cost.set("further_dem_runs", runs.size() - 1);
  cost.set("revolutions_each", k.revolutions);
  cost.set("simulated_s", sim);
  cost.set("wall_s", wall);
  o.set("iteration_cost", cost);
  s.set("coupling", o);
}

}  // namespace

int run_case(const Case& c, const RunOptions& opt) {
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();

  DemScene scene = build_dem_scene(c);  // InputError here: nothing written yet
  dem::System& sys = scene.system;
  const bool coupled = c.declared("coupling");
  std::optional<CouplingSetup> coupling;
  if (coupled) coupling = coupling_setup(c);  // InputError here too
  const double duration = c.real("run.duration");
  // --from / --resume: the saved state replaces the scene's (InputError here when it does not fit).
  const RunSpan span = start_run(
      c, opt, scene, static_cast<std::uint64_t>(std::ceil(duration / scene.time_step.dt - 1e-9)));
  const std::uint64_t steps = span.end_step;
  double interval = c.real("run.progress_interval");
  if (interval == 0) interval = duration / 20;
  const auto steps_per_line = std::max<std::uint64_t>(1, std::llround(interval / scene.time_step.dt));

  // The observers, over the whole span of the run (a resumed run takes back what they had).
  const double dt = scene.time_step.dt;
  const double t_begin = sys.time() - static_cast<double>(sys.steps() - span.start_step) * dt;
  const double t_end = t_begin + static_cast<double>(span.end_step - span.start_step) * dt;
  // The back pressure ramps from the run's start (also after --from and --resume).
  if (scene.extruder) scene.extruder->restart_back_pressure(t_begin);
  scene.measurements = std::make_shared<Measurements>(c, sys, scene.extruder.get(), t_begin, t_end);
  if (span.resumed) scene.measurements->restore(span.resumed_meta, opt.resume_file);

  OutputDir out = opt.resume_file.empty() ? OutputDir(opt.out_dir, opt.force)
                                           : OutputDir(opt.out_dir, opt.force, OutputDir::Resume{});
  if (!c.flag("output.summary_only"))
    scene.measurements->set_folder(out.staging(), span.resumed ? sys.steps() : 0);
  Checkpointer checkpoints(c, opt, scene, span, out.path("checkpoint.h5"), out.dir());
  try {
    fmt::print("feedzone {}: {} particles, law {}, dt {:.4g} s ({}; stable limit {:.4g} s), {} "
               "steps, {} thread(s)\n",
               fz::version, sys.particles().size(), scene.law, scene.time_step.dt,
               scene.time_step.automatic ? "automatic" : "from the case",
               scene.time_step.stable_limit, steps, threads);
    const auto t0 = std::chrono::steady_clock::now();
    if (!span.restored.empty())
      fmt::print("  from {}: t = {:.6g} s, step {}\n", span.restored.string(), sys.time(),
                 sys.steps());
    double ke_max = span.ke_max;
    const std::uint64_t particle_steps_before = sys.stats().particle_steps;
    // Steps the system to `end` with progress lines every steps_per_line from `from`; periodic
    // checkpoints only in the case's own run (a two-way iteration's further DEM runs write none:
    // a stop there resumes from the last one of the first run and repeats the iterations).
    auto run_to = [&](std::uint64_t from, std::uint64_t end, bool periodic) {
      RunSpan part = span;
      part.start_step = from;
      part.end_step = end;
      Progress progress(part, sys);
      while (sys.steps() < end) {
        // Progress lines every steps_per_line from the run's start, and stops at checkpoints:
        // the same steps whether the run was resumed or not, so that ke_max is too.
        const std::uint64_t line = from + ((sys.steps() - from) / steps_per_line + 1) * steps_per_line;
        const std::uint64_t next =
            periodic ? checkpoints.next_step(sys.steps()) : std::numeric_limits<std::uint64_t>::max();
        const std::uint64_t stop = std::min({line, next, end});
        advance(scene, stop - sys.steps());  // extruder: speed, feed, guard
        check_finite(sys);
        if (finished(scene)) break;  // a settled pre-fill ends the run
        if (stop != line && stop != end) {
          checkpoints.at(sys, ke_max, false);
          continue;
        }
        const double ke = sys.particles().kinetic_energy();
        ke_max = std::max(ke_max, ke);
        progress.line(sys, ke, scene);
        if (periodic) checkpoints.at(sys, ke_max, false);
      }
    };
    run_to(span.start_step, steps, true);
    const double wall_dem =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // The whole feed section: the detector, the hand-off, and for two-way the iteration.
    std::vector<DemRecord> dem_runs;
    std::vector<IterationRecord> history;
    std::optional<HandoffResult> plug;
    std::string coupling_error;
    int coupling_rc = 0;
    bool converged = false;
    if (coupling && !finished(scene)) {
      Measurements& m = *scene.measurements;
      ExtruderScene& ex = *scene.extruder;
      RunDem run_dem = [&](double P) {
        const auto w0 = std::chrono::steady_clock::now();
        const double ts = sys.time(), turns0 = ex.turned;
        if (!dem_runs.empty()) {
          // A further DEM run of the same System at the new back pressure: the zone ramps to P
          // over back_pressure.ramp_time, and the observers start fresh windows now.
          if (!ex.back_pressure)
            throw std::logic_error("two-way coupling without a back-pressure zone");
          ex.back_pressure->set_pressure(P, sys.time());
          m.restart_averaging(sys.time());
          const double rpm = std::abs(ex.speed.at(sys.time() - ex.t_start));
          if (!(rpm > 0))
            throw InputError({fmt::format(
                "{}: the two-way coupling's further DEM runs are {} screw revolutions each and "
                "need a turning screw (kinematics at t = {:.6g} s: 0 rpm)",
                c.where("coupling.mode"), coupling->revolutions, sys.time())});
          // windows x window_revolutions turns and half an observation interval more, so that
          // rounding of the accumulated angle cannot cost the last observation.
          const double rad = 2 * std::numbers::pi * coupling->revolutions +
                             0.5 * c.real("output.observe_every_deg") * std::numbers::pi / 180;
          const auto n = static_cast<std::uint64_t>(
              std::ceil(rad / (std::abs(screw_omega(rpm)) * dt)));
          fmt::print("  coupling iteration {}: back pressure {:.6g} Pa, {:.4g} more revolutions "
                     "({} steps)\n",
                     dem_runs.size(), P, coupling->revolutions, n);
          std::fflush(stdout);
          run_to(sys.steps(), sys.steps() + n, false);
        }
        DemRecord r = dem_outcome(*coupling, m, c);
        r.back_pressure = P;
        r.revolutions = (ex.turned - turns0) / (2 * std::numbers::pi);
        r.simulated_s = sys.time() - ts;
        r.wall_s = dem_runs.empty()
                       ? wall_dem
                       : std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
        if (dem_runs.empty()) {
          r.revolutions = ex.turned / (2 * std::numbers::pi);
          r.simulated_s = sys.time() - t_begin;
        }
        fmt::print("  DEM run {} at {:.6g} Pa: {}; G = {:.5g} kg/h over {} window(s)\n",
                   dem_runs.size(), P, r.outcome.transition.describe(), r.outcome.mass_flow * 3600,
                   r.windows);
        dem_runs.push_back(r);
        return r.outcome;
      };
      PlugSide side = plug_side_from_case(c, coupling->dem_end);
      auto hand_off = side.hand_off;
      side.hand_off = [&plug, hand_off](const InterfaceState& i) {
        plug = hand_off(i);  // kept for the report also when the iteration fails later
        return *plug;
      };
      try {
        const FeedSectionResult r = run_feed_section(run_dem, side, coupling->settings);
        history = r.history;
        converged = r.converged;
        if (!r.plug) plug.reset();
      } catch (const IterationLimitError& e) {
        history = e.history();
        coupling_error = e.what();
        coupling_rc = 1;
      } catch (const InputError& e) {
        coupling_error = e.what();
        coupling_rc = 2;
      } catch (const fz::plug::InputError& e) {
        coupling_error = std::string("plug model: ") + e.what();
        coupling_rc = 2;
      } catch (const std::runtime_error& e) {  // e.g. two-way without a plug to hand over to
        coupling_error = e.what();
        coupling_rc = 1;
      }
      if (history.size() < dem_runs.size()) {
        // The failing run's own record (the driver did not get to append it).
        const DemRecord& d = dem_runs.back();
        IterationRecord rec;
        rec.iteration = static_cast<int>(history.size());
        rec.back_pressure = d.back_pressure;
        rec.mass_flow = d.outcome.mass_flow;
        rec.interface_stress = d.outcome.interface_stress;
        rec.interface_position = d.interface_x;
        rec.transition_found = d.outcome.transition.found;
        rec.plug_pressure = rec.pressure_residual = rec.mass_flow_residual = kNaN;
        history.push_back(rec);
        plug.reset();
      }
      if (!coupling_error.empty()) fmt::print(stderr, "feedzone: coupling: {}\n", coupling_error);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto& led = sys.ledger();
    if (led.inserted != sys.particles().size() + led.discharged)
      throw std::logic_error("particle ledger does not balance");

    Summary s;
    s.set("feedzone_version", fz::version);
    Summary cs;
    cs.set("path", opt.case_path.empty() ? c.file().string() : opt.case_path);
    cs.set("hash", c.hash());
    s.set("case", cs);
    s.set("threads", threads);
    s.set("steps", sys.steps());
    s.set("simulated_seconds", sys.time());
    s.set("wall_seconds", wall);
    s.set("particle_steps_per_second",
          wall > 0 ? static_cast<double>(sys.stats().particle_steps - particle_steps_before) / wall
                   : 0.0);
    s.set("ledger", ledger(sys));
    s.set("law", scene.law);
    s.set("dt_s", scene.time_step.dt);
    s.set("dt_stable_limit_s", scene.time_step.stable_limit);
    s.set("neighbour_rebuilds", sys.stats().rebuilds);
    s.set("contacts_final", sys.stats().contacts);
    s.set("wall_contacts_final", sys.stats().wall_contacts);
    s.set("kinetic_energy_final_J", sys.particles().kinetic_energy());
    s.set("kinetic_energy_max_J", ke_max);
    checkpoints.at(sys, ke_max, true);  // every finished run ends with DIR/checkpoint.h5
    s.set("state_hash", state_hash(sys.particles()));
    s.set("checkpoint", "checkpoint.h5");
    if (!span.started_from.empty()) s.set("started_from", span.started_from);
    s.set("checkpoint_write_seconds", checkpoints.seconds_writing());
    if (scene.extruder) scene.extruder->finish(c, sys, scene.law, s, out.staging());
    const bool files = !c.flag("output.summary_only");
    if (!dem_runs.empty() && files)
      for (auto& tb : coupling_tables(dem_runs.back().outcome.transition, plug, history))
        scene.measurements->add_table(std::move(tb));
    if (files) scene.measurements->finish(sys, scene.extruder.get(), s, out.staging());
    if (coupling) report_coupling(c, *coupling, dem_runs, history, plug, converged, coupling_error, s);
    if (!dem_runs.empty()) {
      const auto& t = dem_runs.back().outcome.transition;
      fmt::print("feedzone: feed section: {}; G = {:.5g} kg/h; ", t.describe(),
                 dem_runs.back().outcome.mass_flow * 3600);
      if (plug)
        fmt::print("plug from x = {:.4g} m at {:.4g} Pa to x = {:.4g} m: {:.4g} Pa; {} DEM run(s)\n",
                   plug->section_start, plug->interface.stress, plug->section_end,
                   plug->pressure_out(), history.size());
      else
        fmt::print("no plug section; {} DEM run(s)\n", history.size());
    }
    s.write(out.path("summary.json"));
    out.commit();
    fmt::print("feedzone: results in {}\n", out.dir().string());
    // The figures, from the committed results (a missing matplotlib is a warning, not a failure).
    if (!c.flag("output.summary_only") && c.flag("output.plots")) {
      try {
        const auto figures = make_plots(out.dir());
        fmt::print("feedzone: {} figure(s) in {}\n", figures.size(), (out.dir() / "figures").string());
      } catch (const std::exception& e) {
        fmt::print(stderr, "feedzone: warning: no figures: {}\n", e.what());
      }
    }
    const int rc = scene.extruder ? scene.extruder->exit_code() : 0;  // escapes, a pre-fill
    return coupling_rc != 0 ? coupling_rc : rc;
  } catch (const std::exception& e) {
    // Input errors keep their kind (exit 2); a run that stopped says where its last good
    // checkpoint is, or that it wrote none.
    if (dynamic_cast<const InputError*>(&e)) out.fail(e);
    out.fail(std::runtime_error(checkpoints.explain(e.what(), sys)));
  }
  return 0;
}

}  // namespace fz::coupling
