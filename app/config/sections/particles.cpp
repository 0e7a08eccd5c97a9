// [particles]: how many pellets, their size distribution, density and initial velocity.
#include "app/config/case.hpp"
#include "app/config/case_config.hpp"
#include "app/config/schema.hpp"

namespace fz::coupling {

SectionSpec particles_section() {
  using V = std::vector<double>;
  return {
      .name = "particles",
      .optional = true,  // a plug-only case has no DEM; feedzone run demands it (dem_scene.cpp)
      .doc = "The pellets: number, size, density, initial velocity.",
      .keys =
          {
              {"particles.count", ValueType::Integer, "", std::nullopt, Range::at_least(1),
               "Number of particles to insert (or to feed through a hopper); a screw channel "
               "may instead be filled to fill.degree_of_fill or fill.packing_fraction, and any "
               "scene may start from an [initial] file.",
               std::nullopt, true},
              {"particles.diameter", ValueType::Real, "m", std::nullopt, Range::above(0),
               "Mean particle diameter."},
              {"particles.diameter_spread", ValueType::Real, "", 0.0, Range::closed_open(0, 0.5),
               "Relative half-width of a uniform size distribution: d in [d(1-s), d(1+s)]."},
              {"particles.density", ValueType::Real, "kg/m^3", std::nullopt, Range::above(0),
               "Particle material density."},
              {"particles.velocity", ValueType::RealVector3, "m/s", V{0.0, 0.0, 0.0}, Range::any(),
               "Initial velocity of every inserted particle."},
          },
  };
}

// The section as the application reads it (app/config/case_config.hpp).
ParticlesConfig read_particles(const Case& c) {
  ParticlesConfig p;
  if (c.has("particles.count")) p.count = static_cast<std::uint64_t>(c.integer("particles.count"));
  p.diameter = c.real("particles.diameter");
  p.diameter_spread = c.real("particles.diameter_spread");
  p.density = c.real("particles.density");
  p.velocity = c.vec3("particles.velocity");
  return p;
}

}  // namespace fz::coupling
