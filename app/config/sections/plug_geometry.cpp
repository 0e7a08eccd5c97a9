// [plug_geometry]: the screw channel of the solid-plug section (constant depth, or a depth table
// against axial position for a compression section).
#include "app/config/schema.hpp"
#include "app/config/sections/plug_checks.hpp"

namespace fz::coupling {

static void check_depth(const Case& c, std::vector<std::string>& errors) {
  plug_checks::check_constant_or_table(c, errors, "plug_geometry", "plug_geometry.channel_depth",
                                       {"position"});
}

SectionSpec plug_geometry_section() {
  return {
      .name = "plug_geometry",
      .optional = true,
      .doc = "Screw and barrel of the solid-plug section.",
      .keys =
          {
              {"plug_geometry.barrel_diameter", ValueType::Real, "m", std::nullopt,
               Range::open_closed(0, 10), "Barrel inner diameter D_b."},
              {.key = "plug_geometry.channel_depth",
               .type = ValueType::Real,
               .unit = "m",
               .range = Range::open_closed(0, 10),
               .doc = "Constant channel depth H (0 < H < D_b/2). Or give channel_depth_position "
                      "and channel_depth_value.",
               .optional = true},
              {.key = "plug_geometry.channel_depth_position",
               .type = ValueType::RealList,
               .unit = "m",
               .range = Range::closed(0, 1e3),
               .doc = "Depth table: axial positions from the section inlet (strictly increasing; "
                      "H held constant outside, linear between).",
               .optional = true},
              {.key = "plug_geometry.channel_depth_value",
               .type = ValueType::RealList,
               .unit = "m",
               .range = Range::open_closed(0, 10),
               .doc = "Depth table: H at each channel_depth_position.",
               .optional = true},
              {"plug_geometry.lead", ValueType::Real, "m", std::nullopt, Range::open_closed(0, 10),
               "Lead L: axial advance of a flight per turn."},
              {"plug_geometry.flight_width", ValueType::Real, "m", std::nullopt,
               Range::closed(0, 10), "Flight width e, normal to the flight."},
              {"plug_geometry.flights", ValueType::Integer, "", std::int64_t{1},
               Range::closed(1, 16), "Number of flights p."},
              {"plug_geometry.length", ValueType::Real, "m", std::nullopt,
               Range::open_closed(0, 1e3), "Axial length of the solid-plug section."},
          },
      .checks = {check_depth},
  };
}

}  // namespace fz::coupling
