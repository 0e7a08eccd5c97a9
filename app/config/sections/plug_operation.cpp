// [plug_operation]: how the screw of the solid-plug section is run.
#include "app/config/schema.hpp"

namespace fz::coupling {

SectionSpec plug_operation_section() {
  return {
      .name = "plug_operation",
      .optional = true,
      .doc = "Operating point of the solid-plug section.",
      .keys =
          {
              {"plug_operation.screw_speed_rpm", ValueType::Real, "rpm", std::nullopt,
               Range::open_closed(0, 6000),
               "Screw speed N (> 0: at zero speed nothing is conveyed and G/N is undefined)."},
          },
  };
}

}  // namespace fz::coupling
