// Constant directional torque (Ai, Chen, Rotter & Ooi, Powder Technol. 206 (2011) 269, their model
// type A): a torque of fixed magnitude mu_r R_r F_n against the relative rolling,
// M = -mu_r R_r F_n w_r / |w_r|. It has no rest state of its own: taken literally the torque flips
// with the sign of w_r every step near rest (the chatter Ai et al. describe).
//
// Regularisation used here: below the rolling speed w_0 = mu_r R_r F_n dt / (kappa I_r) the torque
// falls linearly to zero, M = -min(mu_r R_r F_n, kappa I_r |w_r| / dt) w_r / |w_r|, with I_r the
// reduced moment of inertia of the pair (I_i on a wall) and kappa = 0.1. In the linear part one
// step takes away at most kappa of a contact's relative rolling: a pellet with up to 1 / kappa = 10
// such contacts is slowed monotonically, never reversed, so nothing chatters. The price is a creep:
// a load that the cap would hold makes the contact roll at the speed where kappa I_r |w_r| / dt
// balances it (on an incline below tan theta = mu_r, v = 2.5 g sin(theta) dt / kappa for a solid
// sphere: 0.8 mm/s at the pour's step of 2.1e-5 s and tan theta = 0.15). Use the spring model
// (epsd) where a bed must stand still.
#pragma once
#include <algorithm>
#include <array>

#include "dem/contact/rolling_state.hpp"

namespace fz::dem {

struct RollingCdt {
  struct Params {
    Real kappa = 0.1;  // fraction of the relative rolling one step may take away (see above)
  };
  struct History {  // none: the torque depends on the present motion only
    static constexpr std::array<const char*, 0> fields{};
    std::array<Real, 0> save() const { return {}; }
    void load(const Real*) {}
  };

  Params p;

  static constexpr bool active = true;
  static constexpr const char* name = "cdt";

  // Torque on i [N m] (the other body gets its opposite).
  Vec3 torque(const RollingState& s, History&, Real dt) const {
    const Vec3 wr = rolling_velocity(s);
    const Real w = wr.norm();
    if (!(w > 0)) return Vec3::Zero();
    const Real cap = s.mu_r * s.r_eff * s.normal;  // Ai et al. 2011, model A
    const Real mag = std::min(cap, p.kappa * s.inertia * w / dt);
    return -wr * (mag / w);
  }
};

}  // namespace fz::dem
