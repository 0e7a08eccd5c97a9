// Linear spring-dashpot normal force with a Coulomb-capped tangential spring: the model LIGGGHTS
// calls `hooke/stiffness` + `tangential history` (tangential_damping off, limitForce on), kept for
// side-by-side comparison. The dashpot gives restitution e exactly for every pair mass:
// c = 2 beta sqrt(k m_eff), beta = -ln e / sqrt(pi^2 + ln^2 e) (e.g. Schwager & Pöschel 2007).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "dem/contact/contact_state.hpp"

namespace fz::dem {

struct LinearSpringDashpot {
  struct Params {
    Real k = 375;     // normal stiffness [N/m]
    Real beta = 0.0;  // damping ratio from the restitution, see above
    Real k_t = 375;   // tangential stiffness [N/m]
    bool no_attraction = true;  // clip the normal force at zero (LIGGGHTS limitForce on)
  };
  struct History {
    Vec3 t = Vec3::Zero();  // tangential spring force on i [N]

    static constexpr std::array<const char*, 3> fields{"t_x", "t_y", "t_z"};
    std::array<Real, 3> save() const { return {t.x(), t.y(), t.z()}; }
    void load(const Real* a) { t = Vec3(a[0], a[1], a[2]); }
  };

  Params p;

  static constexpr bool uses_mass = true;  // reads ContactState::m_eff
  static constexpr const char* name = "linear";
  Real stiffest() const { return std::max(p.k, p.k_t); }

  static Real beta_from_restitution(Real e) {
    const Real le = std::log(e);
    return -le / std::sqrt(std::numbers::pi * std::numbers::pi + le * le);
  }

  ContactResult evaluate(const ContactState& c, History& h, Real dt) const {
    const Real vn = c.n.dot(c.v_rel);  // normal relative velocity, < 0 while approaching
    const Real damp = 2.0 * p.beta * std::sqrt(p.k * c.m_eff);
    const Real fn_raw = p.k * c.overlap - damp * vn;
    const Real fn = p.no_attraction ? std::max(Real(0), fn_raw) : fn_raw;
    const Real limit = c.mu * std::abs(fn);

    // Spring rotated onto the current tangent plane with its magnitude kept, then loaded.
    Vec3 t = h.t - c.n * c.n.dot(h.t);
    const Real tp = t.norm();
    if (tp > 0) t *= h.t.norm() / tp;
    const Vec3 vt = c.v_rel - c.n * vn;
    t += p.k_t * dt * vt;
    const Real tm = t.norm();
    if (tm > limit) t *= tm > 0 ? limit / tm : 0.0;
    h.t = t;
    return {t - fn * c.n, t, fn};
  }
};

}  // namespace fz::dem
