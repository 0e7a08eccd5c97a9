// `feedzone run`: builds the case's DEM scene (all input errors surface here, before anything is
// written), runs it for the declared duration with progress lines, and writes summary.json into
// the staging folder, which becomes the output folder only when the run succeeded.
#include "coupling/run_case.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/core.h>
#include <omp.h>
#include <unistd.h>

#include "coupling/checkpointing.hpp"
#include "coupling/dem_scene.hpp"
#include "coupling/extruder_scene.hpp"
#include "coupling/measurements.hpp"
#include "coupling/output/checkpoint.hpp"
#include "coupling/output/output_dir.hpp"
#include "coupling/output/summary.hpp"
#include "coupling/version.hpp"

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

}  // namespace

int run_case(const Case& c, const RunOptions& opt) {
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();

  DemScene scene = build_dem_scene(c);  // InputError here: nothing written yet
  dem::System& sys = scene.system;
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
  scene.measurements = std::make_shared<Measurements>(c, sys, scene.extruder.get(), t_begin, t_end);
  if (span.resumed) scene.measurements->restore(span.resumed_meta, opt.resume_file);

  OutputDir out = opt.resume_file.empty() ? OutputDir(opt.out_dir, opt.force)
                                           : OutputDir(opt.out_dir, opt.force, OutputDir::Resume{});
  if (!c.flag("output.summary_only"))
    scene.measurements->set_folder(out.staging(), span.resumed ? sys.steps() : 0);
  Checkpointer checkpoints(c, opt, scene, span, out.path("checkpoint.h5"), out.dir());
  Progress progress(span, sys);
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
    while (sys.steps() < steps) {
      // Progress lines every steps_per_line from the run's start, and stops at checkpoints: the
      // same steps whether the run was resumed or not, so that ke_max is too.
      const std::uint64_t line =
          span.start_step + ((sys.steps() - span.start_step) / steps_per_line + 1) * steps_per_line;
      const std::uint64_t stop = std::min({line, checkpoints.next_step(sys.steps()), steps});
      advance(scene, stop - sys.steps());  // extruder: speed, feed, guard
      check_finite(sys);
      if (finished(scene)) break;  // a settled pre-fill ends the run
      if (stop != line && stop != steps) {
        checkpoints.at(sys, ke_max, false);
        continue;
      }
      const double ke = sys.particles().kinetic_energy();
      ke_max = std::max(ke_max, ke);
      progress.line(sys, ke, scene);
      checkpoints.at(sys, ke_max, false);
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
    if (!c.flag("output.summary_only"))
      scene.measurements->finish(sys, scene.extruder.get(), s, out.staging());
    s.write(out.path("summary.json"));
    out.commit();
    fmt::print("feedzone: results in {}\n", out.dir().string());
    if (scene.extruder) return scene.extruder->exit_code();  // escapes, an unsettled pre-fill
  } catch (const std::exception& e) {
    if (!checkpoints.written()) out.fail(e);
    out.fail(std::runtime_error(checkpoints.explain(e.what(), sys)));
  }
  return 0;
}

}  // namespace fz::coupling
