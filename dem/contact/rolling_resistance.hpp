// Rolling resistance: a torque a contact adds against the relative rolling of the two bodies, the
// usual stand-in for the shape of pellets that are not spheres (they do not roll freely). It is a
// component beside the contact law, not a law of its own: the force loop evaluates the law, then
// the rolling model with the law's normal force. One model serves pair and wall contacts.
// A new model is one header (a value type with History, torque, name) plus one row in the table of
// rolling_resistance.cpp. `NoRolling` is the default: the force loop compiles without any rolling
// code and the contact histories keep their size, so runs without rolling resistance are unchanged
// bit for bit and cost nothing more.
#pragma once
#include <array>
#include <span>
#include <string_view>
#include <variant>

#include "dem/contact/rolling_cdt.hpp"
#include "dem/contact/rolling_epsd.hpp"
#include "dem/contact/rolling_state.hpp"

namespace fz::dem {

struct NoRolling {
  struct History {
    static constexpr std::array<const char*, 0> fields{};
    std::array<Real, 0> save() const { return {}; }
    void load(const Real*) {}
  };
  static constexpr bool active = false;
  static constexpr const char* name = "none";
};

using RollingModel = std::variant<NoRolling, RollingEpsd, RollingCdt>;

// What every rolling model is built from: the contact law's normal stiffness (k1 of Walton–Braun,
// k of the linear law) for the rolling spring.
struct RollingInputs {
  Real normal_stiffness = 375;  // [N/m]
};

struct RollingEntry {
  std::string_view name;
  std::string_view doc;
  RollingModel (*make)(const RollingInputs&);
};

std::span<const RollingEntry> rolling_table();
const RollingEntry* find_rolling(std::string_view name);  // nullptr if unknown

// Angular frequency [rad/s] of the fastest rolling oscillation the model allows for spheres of
// mass >= `mass` and rolling friction coefficients <= mu_r_max: the time step must resolve it as
// it resolves the normal spring. 0 for models without a spring.
Real rolling_frequency(const RollingModel& model, Real mu_r_max, Real mass);

}  // namespace fz::dem
