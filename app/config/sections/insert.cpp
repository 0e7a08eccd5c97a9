// [insert]: the region the particles are inserted into, without overlaps, before step 0.
#include <fmt/format.h>

#include "app/config/case.hpp"
#include "app/config/case_config.hpp"
#include "app/config/schema.hpp"
#include "app/config/sections/pellet_source.hpp"

namespace fz::coupling {

// A box needs lo < hi in every component.
static void check_box(const Case& c, std::vector<std::string>& errors) {
  if (c.text("insert.shape") != "box") return;
  const auto lo = c.vec3("insert.lo");
  const auto hi = c.vec3("insert.hi");
  for (int i = 0; i < 3; ++i)
    if (!(lo[i] < hi[i])) {
      errors.push_back(fmt::format(
          "{}: insert.hi = [{}, {}, {}] must exceed insert.lo = [{}, {}, {}] in every component",
          c.where("insert.hi"), hi[0], hi[1], hi[2], lo[0], lo[1], lo[2]));
      return;
    }
}

SectionSpec insert_section() {
  const Condition box{"shape", {"box"}};
  const Condition cylinder{"shape", {"cylinder"}};
  return {
      .name = "insert",
      .optional = true,  // a plug-only case has no DEM; feedzone run demands it (dem_scene.cpp)
      .doc = "Where the particles are inserted (random positions without overlaps).",
      .keys =
          {
              {"insert.shape", ValueType::String, "-", std::string("box"),
               Range::one_of({"box", "cylinder"}), "Shape of the insertion region."},
              {"insert.lo", ValueType::RealVector3, "m", std::nullopt, Range::any(),
               "Lower corner of the box.", box},
              {"insert.hi", ValueType::RealVector3, "m", std::nullopt, Range::any(),
               "Upper corner of the box.", box},
              {"insert.center", ValueType::RealVector3, "m", std::nullopt, Range::any(),
               "Centre of the cylinder's bottom face (the cylinder's axis is z).", cylinder},
              {"insert.radius", ValueType::Real, "m", std::nullopt, Range::above(0),
               "Cylinder radius.", cylinder},
              {"insert.height", ValueType::Real, "m", std::nullopt, Range::above(0),
               "Cylinder height.", cylinder},
              {"insert.max_attempts", ValueType::Integer, "", std::int64_t{1000},
               Range::at_least(1),
               "Random placement attempts per particle before insertion fails."},
              {.key = "insert.mass_rate",
               .type = ValueType::Real,
               .unit = "kg/h",
               .range = Range::above(0),
               .doc = "A steady pour, as from a funnel: particles.count pellets inserted in the "
                      "region at this rate, in batches (absent: all at t = 0). The heap it "
                      "builds on a floor reports its angle of repose (`heap` in summary.json).",
               .optional = true},
              {"insert.interval_steps", ValueType::Integer, "", std::int64_t{200},
               Range::at_least(1),
               "Steps between the batches of a steady pour (insert.mass_rate)."},
          },
      .checks = {check_box, check_pellet_source, check_clump_placement},
  };
}

// The section as the application reads it (app/config/case_config.hpp).
InsertConfig read_insert(const Case& c) {
  InsertConfig r;
  r.shape = c.text("insert.shape") == "box" ? InsertConfig::Shape::box : InsertConfig::Shape::cylinder;
  if (r.shape == InsertConfig::Shape::box) {
    r.lo = c.vec3("insert.lo");
    r.hi = c.vec3("insert.hi");
  } else {
    r.center = c.vec3("insert.center");
    r.radius = c.real("insert.radius");
    r.height = c.real("insert.height");
  }
  r.max_attempts = static_cast<std::uint64_t>(c.integer("insert.max_attempts"));
  if (c.has("insert.mass_rate")) {
    r.mass_rate = c.real("insert.mass_rate");
    r.interval_steps = static_cast<std::uint64_t>(c.integer("insert.interval_steps"));
  }
  return r;
}

}  // namespace fz::coupling
