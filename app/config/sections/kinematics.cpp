// [kinematics]: the screw speed, constant or piecewise linear in time (start, ramp, stop).
#include "app/config/schema.hpp"
#include "app/config/sections/plug_checks.hpp"

namespace fz::coupling {

static void check_speed(const Case& c, std::vector<std::string>& errors) {
  plug_checks::check_constant_or_table(c, errors, "kinematics", "kinematics.rpm", {"time"});
}

SectionSpec kinematics_section() {
  return {
      .name = "kinematics",
      .optional = true,
      .doc = "Screw speed (needs [screw]). Positive rpm conveys towards +x (the right-handed "
             "flights turn at omega = -2 pi rpm / 60 about +x).",
      .keys =
          {
              {.key = "kinematics.rpm",
               .type = ValueType::Real,
               .unit = "1/min",
               .range = Range::closed(-1e4, 1e4),
               .doc = "Constant screw speed. Or give rpm_time and rpm_value.",
               .optional = true},
              {.key = "kinematics.rpm_time",
               .type = ValueType::RealList,
               .unit = "s",
               .range = Range::at_least(0),
               .doc = "Speed table: times (strictly increasing; the speed is linear between "
                      "them and held constant outside).",
               .optional = true},
              {.key = "kinematics.rpm_value",
               .type = ValueType::RealList,
               .unit = "1/min",
               .range = Range::closed(-1e4, 1e4),
               .doc = "Speed table: the speed at each rpm_time.",
               .optional = true},
          },
      .checks = {check_speed},
  };
}

}  // namespace fz::coupling
