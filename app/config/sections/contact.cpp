// [contact]: the contact law and its parameters, used for particle-particle and particle-wall.
#include "app/config/schema.hpp"

namespace fz::coupling {

SectionSpec contact_section() {
  return {
      .name = "contact",
      .optional = true,  // a plug-only case has no DEM; feedzone run demands it (dem_scene.cpp)
      .doc = "Contact law (Walton-Braun or linear spring-dashpot), its parameters, and rolling resistance.",
      .keys =
          {
              {"contact.law", ValueType::String, "-", std::string("walton_braun"),
               Range::one_of({"walton_braun", "linear"}),
               "Contact law: Walton-Braun hysteretic (seed paper eqs 1-10) or linear "
               "spring-dashpot with a Coulomb-capped tangential spring."},
              {"contact.stiffness", ValueType::Real, "N/m", std::nullopt, Range::above(0),
               "Normal stiffness: k1, the loading slope (Walton-Braun), or k of the linear law."},
              {"contact.restitution", ValueType::Real, "", std::nullopt, Range::open_closed(0, 1),
               "Coefficient of normal restitution e (Walton-Braun: k2 = k1/e^2)."},
              {"contact.tangential_stiffness_ratio", ValueType::Real, "", 1.0,
               Range::open_closed(0, 10),
               "Initial tangential stiffness over normal loading stiffness, k_o/k1."},
              {"contact.gamma", ValueType::Real, "", 1.0 / 3.0, Range::closed(0, 1),
               "Walton-Braun tangential stiffness exponent (0 = linear)."},
              {"contact.friction", ValueType::Real, "", 0.29, Range::closed(0, 10),
               "Particle-particle Coulomb friction coefficient mu."},
              {"contact.rolling_model", ValueType::String, "-", std::string("epsd"),
               Range::one_of({"epsd", "cdt"}),
               "Rolling resistance model (docs/contact-laws.md): epsd, an elastic-plastic rolling "
               "spring k_r = 2.25 k1 mu_r^2 R_r^2 capped at mu_r R_r F_n (Ai et al. 2011; holds a "
               "heap still), or cdt, a constant torque mu_r R_r F_n against the rolling (creeps "
               "under a load it would hold). Used only where a rolling friction is above 0."},
              {"contact.rolling_friction", ValueType::Real, "", 0.0, Range::closed(0, 1),
               "Particle-particle rolling friction coefficient mu_r (torque mu_r R_r F_n, R_r = "
               "R_i R_j/(R_i + R_j)); 0 = free rolling spheres. A material input: calibrate it "
               "with the pour's angle of repose and bulk density, not with an extruder's output."},
              {"contact.wall_rolling_friction", ValueType::Real, "", 0.0, Range::closed(0, 1),
               "Particle-wall rolling friction coefficient mu_r (every wall: barrel, screw, "
               "hopper, plates, [[walls]]; R_r = R_i)."},
          },
  };
}

}  // namespace fz::coupling
