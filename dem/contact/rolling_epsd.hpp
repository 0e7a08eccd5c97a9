// Elastic–plastic rolling spring (the EPSD model of Ai, Chen, Rotter & Ooi, Powder Technol. 206
// (2011) 269, their model type C, without its viscous part: the variant LIGGGHTS calls epsd2):
// the relative rolling of the two bodies winds a torsion spring, M += -k_r dtheta_r, and the spring
// torque is capped at the full mobilisation torque M_m = mu_r R_r F_n, beyond which the contact
// rolls at constant resisting torque (plastic). Unlike a constant torque it holds a resting contact
// still: a heap can stand on it.
//
// Stiffness k_r = 2.25 k_n mu_r^2 R_r^2 (Ai et al. 2011, their choice for 3D, after Iwashita & Oda
// 1998). Why it is safe for the time step: the fastest rolling oscillation is a sphere of mass m on
// a wall rotating about its centre (I = 0.4 m R^2), omega_r^2 = k_r / I = 5.625 mu_r^2 k_n / m, so
// omega_r / omega_n = 2.37 mu_r against the normal spring k_n on the same sphere: below the normal
// frequency for mu_r < 0.42, and the time step (a small fraction of the stiff contact time)
// resolves it for any mu_r <= 1 (rolling_frequency() reports it to the step check). The rolling
// angle at full mobilisation is M_m / k_r = F_n / (2.25 k_n mu_r R_r): the overlap over 2.25 mu_r
// R_r for a linear spring, a fraction of a degree for pellets.
//
// Energy: the spring stores |M|^2 / (2 k_r) with k_r fixed per contact (k_n is the law's loading
// stiffness, constant), so winding and unwinding return what they took; the cap and the projection
// onto a turning tangent plane (magnitude kept) never add to it. The spring is advanced with the
// half-step angular velocities (as the tangential spring, seed eq 7).
#pragma once
#include <array>
#include <cmath>

#include "dem/contact/rolling_state.hpp"

namespace fz::dem {

struct RollingEpsd {
  struct Params {
    Real k_n = 375;      // normal (loading) stiffness of the contact law [N/m]
    Real factor = 2.25;  // k_r / (k_n mu_r^2 R_r^2), Ai et al. 2011
  };
  struct History {
    Vec3 m = Vec3::Zero();  // rolling spring torque on i [N m]

    static constexpr std::array<const char*, 3> fields{"roll_mx", "roll_my", "roll_mz"};
    std::array<Real, 3> save() const { return {m.x(), m.y(), m.z()}; }
    void load(const Real* a) { m = Vec3(a[0], a[1], a[2]); }
  };

  Params p;

  static constexpr bool active = true;
  static constexpr const char* name = "epsd";

  Real stiffness(const RollingState& s) const {
    return p.factor * p.k_n * s.mu_r * s.mu_r * s.r_eff * s.r_eff;  // Ai et al. 2011
  }

  // Torque on i [N m] (the other body gets its opposite).
  Vec3 torque(const RollingState& s, History& h, Real dt) const {
    // Stored torque rotated onto the current tangent plane, magnitude kept.
    Vec3 m = h.m - s.n * s.n.dot(h.m);
    const Real mp = m.norm();
    if (mp > 0) m *= h.m.norm() / mp;
    m -= stiffness(s) * dt * rolling_velocity(s);  // dtheta_r = w_rel,t dt
    const Real cap = s.mu_r * s.r_eff * s.normal;  // full mobilisation, M_m = mu_r R_r F_n
    const Real mm = m.norm();
    if (mm > cap) m *= cap / mm;  // mm > cap >= 0: no division by zero
    h.m = m;
    return m;
  }
};

}  // namespace fz::dem
