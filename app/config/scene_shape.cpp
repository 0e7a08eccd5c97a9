// The scene's shape from a case and from a checkpoint's stored case, and their differences
// (scene_shape.hpp).
#include "app/config/scene_shape.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "app/config/case_config.hpp"

namespace fz::coupling {

namespace {

// Every key of the shape with its member, in the order of the messages.
template <class F>
void each_key(F&& f) {
  f("barrel.diameter", &SceneShape::barrel_diameter);
  f("screw.channel_depth", &SceneShape::channel_depth);
  f("screw.lead", &SceneShape::lead);
  f("screw.flight_thickness", &SceneShape::flight_thickness);
  f("screw.flight_thickness_kind", &SceneShape::flight_thickness_kind);
  f("screw.flights", &SceneShape::flights);
  f("screw.length", &SceneShape::length);
  f("hopper.position", &SceneShape::hopper_position);
  f("hopper.length", &SceneShape::hopper_length);
  f("hopper.width", &SceneShape::hopper_width);
  f("hopper.height", &SceneShape::hopper_height);
}

}  // namespace

SceneShape scene_shape(const CaseConfig& k) {
  SceneShape s;
  if (k.barrel) s.barrel_diameter = k.barrel->diameter;
  if (k.screw) {
    s.channel_depth = k.screw->channel_depth;
    s.lead = k.screw->lead;
    s.flight_thickness = k.screw->flight_thickness;
    s.flight_thickness_kind =
        k.screw->flight_thickness_kind == fz::dem::FlightThickness::Normal ? "normal" : "axial";
    s.flights = k.screw->flights;
    s.length = k.screw->length;
  }
  if (k.hopper) {
    s.hopper_position = k.hopper->position;
    s.hopper_length = k.hopper->length;
    s.hopper_width = k.hopper->width;
    s.hopper_height = k.hopper->height;
  }
  return s;
}

std::optional<SceneShape> saved_scene_shape(const std::string& case_toml) {
  toml::table saved;
  try {
    saved = toml::parse(case_toml);
  } catch (const toml::parse_error&) {
    return std::nullopt;
  }
  SceneShape s;
  each_key([&](const char* key, auto member) {
    const auto node = saved.at_path(key);
    using T = typename std::remove_reference_t<decltype(s.*member)>::value_type;
    if (const auto v = node.template value<T>()) s.*member = *v;
  });
  return s;
}

std::vector<SceneDifference> scene_differences(const SceneShape& saved, const SceneShape& here) {
  std::vector<SceneDifference> out;
  each_key([&](const char* key, auto member) {
    const auto& a = saved.*member;
    const auto& b = here.*member;
    if (!a || !b) return;
    bool same;
    if constexpr (std::is_same_v<std::decay_t<decltype(*a)>, double>)
      same = std::abs(*b - *a) <= 1e-12 * std::max(std::abs(*b), std::abs(*a));
    else
      same = *a == *b;
    if (!same) out.push_back({key, fmt::format("{}", *a), fmt::format("{}", *b)});
  });
  return out;
}

}  // namespace fz::coupling
