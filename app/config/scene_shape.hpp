// The quantities that shape the walls a checkpoint's pellets and contacts sit against: the
// barrel, the screw's geometry and length, the hopper. A run from a checkpoint made in another
// scene would restore pellets inside walls (or contacts with walls that are not there), so a run
// from a checkpoint compares these with its own case, by key, before it restores
// (app/run/checkpointing.cpp). Friction, speed, feed and output may differ: that is what a run
// from a pre-fill is for.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace fz::coupling {

struct CaseConfig;

// Each value is absent where the case has no such key (no [hopper], a periodic screw's length).
struct SceneShape {
  std::optional<double> barrel_diameter;                 // barrel.diameter [m]
  std::optional<double> channel_depth, lead;             // screw.* [m]
  std::optional<double> flight_thickness;                // [m]
  std::optional<std::string> flight_thickness_kind;      // "normal" or "axial", as the schema names it
  std::optional<double> flights;                         // screw.flights
  std::optional<double> length;                          // screw.length [m]
  std::optional<double> hopper_position, hopper_length, hopper_width, hopper_height;  // [m]
};

SceneShape scene_shape(const CaseConfig& k);
// The same from a checkpoint's stored case (its resolved TOML, of any feedzone version): keys it
// lacks are absent; nullopt when the text is not TOML (a checkpoint not written by `feedzone run`).
std::optional<SceneShape> saved_scene_shape(const std::string& case_toml);

// One key on which two scenes differ: its name and the two values as the messages print them.
struct SceneDifference {
  std::string key, saved, here;
};
// The keys both shapes have whose values differ (numbers beyond a relative 1e-12), in the
// order barrel, screw, hopper.
std::vector<SceneDifference> scene_differences(const SceneShape& saved, const SceneShape& here);

}  // namespace fz::coupling
