// Channel fill from the case (see channel_fill_scene.hpp).
#include "app/scene/channel_fill_scene.hpp"
#include "app/config/case_config.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "app/scene/extruder_scene.hpp"
#include "dem/sources/channel_fill.hpp"
#include "dem/sources/lattice_fill.hpp"

namespace fz::coupling {

namespace {

// Solid volume of the pellets in sys [m^3].
double solid_volume(const dem::System& sys) {
  double v = 0;
  for (double r : sys.particles().radius) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return v;
}

// settle_time under gravity with the screw walls at rest, then the clock, step count and period
// crossings back to zero: the run starts from the settled bed at t = 0.
void settle(dem::System& sys, const ExtruderScene& ex, double settle_time, Summary& s) {
  const auto n = static_cast<std::uint64_t>(std::ceil(settle_time / sys.settings().dt - 1e-9));
  s.set("settle_time_s", static_cast<double>(n) * sys.settings().dt);
  s.set("settle_steps", n);
  if (n == 0) return;
  std::vector<double> omega;
  for (auto w : ex.screw_walls) {
    omega.push_back(sys.walls()[w].motion.omega);
    sys.walls_mut()[w].motion.omega = 0;
  }
  sys.run(n);
  for (std::size_t k = 0; k < ex.screw_walls.size(); ++k)
    sys.walls_mut()[ex.screw_walls[k]].motion.omega = omega[k];
  const auto np = sys.particles().size();
  s.set("settled_kinetic_energy_per_pellet_J",
        np ? sys.kinetic_energy() / static_cast<double>(np) : 0.0);
  dem::SystemState st = sys.save_state();
  st.time = 0;
  st.steps = 0;
  st.period_crossings = 0;
  st.period_crossing_mass = 0;
  sys.restore_state(st);
}

// The lattice fill with rigid clumps (dem/sources/lattice_fill.hpp): the clump lattice's own
// best spacing, random orientations; packing is the clumps' union volume over the channel's.
Summary fill_with_clumps(const Case& c, const CaseConfig& k, dem::System& sys, ExtruderScene& ex,
                         const dem::ChannelRegion& ch, dem::Random& rng,
                         std::chrono::steady_clock::time_point t0) {
  const ParticlesConfig& particles = k.particles.value();
  const double d = particles.diameter, spread = particles.diameter_spread;
  const dem::ClumpShape& shape = *k.pellet.clump;
  dem::ClumpLatticeRequest req;
  req.channel = ch;
  req.shape = &shape;
  req.diameter = d;
  req.spread = spread;
  const dem::ClumpLatticePlan plan = dem::plan_clump_lattice(sys, req, rng);
  const double volume = dem::channel_volume(sys, ch);
  const double v_mean = std::numbers::pi / 6 * d * d * d * (1 + spread * spread);
  const double dense_packing = plan.solid_volume / volume;
  const FillConfig& fill = k.fill.value();
  std::uint64_t count = 0;
  std::string key;
  if (fill.degree_of_fill) {
    key = "fill.degree_of_fill";
    count = static_cast<std::uint64_t>(
        std::llround(*fill.degree_of_fill * static_cast<double>(plan.size())));
  } else if (fill.packing_fraction) {
    key = "fill.packing_fraction";
    count = static_cast<std::uint64_t>(std::llround(*fill.packing_fraction * volume / v_mean));
  } else {
    key = "particles.count";
    count = particles.count.value();
  }
  if (count > plan.size() || count == 0)
    throw InputError({fmt::format(
        "{}: {} asks {} clumps, but the channel's clump lattice holds {} (packing fraction "
        "{:.4f} of the channel's {:.6g} m^3); ask between 1 and that",
        c.where(key), key, count, plan.size(), dense_packing, volume)});
  const std::uint64_t n =
      dem::fill_channel_clumps(sys, plan, shape, count, particles.density, particles.velocity);
  Summary s;
  s.set("method", std::string("lattice"));
  s.set("target", key);
  s.set("pellets", n);
  s.set("channel_volume_m3", volume);
  s.set("dense_sites", static_cast<std::uint64_t>(plan.size()));
  s.set("dense_packing_fraction", dense_packing);
  s.set("clump_lattice_spacing_m", plan.spacing);
  s.set("clump_lattice_spacing_fraction", plan.spacing_fraction);
  double solid = 0, members = 0;  // the clumps' union volumes (mass / density), the members' sum
  for (double m : sys.clumps().mass) solid += m / particles.density;
  for (double r : sys.particles().radius) members += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  // The channel observers count member spheres: their packing over this is the pellets'.
  s.set("member_volume_over_union", members / solid);
  const double packing = solid / volume;
  s.set("packing_fraction", packing);
  s.set("degree_of_fill", static_cast<double>(n) / static_cast<double>(plan.size()));
  settle(sys, ex, fill.settle_time, s);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.set("wall_seconds", wall);
  fmt::print(
      "feedzone: channel filled on the clump lattice: {} clumps, packing fraction {:.4f} of the "
      "channel, degree of fill {:.4f} of its densest {:.4f} ({} clumps, spacing {:.3f} of the "
      "bounding diameter); settled {:.4g} s; {:.1f} s\n",
      n, packing, static_cast<double>(n) / static_cast<double>(plan.size()), dense_packing,
      plan.size(), plan.spacing_fraction, fill.settle_time, wall);
  s.set("about",
        "lattice fill of rigid clumps: an FCC lattice spaced at the fraction of the clump's "
        "bounding-sphere diameter (0.8 to 1.0) that places the most clumps, each at the first "
        "of 300 uniformly random orientations with every member clear of the walls and of the "
        "clumps before it, lowest sites first, settled with the screw at rest before t = 0; "
        "packing_fraction = the clumps' union volume / channel volume, degree_of_fill = clumps "
        "/ dense_sites (the most clumps the lattice placed)");
  return s;
}

}  // namespace

Summary fill_screw_channel(const Case& c, dem::System& sys, ExtruderScene& ex,
                           const dem::ChannelRegion& ch) {
  const auto t0 = std::chrono::steady_clock::now();
  const CaseConfig k = read_config(c);
  const ParticlesConfig& particles = k.particles.value();
  const double d = particles.diameter, spread = particles.diameter_spread;
  const double rho = particles.density;
  const std::uint64_t seed = k.run.value().seed;
  const bool lattice = k.fill && k.fill->method == FillConfig::Method::lattice;
  const std::string method = lattice ? "lattice" : "random";
  dem::Random rng(seed);
  Summary s;
  s.set("method", method);
  // Mean pellet volume of the uniform diameter distribution: <d^3> = d^3 (1 + s^2).
  const double v_mean = std::numbers::pi / 6 * d * d * d * (1 + spread * spread);
  if (method == "random") {
    const std::uint64_t count = particles.count.value();
    dem::ChannelFillRequest req;
    req.x0 = ch.x0;
    req.x1 = ch.x1;
    req.inner_radius = ch.inner_radius;
    req.outer_radius = ch.outer_radius;
    req.count = count;
    req.diameter = d;
    req.spread = spread;
    req.density = rho;
    req.velocity = particles.velocity;
    const auto placed = dem::fill_channel(sys, req, rng);
    const double solid = static_cast<double>(count) * std::numbers::pi / 6 * d * d * d;
    const double annulus = std::numbers::pi *
                           (ch.outer_radius * ch.outer_radius - ch.inner_radius * ch.inner_radius) *
                           (ch.x1 - ch.x0);
    if (placed.inserted < count)
      throw InputError({fmt::format(
          "{}: particles.count = {} does not fit the screw channel: only {} placed without "
          "overlap (asked solid fraction {:.3f} of the channel's annulus; random placement jams "
          "near 0.38 less the flights' share); lower the count, lengthen the screw, or fill.method "
          "= \"lattice\" (dense packings)",
          c.where("particles.count"), count, placed.inserted, solid / annulus)});
    s.set("pellets", placed.inserted);
    s.set("wall_seconds",
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return s;
  }

  const double dmax = d * (1 + spread);
  if (k.pellet.clump) return fill_with_clumps(c, k, sys, ex, ch, rng, t0);
  const dem::DensePacking dense = dem::dense_channel_packing(sys, ch, dmax);
  std::uint64_t count = 0;
  std::string key;
  const FillConfig& fill = k.fill.value();
  if (fill.degree_of_fill) {
    key = "fill.degree_of_fill";
    count = static_cast<std::uint64_t>(
        std::llround(*fill.degree_of_fill * static_cast<double>(dense.sites)));
  } else if (fill.packing_fraction) {
    key = "fill.packing_fraction";
    count = static_cast<std::uint64_t>(
        std::llround(*fill.packing_fraction * dense.channel_volume / v_mean));
  } else {
    key = "particles.count";
    count = particles.count.value();
  }
  if (count > dense.sites)
    throw InputError({fmt::format(
        "{}: {} asks {} pellets, but the channel's dense packing holds {} (packing fraction "
        "{:.4f} of the channel's {:.6g} m^3 for pellets of {} m); ask at most that",
        c.where(key), key, count, dense.sites, dense.packing_fraction, dense.channel_volume,
        dmax)});
  if (count == 0)
    throw InputError(
        {fmt::format("{}: {} gives no pellets in this channel (dense packing: {} "
                     "sites)",
                     c.where(key), key, dense.sites)});
  dem::LatticeFillRequest req;
  req.channel = ch;
  req.count = count;
  req.diameter = d;
  req.spread = spread;
  req.density = rho;
  req.velocity = particles.velocity;
  req.dense = &dense;
  const auto placed = dem::fill_channel_lattice(sys, req, rng);
  s.set("target", key);
  s.set("pellets", placed.inserted);
  s.set("channel_volume_m3", dense.channel_volume);
  s.set("dense_sites", static_cast<std::uint64_t>(dense.sites));
  s.set("dense_packing_fraction", dense.packing_fraction);
  const double packing = solid_volume(sys) / dense.channel_volume;
  s.set("packing_fraction", packing);
  s.set("degree_of_fill", static_cast<double>(placed.inserted) / static_cast<double>(dense.sites));
  settle(sys, ex, fill.settle_time, s);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.set("wall_seconds", wall);
  fmt::print(
      "feedzone: channel filled on the lattice: {} pellets, packing fraction {:.4f} of the "
      "channel, degree of fill {:.4f} of its dense packing {:.4f} ({} sites); settled {:.4g} "
      "s; {:.1f} s\n",
      placed.inserted, packing,
      static_cast<double>(placed.inserted) / static_cast<double>(dense.sites),
      dense.packing_fraction, dense.sites, fill.settle_time, wall);
  s.set("about",
        "lattice fill: an FCC lattice of touching pellets clipped to the channel (the densest of "
        "27 offsets is the channel's dense packing), lowest sites first, settled with the screw "
        "at rest before t = 0; packing_fraction = pellets' solid volume / channel volume "
        "(annulus less flights), degree_of_fill = pellets / dense_sites");
  return s;
}

}  // namespace fz::coupling
