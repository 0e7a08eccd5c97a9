// The run's plan before it starts (dry_run.hpp).
#include "app/run/dry_run.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "app/scene/extruder_scene.hpp"

namespace fz::coupling {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFillPacking = 0.6;  // a poured bed, for the capacity of channel and hopper

std::string duration_text(double s) {
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.0f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

}  // namespace

double static_overlap_fraction(double pressure, double diameter, double stiffness,
                               double coordination, double packing) {
  return kPi * pressure * diameter / (stiffness * coordination * packing);
}

DryRun plan_run(const Case& c, const DemScene& scene) {
  DryRun r;
  r.dt = scene.time_step.dt;
  r.dt_limit = scene.time_step.stable_limit;
  r.dt_automatic = scene.time_step.automatic;
  r.steps = static_cast<std::uint64_t>(std::ceil(c.real("run.duration") / r.dt - 1e-9));
  r.pellets_start = scene.system.particles().size();
  r.pellets_expected = r.pellets_start;
  r.pellets_basis = "placed at the start";
  const double d = c.real("particles.diameter");
  const double v_pellet = kPi / 6 * d * d * d;
  const double m_pellet = c.real("particles.density") * v_pellet;
  if (c.declared("feed") && scene.extruder) {
    const auto count = static_cast<double>(c.integer("particles.count"));
    const auto& ex = *scene.extruder;
    // What channel and hopper hold when full: the most a feed can keep in the domain.
    const double channel = kPi * (ex.barrel_radius * ex.barrel_radius - ex.root_radius * ex.root_radius) *
                           c.real("screw.length");
    const double hopper_height = c.text("feed.mode") == "level" ? c.real("feed.level")
                                                                 : c.real("hopper.height");
    const double hopper = c.real("hopper.length") * c.real("hopper.width") * hopper_height;
    const double capacity = kFillPacking * (channel + hopper) / v_pellet;
    double fed = count;
    const std::string mode = c.text("feed.mode");
    const double rpm = c.has("kinematics.rpm") ? c.real("kinematics.rpm") : 0.0;
    const double turns = std::abs(rpm) / 60 * c.real("run.duration");
    if (mode == "per_quarter_turn") fed = std::min(count, c.real("feed.per_quarter_turn") * 4 * turns);
    if (mode == "mass_rate") fed = std::min(count, c.real("feed.mass_rate") / 3600 * c.real("run.duration") / m_pellet);
    r.pellets_expected = static_cast<std::uint64_t>(
        std::max<double>(static_cast<double>(r.pellets_start), std::min(fed, capacity)));
    r.pellets_basis = fed <= capacity
                          ? fmt::format("the feed ({} mode) over run.duration", mode)
                          : "what channel and hopper hold when full (packing 0.6)";
  }
  r.particle_steps = static_cast<double>(r.pellets_expected) * static_cast<double>(r.steps);
  r.rate = c.text("contact.law") == "linear" ? kRateLinear : kRateWaltonBraun;
  r.wall_seconds = r.particle_steps / r.rate;
  if (c.has("back_pressure.pressure"))
    r.overlap_at_back_pressure =
        static_overlap_fraction(c.real("back_pressure.pressure"), d, c.real("contact.stiffness"));
  return r;
}

std::string describe(const DryRun& r, const Case& c) {
  std::string s;
  s += fmt::format("  time step {:.3g} s ({}), stable limit {:.3g} s: {} steps\n", r.dt,
                   r.dt_automatic ? "automatic: run.dt_fraction of the contact duration" : "run.dt",
                   r.dt_limit, r.steps);
  s += fmt::format("  pellets: {} at the start, up to about {} ({})\n", r.pellets_start,
                   r.pellets_expected, r.pellets_basis);
  s += fmt::format(
      "  up to {:.3g} particle-steps: about {} on one core at {:.2g} particle-steps/s (the rate "
      "measured on the engine's benchmarks, docs/performance.md: good to a factor of 2; a "
      "machine with busy cores is slower)\n",
      r.particle_steps, duration_text(r.wall_seconds), r.rate);
  if (r.overlap_at_back_pressure) {
    const double o = *r.overlap_at_back_pressure;
    s += fmt::format("  static overlap at back_pressure.pressure = {:.4g} Pa: about {:.2g} % of the "
                     "diameter with contact.stiffness = {:.4g} N/m{}\n",
                     c.real("back_pressure.pressure"), 100 * o, c.real("contact.stiffness"),
                     o > 0.01 ? " (above 1 %: packing and coordination are no longer those of rigid "
                                "pellets; docs/materials.md gives the stiffness the pressure needs)"
                              : "");
  }
  return s;
}

}  // namespace fz::coupling
