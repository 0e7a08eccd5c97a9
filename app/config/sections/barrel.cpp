// [barrel]: the extruder barrel (the inside of a cylinder about the screw axis, fixed in the lab),
// part of the extruder scene that [screw] declares.
#include "app/config/schema.hpp"

namespace fz::coupling {

SectionSpec barrel_section() {
  return {
      .name = "barrel",
      .optional = true,
      .doc = "The extruder barrel: inside of a cylinder about the screw axis (x), fixed; with the "
             "feed opening cut out when [hopper] is declared. Needs [screw].",
      .keys =
          {
              {"barrel.diameter", ValueType::Real, "m", std::nullopt, Range::open_closed(0, 10),
               "Barrel inner diameter D_b (= flight tip diameter: no clearance, as the seed)."},
              {"barrel.friction", ValueType::Real, "", 0.28, Range::closed(0, 10),
               "Pellet-barrel Coulomb friction coefficient (seed Table 2: 0.28)."},
          },
  };
}

}  // namespace fz::coupling
