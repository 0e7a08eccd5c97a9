// The registration table of rolling-resistance models and the rolling frequency the time step must
// resolve.
#include "dem/contact/rolling_resistance.hpp"

#include <cmath>

namespace fz::dem {

namespace {
RollingModel make_epsd(const RollingInputs& in) {
  RollingEpsd m;
  m.p.k_n = in.normal_stiffness;
  return m;
}
RollingModel make_cdt(const RollingInputs&) { return RollingCdt{}; }

constexpr std::array<RollingEntry, 2> table{{
    {"epsd",
     "elastic-plastic rolling spring k_r = 2.25 k_n mu_r^2 R_r^2 capped at mu_r R_r F_n (Ai et al. "
     "2011, model C without damping; holds a resting bed still)",
     &make_epsd},
    {"cdt",
     "constant directional torque mu_r R_r F_n against the relative rolling (Ai et al. 2011, "
     "model A), ramped to zero below a rolling speed so it does not chatter (creeps under a load "
     "it would hold)",
     &make_cdt},
}};
}  // namespace

std::span<const RollingEntry> rolling_table() { return table; }

const RollingEntry* find_rolling(std::string_view name) {
  for (const auto& e : table)
    if (e.name == name) return &e;
  return nullptr;
}

Real rolling_frequency(const RollingModel& model, Real mu_r_max, Real mass) {
  const auto* epsd = std::get_if<RollingEpsd>(&model);
  if (!epsd || !(mass > 0)) return 0;
  // Fastest case: a sphere on a wall turning about its centre, k_r / I with I = 0.4 m R^2 (the
  // radius cancels; a pair of unequal spheres is bounded by its smaller one on a wall).
  return std::sqrt(epsd->p.factor * epsd->p.k_n * mu_r_max * mu_r_max / (0.4 * mass));
}

}  // namespace fz::dem
