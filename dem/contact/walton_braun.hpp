// Walton–Braun contact: hysteretic linear normal spring (loading k1, unloading/reloading k2) and
// Walton's history-dependent tangential force with Mindlin–Deresiewicz stiffness degradation.
// Sources: Walton & Braun, J. Rheol. 30 (1986) 949; seed paper eqs 1-10 (eq 1's labels are
// transposed in the seed; the form used here loads on k1 and unloads on k2 from the largest
// overlap, which is continuous at alpha_max and gives e_n = sqrt(k1/k2), seed eq 2).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>

#include "dem/contact/contact_state.hpp"
#include "dem/core/fast_cbrt.hpp"

namespace fz::dem {

struct WaltonBraun {
  struct Params {
    Real k1 = 375;        // loading stiffness [N/m]
    Real k2 = 1500;       // unloading/reloading stiffness [N/m], k2 = k1 / e^2 (seed eq 2)
    Real k_o = 375;       // initial tangential stiffness [N/m]
    Real gamma = 1. / 3;  // stiffness-degradation exponent (seed eq 4); 0 = linear spring
  };
  struct History {
    Vec3 t = Vec3::Zero();  // tangential force on i at the end of the last step [N]
    Real alpha_max = 0;     // largest overlap of this contact [m]
    Real t_star = 0;        // tangential force (along t) at the last slip reversal [N]
    Real fn_old = 0;        // normal force of the last step [N]
    int dir = 0;            // +1 loading, -1 unloading along t, 0 fresh

    // Checkpoint form: named values, exact round trip.
    static constexpr std::array<const char*, 7> fields{"t_x", "t_y", "t_z", "alpha_max",
                                                       "t_star", "fn_old", "dir"};
    std::array<Real, 7> save() const { return {t.x(), t.y(), t.z(), alpha_max, t_star, fn_old, Real(dir)}; }
    void load(const Real* a) {
      t = Vec3(a[0], a[1], a[2]);
      alpha_max = a[3];
      t_star = a[4];
      fn_old = a[5];
      dir = static_cast<int>(a[6]);
    }
  };

  Params p;

  static constexpr bool uses_mass = false;  // reads ContactState::m_eff
  static constexpr const char* name = "walton_braun";
  Real stiffest() const { return std::max(p.k1, p.k2); }

  // Normal force magnitude on the hysteresis loop (Walton & Braun 1986; MercuryDPM-style
  // branch-free form): F = max(0, min(k1 a, k2 (a - a0))), a0 = a_max (1 - k1/k2).
  Real normal_force(Real overlap, Real& alpha_max) const {
    alpha_max = std::max(alpha_max, overlap);
    const Real a0 = alpha_max * (1.0 - p.k1 / p.k2);
    return std::max(Real(0), std::min(p.k1 * overlap, p.k2 * (overlap - a0)));
  }

  [[gnu::always_inline]] inline ContactResult evaluate(const ContactState& c, History& h,
                                                       Real dt) const {
    const Real fn = normal_force(c.overlap, h.alpha_max);
    const Real limit = c.mu * fn;

    // Stored force rotated onto the current tangent plane, magnitude kept (seed eqs 8-9).
    Vec3 t_old = h.t - c.n * c.n.dot(h.t);
    const Real t_mag = h.t.norm();
    const Real t_proj = t_old.norm();
    if (h.fn_old > 0) h.t_star *= fn / h.fn_old;  // keep the mobilised fraction (Walton 1993)
    h.fn_old = fn;

    const Vec3 vt = c.v_rel - c.n * c.n.dot(c.v_rel);
    const Vec3 ds = vt * dt;  // relative surface displacement in the step (seed eq 7)

    Vec3 tdir;
    if (t_proj > 0) {
      tdir = t_old / t_proj;
      t_old = tdir * t_mag;
    } else {
      const Real dsn = ds.norm();
      if (dsn == 0 || limit == 0) {
        h.t.setZero();
        h.t_star = 0;
        h.dir = 0;
        return {-fn * c.n, Vec3::Zero(), fn};
      }
      tdir = ds / dsn;
      t_old.setZero();
    }
    const Real s_par = ds.dot(tdir);
    const Vec3 ds_par = s_par * tdir;  // seed eq 5
    const Vec3 ds_perp = ds - ds_par;  // seed eq 6
    const Real t_now = t_proj > 0 ? t_mag : 0.0;

    const int dir = s_par > 0 ? 1 : (s_par < 0 ? -1 : h.dir);
    if (h.dir != 0 && dir != h.dir) h.t_star = t_now;  // slip reversal: T* = current T
    h.dir = dir;

    // Effective parallel stiffness, seed eq 4 (bracket clipped to [0, 1]).
    Real kt = p.k_o;
    if (p.gamma > 0) {
      // Fraction of the friction capacity mobilised since the last reversal. When the normal
      // force grows while sliding, T* (scaled with F_n) reaches the new limit while T is still at
      // the old one: the contact sticks again with the full stiffness (fraction 0), it does not
      // stay frozen below mu F_n.
      const Real num = dir >= 0 ? t_now - h.t_star : h.t_star - t_now;
      const Real den = dir >= 0 ? limit - h.t_star : limit + h.t_star;
      Real frac = den > 0 ? num / den : (t_now >= limit ? 1.0 : 0.0);
      frac = std::clamp(frac, Real(0), Real(1));
      if (frac > 0) {
        const Real rest = 1.0 - frac;
        kt = p.k_o * (p.gamma == Real(1) / 3 ? fast_cbrt(rest) : std::pow(rest, p.gamma));
      }
    }
    Vec3 t_new = t_old + kt * ds_par + p.k_o * ds_perp;  // seed eq 3

    // The force reversed through zero along t: re-express the reversal point in the new direction.
    if (t_new.dot(tdir) < 0) {
      h.t_star = -h.t_star;
      h.dir = -h.dir;
    }
    const Real t_new_mag = t_new.norm();
    if (t_new_mag >= limit) {  // full sliding: Coulomb cap, T* at the limit
      t_new = t_new_mag > 0 ? Vec3(t_new * (limit / t_new_mag)) : Vec3::Zero();
      h.t_star = limit;
      h.dir = 1;
    }
    h.t = t_new;
    return {t_new - fn * c.n, t_new, fn};
  }
};

}  // namespace fz::dem
