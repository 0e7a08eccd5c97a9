// [plug_friction]: plug–barrel and plug–screw friction coefficients, each a constant, a table
// against axial position, or a table against temperature (with a temperature profile T(l)).
#include <fmt/format.h>

#include "app/config/schema.hpp"
#include "app/config/sections/plug_checks.hpp"

namespace fz::coupling {

static void check_friction(const Case& c, std::vector<std::string>& errors) {
  const std::size_t before = errors.size();
  for (const char* key : {"plug_friction.barrel", "plug_friction.screw"})
    plug_checks::check_constant_or_table(c, errors, "plug_friction", key,
                                         {"position", "temperature"});
  if (errors.size() != before) return;
  const bool by_T =
      c.has("plug_friction.barrel_temperature") || c.has("plug_friction.screw_temperature");
  const bool profile = c.has("plug_friction.temperature_profile") ||
                       c.has("plug_friction.temperature_profile_value") ||
                       c.has("plug_friction.temperature_profile_position");
  if (by_T) {
    plug_checks::check_constant_or_table(c, errors, "plug_friction",
                                         "plug_friction.temperature_profile", {"position"});
  } else if (profile) {
    const std::string key = c.has("plug_friction.temperature_profile")
                                ? "plug_friction.temperature_profile"
                            : c.has("plug_friction.temperature_profile_value")
                                ? "plug_friction.temperature_profile_value"
                                : "plug_friction.temperature_profile_position";
    errors.push_back(
        fmt::format("{}: {} is given but no friction is a table against "
                    "temperature (barrel_temperature or screw_temperature)",
                    c.where(key), key));
  }
}

// The keys of one coefficient: constant, or _value against _position or _temperature.
static void add_coefficient(std::vector<KeySpec>& keys, const std::string& name,
                            const std::string& what, const std::string& symbol) {
  const std::string k = "plug_friction." + name;
  keys.push_back({.key = k,
                  .type = ValueType::Real,
                  .unit = "",
                  .range = Range::closed(0, 10),
                  .doc = "Constant " + what + ". Or give " + name + "_value against " + name +
                         "_position or " + name + "_temperature.",
                  .optional = true});
  keys.push_back({.key = k + "_position",
                  .type = ValueType::RealList,
                  .unit = "m",
                  .range = Range::closed(0, 1e3),
                  .doc = "Table of " + name +
                         "_value against axial position (strictly "
                         "increasing; linear between, constant outside).",
                  .optional = true});
  keys.push_back({.key = k + "_temperature",
                  .type = ValueType::RealList,
                  .unit = "K",
                  .range = Range::closed(0, 1e4),
                  .doc = "Table of " + name +
                         "_value against temperature (strictly increasing); "
                         "needs temperature_profile.",
                  .optional = true});
  keys.push_back(
      {.key = k + "_value",
       .type = ValueType::RealList,
       .unit = "",
       .range = Range::closed(0, 10),
       .doc = "Table: " + symbol + " at each " + name + "_position or " + name + "_temperature.",
       .optional = true});
}

SectionSpec plug_friction_section() {
  std::vector<KeySpec> keys;
  add_coefficient(keys, "barrel",
                  "plug–barrel friction coefficient f_b (> 0 everywhere: f_b = 0 cannot drive "
                  "the plug)",
                  "f_b");
  add_coefficient(keys, "screw",
                  "plug–screw friction coefficient f_s, root and flight flanks (f_s < "
                  "cot(thetabar), else the flights lock)",
                  "f_s");
  keys.push_back({.key = "plug_friction.temperature_profile",
                  .type = ValueType::Real,
                  .unit = "K",
                  .range = Range::open_closed(0, 1e4),
                  .doc = "Constant temperature of the plug, for friction tables against "
                         "temperature. Or give temperature_profile_position and _value.",
                  .optional = true});
  keys.push_back({.key = "plug_friction.temperature_profile_position",
                  .type = ValueType::RealList,
                  .unit = "m",
                  .range = Range::closed(0, 1e3),
                  .doc = "Temperature profile: axial positions (strictly increasing).",
                  .optional = true});
  keys.push_back({.key = "plug_friction.temperature_profile_value",
                  .type = ValueType::RealList,
                  .unit = "K",
                  .range = Range::open_closed(0, 1e4),
                  .doc = "Temperature profile: T at each temperature_profile_position.",
                  .optional = true});
  return {
      .name = "plug_friction",
      .optional = true,
      .doc = "Friction coefficients of the plug on the barrel and on the screw.",
      .keys = std::move(keys),
      .checks = {check_friction},
  };
}

}  // namespace fz::coupling
