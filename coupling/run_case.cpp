// `feedzone run`: builds the case's DEM scene (all input errors surface here, before anything is
// written), runs it for the declared duration with progress lines, and writes summary.json into
// the staging folder, which becomes the output folder only when the run succeeded.
#include "coupling/run_case.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/core.h>
#include <omp.h>

#include "coupling/checkpointing.hpp"
#include "coupling/dem_scene.hpp"
#include "coupling/extruder_scene.hpp"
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

  OutputDir out = opt.resume_file.empty() ? OutputDir(opt.out_dir, opt.force)
                                           : OutputDir(opt.out_dir, opt.force, OutputDir::Resume{});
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
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      fmt::print("  t = {:8.4f} s  step {:>9}  KE {:10.4e} J  contacts {:>7}  {:6.1f} s wall{}\n",
                 sys.time(), sys.steps(), ke, sys.stats().contacts, wall,
                 scene.extruder ? "  " + scene.extruder->progress() : std::string());
      std::fflush(stdout);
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
