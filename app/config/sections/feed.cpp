// [feed]: how the hopper is fed: pellets inserted at random, non-overlapping positions in a layer
// at the top of the throat, at a rate per 90 degrees of screw rotation (the seed's form), at a
// mass rate, or to keep the hopper filled to a level; in batches every interval_steps steps.
#include "app/config/schema.hpp"

namespace fz::coupling {

SectionSpec feed_section() {
  using V = std::vector<double>;
  const Condition quarter{"mode", {"per_quarter_turn"}};
  const Condition mass{"mode", {"mass_rate"}};
  const Condition level{"mode", {"level"}};
  return {
      .name = "feed",
      .optional = true,
      .doc = "Hopper feed (needs [hopper]). The pellets' size and density are [particles]'; "
             "particles.count is the total the feed inserts, after which it stops.",
      .keys =
          {
              {"feed.mode", ValueType::String, "-", std::string("per_quarter_turn"),
               Range::one_of({"per_quarter_turn", "mass_rate", "level"}),
               "per_quarter_turn: a number of pellets per 90 degrees of screw rotation (the "
               "seed's form); mass_rate: kg/h against time; level: keep the throat filled up to "
               "a height."},
              {"feed.per_quarter_turn", ValueType::Real, "", std::nullopt, Range::above(0),
               "Pellets inserted per 90 degrees of screw rotation (seed: 840).", quarter},
              {"feed.mass_rate", ValueType::Real, "kg/h", std::nullopt, Range::above(0),
               "Mass fed per hour (from the mean pellet mass of the size distribution).", mass},
              {"feed.level", ValueType::Real, "m", std::nullopt, Range::above(0),
               "Fill level to keep, as a height above the top of the barrel (at most "
               "hopper.height).",
               level},
              {"feed.layer_height", ValueType::Real, "", 4.0, Range::above(1),
               "Height of the insertion layer in pellet diameters: at the top of the throat, or "
               "just below feed.level."},
              {"feed.interval_steps", ValueType::Integer, "", std::int64_t{500},
               Range::at_least(1),
               "Steps between insertion batches (each batch rebuilds the neighbour lists)."},
              {"feed.velocity", ValueType::RealVector3, "m/s", V{0.0, 0.0, -0.5}, Range::any(),
               "Velocity of each inserted pellet (downwards, so the layer clears between "
               "batches)."},
              {"feed.max_attempts", ValueType::Integer, "", std::int64_t{200}, Range::at_least(1),
               "Random placement attempts per pellet; pellets that find no room are carried "
               "over to the next batch (reported as feed_backlog)."},
          },
  };
}

}  // namespace fz::coupling
