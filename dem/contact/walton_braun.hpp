// Walton–Braun contact: hysteretic linear normal spring (loading k1, unloading/reloading k2) and
// Walton's history-dependent tangential force with Mindlin–Deresiewicz stiffness degradation.
// Sources: Walton & Braun, J. Rheol. 30 (1986) 949; seed paper eqs 1-10 (eq 1's labels are
// transposed in the seed; the form used here loads on k1 and unloads on k2 from the largest
// overlap, which is continuous at alpha_max and gives e_n = sqrt(k1/k2), seed eq 2).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>

#include "dem/contact/contact_batch.hpp"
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

  // evaluate() for every contact of a batch (contact_batch.hpp) in loops the compiler
  // vectorises: the same operations in the same order, each branch as a select of values both
  // sides computed (x * 1 is exact), the cube root of the degradation one contact after another
  // between the two vector passes. The history is in the batch's first lane_history working
  // arrays (gather, scatter); Isa is a tag of the object that instantiates it
  // (dem/contact/contact_lanes.hpp: one per instruction set).
  static constexpr std::size_t lane_history = 7;
  template <class Hist>
  static void gather(const ContactBatch& b, const Hist* hist) {
    Real *__restrict hx = b.work(0), *__restrict hy = b.work(1), *__restrict hz = b.work(2);
    Real *__restrict am = b.work(3), *__restrict ts = b.work(4), *__restrict fo = b.work(5);
    Real* __restrict hd = b.work(6);
    for (std::size_t m = 0; m < b.size; ++m) {
      const History& h = hist[b.slot[m]].law;
      hx[m] = h.t.x(), hy[m] = h.t.y(), hz[m] = h.t.z();
      am[m] = h.alpha_max, ts[m] = h.t_star, fo[m] = h.fn_old, hd[m] = h.dir;
    }
  }
  template <class Hist>
  static void scatter(const ContactBatch& b, Hist* hist) {
    const Real *__restrict hx = b.work(0), *__restrict hy = b.work(1), *__restrict hz = b.work(2);
    const Real *__restrict am = b.work(3), *__restrict ts = b.work(4), *__restrict fo = b.work(5);
    const Real* __restrict hd = b.work(6);
    for (std::size_t m = 0; m < b.size; ++m) {
      History& h = hist[b.slot[m]].law;
      h.t = Vec3(hx[m], hy[m], hz[m]);
      h.alpha_max = am[m], h.t_star = ts[m], h.fn_old = fo[m];
      h.dir = static_cast<int>(hd[m]);
    }
  }
  template <class Isa>
  void lanes(const ContactBatch& b, Real dt) const {
    const std::size_t n = b.size;
    const std::size_t nl = (n + kContactLanes - 1) / kContactLanes * kContactLanes;
    const Real k1 = p.k1, k2 = p.k2, k_o = p.k_o, mu = b.mu;
    const Real unload = 1.0 - p.k1 / p.k2;  // as in normal_force
    const bool degrade = p.gamma > 0, third = p.gamma == Real(1) / 3;
    // History, then what pass 1 hands pass 2.
    Real *__restrict hx = b.work(0), *__restrict hy = b.work(1), *__restrict hz = b.work(2);
    Real *__restrict am = b.work(3), *__restrict ts = b.work(4), *__restrict fo = b.work(5);
    Real* __restrict hd = b.work(6);
    Real *__restrict fn_ = b.work(7), *__restrict lim_ = b.work(8), *__restrict early_ = b.work(9);
    Real *__restrict tdx_ = b.work(10), *__restrict tdy_ = b.work(11), *__restrict tdz_ = b.work(12);
    Real *__restrict tox_ = b.work(13), *__restrict toy_ = b.work(14), *__restrict toz_ = b.work(15);
    Real *__restrict dpx_ = b.work(16), *__restrict dpy_ = b.work(17), *__restrict dpz_ = b.work(18);
    Real *__restrict dqx_ = b.work(19), *__restrict dqy_ = b.work(20), *__restrict dqz_ = b.work(21);
    Real *__restrict rest_ = b.work(22), *__restrict kt_ = b.work(23);
    for (std::size_t m = n; m < nl; ++m) hx[m] = hy[m] = hz[m] = am[m] = ts[m] = fo[m] = hd[m] = 0;
    const Real *__restrict nxa = b.nx, *__restrict nya = b.ny, *__restrict nza = b.nz;
    const Real *__restrict vxa = b.vx, *__restrict vya = b.vy, *__restrict vza = b.vz;
    const Real* __restrict ova = b.overlap;
    // Pass 1: up to the mobilised fraction.
#pragma omp simd
    for (std::size_t m = 0; m < nl; ++m) {
      const Real nx = nxa[m], ny = nya[m], nz = nza[m], ov = ova[m];
      const Real vx = vxa[m], vy = vya[m], vz = vza[m];
      Real tsm = ts[m], hdm = hd[m];  // one store each at the end: no conditional stores
      const Real amm = am[m] < ov ? ov : am[m];
      am[m] = amm;
      const Real a0 = amm * unload;
      const Real lo = k1 * ov, un = k2 * (ov - a0);
      const Real fmin = un < lo ? un : lo;
      const Real fn = Real(0) < fmin ? fmin : Real(0);
      const Real limit = mu * fn;
      const Real dn = (nx * hx[m] + ny * hy[m]) + nz * hz[m];
      const Real ox = hx[m] - nx * dn, oy = hy[m] - ny * dn, oz = hz[m] - nz * dn;
      const Real t_mag = std::sqrt((hx[m] * hx[m] + hy[m] * hy[m]) + hz[m] * hz[m]);
      const Real t_proj = std::sqrt((ox * ox + oy * oy) + oz * oz);
      const Real grow = fn / fo[m];  // divisions outside the selects: no branch in the lanes
      tsm = fo[m] > 0 ? tsm * grow : tsm;
      fo[m] = fn;
      const Real vn = (nx * vx + ny * vy) + nz * vz;
      const Real dsx = (vx - nx * vn) * dt, dsy = (vy - ny * vn) * dt, dsz = (vz - nz * vn) * dt;
      const bool proj = t_proj > 0;
      const Real dsn = std::sqrt((dsx * dsx + dsy * dsy) + dsz * dsz);
      const bool early = (!proj) & ((dsn == 0) | (limit == 0));
      const Real by = proj ? t_proj : dsn;
      const Real tdx = (proj ? ox : dsx) / by, tdy = (proj ? oy : dsy) / by,
                 tdz = (proj ? oz : dsz) / by;
      const Real s_par = (dsx * tdx + dsy * tdy) + dsz * tdz;
      const Real dpx = s_par * tdx, dpy = s_par * tdy, dpz = s_par * tdz;
      const Real t_now = proj ? t_mag : 0.0;
      const Real dir = s_par > 0 ? Real(1) : (s_par < 0 ? Real(-1) : hdm);
      tsm = (hdm != 0) & (dir != hdm) ? t_now : tsm;
      hdm = dir;
      ts[m] = tsm, hd[m] = hdm;
      const Real num = dir >= 0 ? t_now - tsm : tsm - t_now;
      const Real den = dir >= 0 ? limit - tsm : limit + tsm;
      const Real q = num / den;
      Real frac = den > 0 ? q : (t_now >= limit ? 1.0 : 0.0);
      frac = frac < 0 ? Real(0) : (Real(1) < frac ? Real(1) : frac);
      rest_[m] = frac > 0 ? 1.0 - frac : Real(-1);  // -1: the full k_o
      fn_[m] = fn, lim_[m] = limit, early_[m] = early ? Real(1) : Real(0);
      tdx_[m] = tdx, tdy_[m] = tdy, tdz_[m] = tdz;
      tox_[m] = proj ? tdx * t_mag : 0.0, toy_[m] = proj ? tdy * t_mag : 0.0;
      toz_[m] = proj ? tdz * t_mag : 0.0;
      dpx_[m] = dpx, dpy_[m] = dpy, dpz_[m] = dpz;
      dqx_[m] = dsx - dpx, dqy_[m] = dsy - dpy, dqz_[m] = dsz - dpz;
    }
    // The degraded stiffness, seed eq 4, contact by contact.
    for (std::size_t m = 0; m < nl; ++m)
      kt_[m] = !degrade || rest_[m] < 0 ? k_o
                            : k_o * (third ? fast_cbrt(rest_[m]) : std::pow(rest_[m], p.gamma));
    Real *__restrict fxa = b.fx, *__restrict fya = b.fy, *__restrict fza = b.fz;
    Real *__restrict txa = b.tx, *__restrict tya = b.ty, *__restrict tza = b.tz;
    Real* __restrict fna = b.fn;
    // Pass 2: the new tangential force, its reversal and its Coulomb cap.
#pragma omp simd
    for (std::size_t m = 0; m < nl; ++m) {
      const Real nx = nxa[m], ny = nya[m], nz = nza[m], fn = fn_[m], limit = lim_[m];
      Real tx = (tox_[m] + kt_[m] * dpx_[m]) + k_o * dqx_[m];
      Real ty = (toy_[m] + kt_[m] * dpy_[m]) + k_o * dqy_[m];
      Real tz = (toz_[m] + kt_[m] * dpz_[m]) + k_o * dqz_[m];
      Real tsm = ts[m], hdm = hd[m];
      const bool back = (tx * tdx_[m] + ty * tdy_[m]) + tz * tdz_[m] < 0;
      tsm = back ? -tsm : tsm;
      hdm = back ? -hdm : hdm;
      const Real tm = std::sqrt((tx * tx + ty * ty) + tz * tz);
      const bool slide = tm >= limit;
      const Real cap = slide ? limit / tm : Real(1);
      const bool zero = slide & !(tm > 0);  // Vec3::Zero(), not t * 0
      tx = zero ? Real(0) : tx * cap, ty = zero ? Real(0) : ty * cap;
      tz = zero ? Real(0) : tz * cap;
      tsm = slide ? limit : tsm;
      hdm = slide ? Real(1) : hdm;
      const bool early = early_[m] != 0;
      tx = early ? Real(0) : tx, ty = early ? Real(0) : ty, tz = early ? Real(0) : tz;
      ts[m] = early ? Real(0) : tsm;
      hd[m] = early ? Real(0) : hdm;
      txa[m] = tx, tya[m] = ty, tza[m] = tz;
      hx[m] = tx, hy[m] = ty, hz[m] = tz;
      fxa[m] = early ? -fn * nx : tx - fn * nx;
      fya[m] = early ? -fn * ny : ty - fn * ny;
      fza[m] = early ? -fn * nz : tz - fn * nz;
      fna[m] = fn;
    }
  }
};

}  // namespace fz::dem
