// [[walls]]: the static walls (plane, inside and outside of a cylinder), one table
// per wall.
#include <fmt/format.h>

#include "app/config/case.hpp"
#include "app/config/case_config.hpp"
#include "app/config/schema.hpp"

namespace fz::coupling {

// A plane's normal and a cylinder's axis must be non-zero vectors.
static void check_directions(const Case& c, std::vector<std::string>& errors) {
  for (std::size_t i = 0; i < c.count("walls"); ++i) {
    const std::string base = fmt::format("walls[{}].", i);
    const std::string key = base + (c.text(base + "type") == "plane" ? "normal" : "axis");
    const auto v = c.vec3(key);
    if (v.norm() == 0.0)
      errors.push_back(fmt::format("{}: {} = [{}, {}, {}] must be non-zero", c.where(key), key,
                                   v[0], v[1], v[2]));
  }
}

SectionSpec walls_section() {
  const Condition plane{"type", {"plane"}};
  const Condition cylinder{"type", {"cylinder_inside", "cylinder_outside"}};
  return {
      .name = "walls",
      .array = true,
      .doc = "Static walls, one [[walls]] table each.",
      .keys =
          {
              {"walls[].type", ValueType::String, "-", std::nullopt,
               Range::one_of({"plane", "cylinder_inside", "cylinder_outside"}),
               "Wall shape: a plane, or the inside or outside surface of an infinite cylinder."},
              {"walls[].point", ValueType::RealVector3, "m", std::nullopt, Range::any(),
               "A point on the plane, or on the cylinder's axis."},
              {"walls[].normal", ValueType::RealVector3, "", std::nullopt, Range::any(),
               "Plane normal, pointing into the domain (non-zero; normalised on use).", plane},
              {"walls[].axis", ValueType::RealVector3, "", std::nullopt, Range::any(),
               "Cylinder axis direction (non-zero; normalised on use).", cylinder},
              {"walls[].radius", ValueType::Real, "m", std::nullopt, Range::above(0),
               "Cylinder radius.", cylinder},
              {"walls[].friction", ValueType::Real, "", 0.29, Range::closed(0, 10),
               "Particle-wall Coulomb friction coefficient mu."},
              {"walls[].name", ValueType::String, "-", std::string("wall<i>"), Range::any(),
               "Name in the outputs (reaction force and torque); default wall0, wall1, ..."},
          },
      .checks = {check_directions},
  };
}

std::vector<WallConfig> read_walls(const Case& c) {
  std::vector<WallConfig> out;
  for (std::size_t i = 0; i < c.count("walls"); ++i) {
    const std::string at = fmt::format("walls[{}].", i);
    WallConfig w;
    const std::string type = c.text(at + "type");
    w.type = type == "plane"             ? WallConfig::Type::plane
             : type == "cylinder_inside" ? WallConfig::Type::cylinder_inside
                                         : WallConfig::Type::cylinder_outside;  // one_of
    w.name = c.text(at + "name");
    w.friction = c.real(at + "friction");
    w.point = c.vec3(at + "point");
    if (w.type == WallConfig::Type::plane) {
      w.normal = c.vec3(at + "normal");
    } else {
      w.axis = c.vec3(at + "axis");
      w.radius = c.real(at + "radius");
    }
    out.push_back(w);
  }
  return out;
}

}  // namespace fz::coupling
