// [hopper]: the vertical rectangular throat above the barrel's feed opening (its four walls, and
// the rim where they meet the barrel), open at the top where [feed] inserts the pellets.
#include "app/config/schema.hpp"

namespace fz::coupling {

SectionSpec hopper_section() {
  return {
      .name = "hopper",
      .optional = true,
      .doc = "Hopper throat: a vertical rectangular column on top of the barrel (+z), open at "
             "the top; the barrel gets the matching feed opening. Needs [screw] and [feed].",
      .keys =
          {
              {"hopper.position", ValueType::Real, "m", std::nullopt, Range::any(),
               "Axial position x of the centre of the opening (the drive-end plate is at x = 0)."},
              {"hopper.length", ValueType::Real, "m", std::nullopt, Range::open_closed(0, 10),
               "Length of the opening along the screw axis."},
              {"hopper.width", ValueType::Real, "m", std::nullopt, Range::open_closed(0, 10),
               "Width of the opening across the axis (y); below barrel.diameter."},
              {"hopper.height", ValueType::Real, "m", std::nullopt, Range::open_closed(0, 10),
               "Height of the throat walls above the top of the barrel (z = D_b/2)."},
              {"hopper.friction", ValueType::Real, "", 0.28, Range::closed(0, 10),
               "Pellet-hopper wall Coulomb friction coefficient."},
          },
  };
}

}  // namespace fz::coupling
