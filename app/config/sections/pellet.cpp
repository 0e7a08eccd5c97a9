// [pellet]: the pellet's shape: a sphere (the default), or a rigid clump of overlapping spheres
// (dem/core/clump_shape.hpp) from a preset or from explicit member centres and radii, scaled to
// the volume (and so the mass) of a sphere of particles.diameter.
#include <fmt/format.h>

#include "app/config/case.hpp"
#include "app/config/case_config.hpp"
#include "app/config/schema.hpp"
#include "app/config/sections/pellet_source.hpp"

namespace fz::coupling {

namespace {

// The clump shape of unit scale as the keys give it; throws std::invalid_argument.
dem::ClumpShape shape_of(const Case& c) {
  const std::string& preset = c.text("pellet.preset");
  if (preset == "explicit") {
    if (!c.has("pellet.offsets") || !c.has("pellet.radii"))
      throw std::invalid_argument("preset = \"explicit\" needs pellet.offsets and pellet.radii");
    const auto xyz = c.reals("pellet.offsets");
    const auto r = c.reals("pellet.radii");
    if (xyz.size() != 3 * r.size())
      throw std::invalid_argument(fmt::format("pellet.offsets holds {} numbers, expected 3 per "
                                              "radius in pellet.radii ({})", xyz.size(), 3 * r.size()));
    if (r.size() < 2 || r.size() > 4)
      throw std::invalid_argument("pellet.radii: 2 to 4 member spheres");
    std::vector<dem::Vec3> centres;
    for (std::size_t k = 0; k < r.size(); ++k)
      centres.emplace_back(xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]);
    return dem::make_clump(centres, r);
  }
  const int n = static_cast<int>(c.integer("pellet.spheres"));
  const double aspect = c.real("pellet.aspect");
  return preset == "lentil" ? dem::lentil_clump(n, aspect) : dem::cylinder_clump(n, aspect);
}

void check_pellet(const Case& c, std::vector<std::string>& errors) {
  if (!c.declared("pellet") || c.text("pellet.shape") != "clump") return;
  const bool by_keys = c.text("pellet.preset") == "explicit";
  const std::string key = by_keys ? "pellet.radii" : "pellet.aspect";
  try {
    shape_of(c);
  } catch (const std::invalid_argument& e) {
    errors.push_back(fmt::format("{}: {}: {}", c.where(key), key, e.what()));
  }
}

}  // namespace

// Run by the sections read last, as check_pellet_source is ([pellet] is read before [initial],
// [fill], [hopper] and [screw], so its own check cannot see them).
void check_clump_placement(const Case& c, std::vector<std::string>& errors) {
  if (!c.declared("pellet") || c.text("pellet.shape") != "clump") return;
  const bool lattice = c.declared("fill") && c.text("fill.method") == "lattice";
  if (c.declared("screw") && !c.declared("hopper") && !lattice)
    errors.push_back(fmt::format("{}: pellet.shape = \"clump\" in a screw needs a [hopper] to "
                                 "feed it or fill.method = \"lattice\" (the random channel fill "
                                 "places spheres)",
                                 c.where("pellet.shape")));
  if (c.declared("fill") && !lattice)
    errors.push_back(fmt::format("{}: pellet.shape = \"clump\" fills a channel with "
                                 "fill.method = \"lattice\" only; the random fill places spheres",
                                 c.where("pellet.shape")));
  if (c.declared("initial"))
    errors.push_back(fmt::format(
        "{}: pellet.shape = \"clump\" is placed by [insert], [feed] or a lattice [fill]; "
        "[initial] places spheres",
        c.where("pellet.shape")));
}

SectionSpec pellet_section() {
  const Condition clump{"shape", {"clump"}};
  return {
      .name = "pellet",
      .optional = true,
      .doc = "Pellet shape: a sphere, or a rigid clump of 2 to 4 overlapping spheres of the same "
             "volume and mass (docs/pellet-shape.md).",
      .keys =
          {
              {"pellet.shape", ValueType::String, "-", std::string("sphere"),
               Range::one_of({"sphere", "clump"}),
               "sphere, or clump: a rigid body of overlapping spheres with the volume of a "
               "sphere of particles.diameter, inserted at random orientations ([insert], "
               "[feed])."},
              {"pellet.preset", ValueType::String, "-", std::string("lentil"),
               Range::one_of({"lentil", "cylinder", "explicit"}),
               "lentil: 3 or 4 spheres on a circle (an oblate pellet); cylinder: 2 to 4 spheres "
               "on a line (a prolate one); explicit: pellet.offsets and pellet.radii.",
               clump},
              {"pellet.spheres", ValueType::Integer, "", std::int64_t{3}, Range::closed(2, 4),
               "Member spheres of a preset (lentil: 3 or 4; cylinder: 2 to 4).", clump},
              {"pellet.aspect", ValueType::Real, "", 0.6, Range::closed(0.5, 3),
               "Preset aspect ratio: lentil thickness / diameter in [0.5, 0.95]; cylinder "
               "length / diameter in [1.05, min(3, 0.95 n + 0.05)] for n spheres.",
               clump},
              {.key = "pellet.offsets",
               .type = ValueType::RealList,
               .unit = "",
               .range = Range::any(),
               .doc = "Explicit clump: member centres x1 y1 z1 x2 y2 z2 ... (any length unit; "
                      "the clump is scaled to the pellet's volume).",
               .only_when = clump,
               .optional = true},
              {.key = "pellet.radii",
               .type = ValueType::RealList,
               .unit = "",
               .range = Range::above(0),
               .doc = "Explicit clump: member radii (2 to 4; the unit of pellet.offsets); the "
                      "spheres must overlap into one body.",
               .only_when = clump,
               .optional = true},
          },
      .checks = {check_pellet},
  };
}

// The section as the application reads it (app/config/case_config.hpp).
PelletConfig read_pellet(const Case& c) {
  PelletConfig p;
  if (c.text("pellet.shape") == "clump") p.clump = shape_of(c);
  return p;
}

}  // namespace fz::coupling
