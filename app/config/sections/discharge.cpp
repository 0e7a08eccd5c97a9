// [discharge]: what is at the screw's downstream end: an open discharge (pellets past the end of
// the flights are removed and counted) or a closed end plate.
#include "app/config/schema.hpp"

namespace fz::coupling {

SectionSpec discharge_section() {
  return {
      .name = "discharge",
      .optional = true,
      .doc = "The screw end at x = screw.length (needs [screw]; not with [periodic]).",
      .keys =
          {
              {"discharge.type", ValueType::String, "-", std::string("open"),
               Range::one_of({"open", "closed"}),
               "open: pellets whose centre passes x = screw.length are removed and counted as "
               "discharged; closed: a fixed end plate there."},
              {"discharge.plate_friction", ValueType::Real, "", 0.28, Range::closed(0, 10),
               "Friction of the closed end plate (and of the drive-end plate at x = 0).",
               Condition{"type", {"closed"}}},
          },
  };
}

}  // namespace fz::coupling
