// [particles]: how many pellets, their size distribution, density and initial velocity.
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

}  // namespace fz::coupling
