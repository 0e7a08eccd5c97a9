// Exact closest point of a helical flight (see helical_flight.hpp for frame and conventions).
//
// Derivation (flank helicoid, one turn)
// -------------------------------------
// A flank is S(r, θ) = (x_f0 + b (θ − α), r cos θ, r sin θ), r ∈ [R_r, R_b], where α is the query's
// own angle and x_f0 the flank's axial position at θ = α (the seed's eq. 11 with R free and the
// helix advancing along our x; P there = our lead L, so P/2π = b). With t = θ − α, u = p_x − x_f0
// and ρ the query's distance from the axis, the squared distance is
//     D(r, t) = (u − b t)² + ρ² + r² − 2 r ρ cos t.
// ∂D/∂r = 0 gives r*(t) = ρ cos t, clamped to [R_r, R_b] (the clamped cases ARE the crest and root
// edges, the helices r = R_b and r = R_r). D is a convex quadratic in r, so g(t) = ½ min_r D is C¹
// and we minimise it over the helix parameter t alone:
//     g'(t)  = −b (u − b t) + r ρ sin t                      (both branches)
//     g''(t) = b² + ρ² cos 2t  (r = ρ cos t inside)   or   b² + R ρ cos t  (r clamped to R)
// by Newton with a sign-change bracket and bisection fall-back, the window t ∈ [−π, π] (one turn;
// the others are other candidates) intersected with the axial extent (the t-bound cases are the
// radial edges where the flank meets an end cap). Initial guess: the foot on the tangent plane,
// linearising sin t ≈ t: t0 = u b / (b² + r_c ρ), r_c = clamp(ρ, R_r, R_b).
//
// Which turns: at the query's angle the flank surfaces (both sides, all starts, all turns) sit at
// x = base_σ + k P (P = L/n). They are visited outwards from p in both directions and a turn is
// skipped once a lower bound on its distance reaches the best distance found: with
// ρ² + r² − 2 r ρ cos t ≥ ρ² sin² t ≥ (2ρ t/π)² for |t| ≤ π/2, ≥ ρ² for |t| > π/2, and
// |u − b t| ≥ |u| − L/2 on the window,
//     D ≥ min( u² k² / (b² + k²), ρ² + (|u| − L/2)₊² ),  k = 2ρ/π,  and  D ≥ (|u| − L/2)₊² + Δr²
// (Δr = distance of ρ from [R_r, R_b]). Crest (cylinder r = R_b between the flanks: the radial
// projection when it lands on the crest, its boundary being the crest edges above) and end caps
// (annular sector in x = x0 or x1: the in-plane projection with r clamped when the query's angle is
// inside the sector; otherwise the nearest point is on a radial edge, already a flank t-bound case)
// are closed-form.
//
// Seed approximation and its error (in place of the seed's eqs 12–18, which are garbled in print)
// ------------------------------------------------------------------------------------------
// Replacing sin t by t in D with r = ρ cos t gives min_t (u − b t)² + ρ² t² = u² ρ² / (b² + ρ²),
// i.e. ĝ = u cos φ(ρ), tan φ = b/ρ: the distance to the plane tangent to the flank at (ρ, α).
// Since sin² t ≤ t², ĝ ≥ d: the approximation overstates gaps (understates overlaps). Expanding
// sin² t = t² − t⁴/3 + O(t⁶) at t* = u b/(b² + ρ²):  ĝ² − d² ≈ ρ² t*⁴ / 3, hence
//     ĝ − d ≈ ĝ³ sin⁴ φ / (6 ρ²)        (relative error (ĝ/ρ)² sin⁴φ / 6, O((r_p/R)²)).
// For 3 mm pellets (ĝ ≤ 1.5 mm) at the Table 2 root (ρ = 15.24 mm, φ = 27.9°) this is ≈ 0.12 µm.
#include "dem/walls/helical_flight.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace fz::dem {
namespace {
constexpr Real kPi = std::numbers::pi_v<Real>;
constexpr Real kInf = std::numeric_limits<Real>::infinity();

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("HelicalFlight: ") + what);
}
}  // namespace

struct HelicalFlight::Best {
  Real d2 = kInf;
  Vec3 q = Vec3::Zero();
  Vec3 face_normal = Vec3::Zero();  // outward unit normal of the solid, set for face hits
  bool face = false;
  int patch = 0;
  void offer(Real d2_, const Vec3& q_, bool face_, const Vec3& n_, int patch_) {
    if (d2_ < d2) {
      d2 = d2_;
      q = q_;
      face = face_;
      face_normal = n_;
      patch = patch_;
    }
  }
};

HelicalFlight::HelicalFlight(const HelicalFlightParams& prm) : params_(prm) {
  require(prm.root_radius > 0, "root_radius must be > 0");
  require(prm.barrel_radius > prm.root_radius, "barrel_radius must exceed root_radius");
  require(prm.tip_clearance >= 0 && prm.barrel_radius - prm.tip_clearance > prm.root_radius,
          "tip_clearance must be >= 0 and leave the tip above the root");
  require(prm.lead > 0, "lead must be > 0");
  require(prm.thickness > 0, "thickness must be > 0");
  require(prm.starts >= 1, "starts must be >= 1");
  require(prm.x1 > prm.x0, "x1 must exceed x0");
  require(std::isfinite(prm.x0) && std::isfinite(prm.x1), "x0, x1 must be finite");
  Rr_ = prm.root_radius;
  Rb_ = prm.barrel_radius - prm.tip_clearance;
  L_ = prm.lead;
  b_ = L_ / (2 * kPi);
  P_ = L_ / prm.starts;
  x0_ = prm.x0;
  x1_ = prm.x1;
  theta0_ = prm.start_angle;
  if (prm.thickness_kind == FlightThickness::Axial) {
    a_ = prm.thickness;
  } else {
    const Real rref =
        prm.thickness_ref_radius > 0 ? prm.thickness_ref_radius : 0.5 * (Rr_ + prm.barrel_radius);
    // a cos φ(R_ref) = e, cos φ = R_ref / sqrt(R_ref² + b²).
    a_ = prm.thickness * std::sqrt(rref * rref + b_ * b_) / rref;
  }
  require(a_ < P_, "thickness too large: the axial flight thickness must be below lead/starts");
}

Real HelicalFlight::helix_angle(Real r) const { return std::atan2(b_, r); }
Real HelicalFlight::normal_thickness_at(Real r) const { return a_ * r / std::hypot(r, b_); }

Real HelicalFlight::band_offset(Real px, Real alpha) const {
  const Real w = px - (x0_ + b_ * (alpha - theta0_));
  return w - P_ * std::floor(w / P_ + 0.5);
}

bool HelicalFlight::inside(const Vec3& p) const {
  const Real rho = std::hypot(p.y(), p.z());
  if (rho < Rr_ || rho > Rb_ || p.x() < x0_ || p.x() > x1_) return false;
  return std::abs(band_offset(p.x(), std::atan2(p.z(), p.y()))) <= 0.5 * a_;
}

bool HelicalFlight::maybe_within(const Vec3& p, Real cutoff) const {
  const Real rho = std::hypot(p.y(), p.z());
  if (rho > Rb_ + cutoff || rho < Rr_ - cutoff) return false;
  if (p.x() < x0_ - cutoff || p.x() > x1_ + cutoff) return false;
  // Axial distance, at the query's own angle, to the nearest band of the endless flight; every
  // band point at angle α + t is then at least (δ − b|t|)₊ away axially, which with the angular
  // bound of the file comment gives dist ≥ min(δ k / sqrt(b² + k²), ρ), k = 2ρ/π.
  const Real delta = std::abs(band_offset(p.x(), std::atan2(p.z(), p.y()))) - 0.5 * a_;
  if (delta <= cutoff) return true;
  const Real k = 2 * rho / kPi;
  const Real lb = std::min(delta * k / std::sqrt(b_ * b_ + k * k), rho);
  return lb <= cutoff;
}

void HelicalFlight::flank_candidate(const Vec3& p, Real rho, Real ca, Real sa, int side, Real u,
                                    Best& best) const {
  const Real xf0 = p.x() - u;  // flank's axial position at the query's angle
  const Real tx0 = (x0_ - xf0) / b_, tx1 = (x1_ - xf0) / b_;
  const bool lo_is_extent = tx0 > -kPi, hi_is_extent = tx1 < kPi;
  const Real tlo = lo_is_extent ? tx0 : -kPi, thi = hi_is_extent ? tx1 : kPi;
  if (tlo > thi) return;

  const Real rc = std::clamp(rho, Rr_, Rb_);
  Real t = std::clamp(u * b_ / (b_ * b_ + rc * rho), tlo, thi);
  Real lo = tlo, hi = thi;
  bool lo_ok = false, hi_ok = false;
  Real r = rc;
  for (int it = 0; it < 60; ++it) {
    const Real ct = std::cos(t), st = std::sin(t);
    const Real ri = rho * ct;
    Real g2;
    if (ri > Rb_) {
      r = Rb_;
      g2 = b_ * b_ + Rb_ * rho * ct;
    } else if (ri < Rr_) {
      r = Rr_;
      g2 = b_ * b_ + Rr_ * rho * ct;
    } else {
      r = ri;
      g2 = b_ * b_ + rho * rho * (ct * ct - st * st);
    }
    const Real g1 = -b_ * (u - b_ * t) + r * rho * st;
    if (g1 == 0) break;
    if (g1 < 0) {
      if (t >= thi) break;  // KKT at the upper bound
      lo = t;
      lo_ok = true;
    } else {
      if (t <= tlo) break;  // KKT at the lower bound
      hi = t;
      hi_ok = true;
    }
    Real tn = g2 > 0 ? t - g1 / g2 : (g1 < 0 ? t + 0.5 : t - 0.5);
    if (tn <= lo) tn = lo_ok ? 0.5 * (lo + hi) : lo;
    if (tn >= hi) tn = hi_ok ? 0.5 * (lo + hi) : hi;
    const bool done = std::abs(tn - t) <= 1e-14 * (1 + std::abs(t));
    t = tn;
    if (done || hi - lo <= 1e-15) break;
  }
  // Final point (r from the same clamp at the final t).
  const Real ct = std::cos(t), st = std::sin(t);
  r = std::clamp(rho * ct, Rr_, Rb_);
  const Real cth = ca * ct - sa * st, sth = sa * ct + ca * st;  // cos, sin of α + t
  const Vec3 q(xf0 + b_ * t, r * cth, r * sth);
  const Real d2 = (p - q).squaredNorm();
  if (d2 >= best.d2) return;
  const bool at_extent = (lo_is_extent && t <= tlo) || (hi_is_extent && t >= thi);
  const bool push = side > 0;
  int patch;
  bool face = false;
  if (at_extent) {
    patch = kCapEdge;
  } else if (r >= Rb_) {
    patch = push ? kPushingCrestEdge : kTrailingCrestEdge;
  } else if (r <= Rr_) {
    patch = push ? kPushingRootEdge : kTrailingRootEdge;
  } else {
    patch = push ? kPushingFlank : kTrailingFlank;
    face = true;
  }
  // Flank normal ∝ S_r × S_θ = r e_x − b e_θ (pushing flank, facing +x); trailing flank: opposite.
  const Real inv = static_cast<Real>(side) / std::hypot(r, b_);
  const Vec3 n(r * inv, b_ * sth * inv, -b_ * cth * inv);
  best.offer(d2, q, face, n, patch);
}

namespace {
// Cylindrical coordinates of p about the x axis: radius, cos and sin of the angle (1, 0 on the
// axis), and the angle theta with y = r cos theta, z = r sin theta.
struct Polar {
  Real rho, ca, sa, alpha;
};
Polar polar(const Vec3& p) {
  const Real rho = std::hypot(p.y(), p.z());
  if (rho == 0) return {0, 1, 0, 0};
  return {rho, p.y() / rho, p.z() / rho, std::atan2(p.z(), p.y())};
}
}  // namespace

SurfacePoint HelicalFlight::closest_exact(const Vec3& p) const {
  const auto [rho, ca, sa, alpha] = polar(p);
  const Vec3 er(0, ca, sa);
  Best best;

  // Crest: radial projection when it lands between the flanks of a band.
  const bool axial_in = p.x() >= x0_ && p.x() <= x1_;
  const Real w = band_offset(p.x(), alpha);
  if (axial_in && std::abs(w) <= 0.5 * a_) {
    const Real d = rho - Rb_;
    best.offer(d * d, Vec3(p.x(), Rb_ * ca, Rb_ * sa), true, er, kCrest);
  }
  // End caps: in-plane projection, r clamped, when α lies in the cap's sector.
  for (int e = 0; e < 2; ++e) {
    const Real xe = e == 0 ? x0_ : x1_;
    if (std::abs(band_offset(xe, alpha)) > 0.5 * a_) continue;
    const Real rcl = std::clamp(rho, Rr_, Rb_);
    const Vec3 q(xe, rcl * ca, rcl * sa);
    const bool face = rcl == rho;
    best.offer((p - q).squaredNorm(), q, face, Vec3(e == 0 ? -1 : 1, 0, 0),
               face ? (e == 0 ? kStartCap : kEndCap) : kCapEdge);
  }

  // Flanks: visit turns outwards from p (4 directions: side × below/above), nearest first.
  const Real dr = rho < Rr_ ? Rr_ - rho : (rho > Rb_ ? rho - Rb_ : 0);
  const Real k = 2 * rho / kPi;
  const Real kk = k * k / (b_ * b_ + k * k);
  auto lower_bound2 = [&](Real u) {
    const Real ax = std::max<Real>(0, std::abs(u) - 0.5 * L_);
    const Real lb1 = std::min(u * u * kk, rho * rho + ax * ax);
    return std::max(lb1, ax * ax + dr * dr);
  };
  Real u0[4];
  int sides[4];
  for (int s = 0; s < 2; ++s) {
    const int side = s == 0 ? 1 : -1;
    const Real v = p.x() - (x0_ + b_ * (alpha - theta0_) + side * 0.5 * a_);
    const Real ub = v - P_ * std::floor(v / P_);  // ∈ [0, P): flank below (or at) p
    u0[2 * s] = ub;
    u0[2 * s + 1] = ub - P_;  // flank above p
    sides[2 * s] = sides[2 * s + 1] = side;
  }
  bool alive[4] = {true, true, true, true};
  for (int ring = 0; ring < 1000; ++ring) {
    Real us[4], lbs[4];
    int order[4];
    int na = 0;
    for (int c = 0; c < 4; ++c) {
      if (!alive[c]) continue;
      const bool below = (c % 2) == 0;
      const Real u = below ? u0[c] + ring * P_ : u0[c] - ring * P_;
      const Real xf0 = p.x() - u;
      // Beyond the extent in the outward direction: this and all further turns are absent.
      if ((below && xf0 + 0.5 * L_ < x0_) || (!below && xf0 - 0.5 * L_ > x1_)) {
        alive[c] = false;
        continue;
      }
      const Real lb = lower_bound2(u);
      if (lb >= best.d2) {
        alive[c] = false;
        continue;
      }
      us[c] = u;
      lbs[c] = lb;
      int j = na++;
      while (j > 0 && lbs[order[j - 1]] > lb) {
        order[j] = order[j - 1];
        --j;
      }
      order[j] = c;
    }
    if (na == 0) break;
    for (int j = 0; j < na; ++j) {
      const int c = order[j];
      if (lbs[c] >= best.d2) continue;
      flank_candidate(p, rho, ca, sa, sides[c], us[c], best);
    }
  }

  SurfacePoint sp;
  const Real d = std::sqrt(best.d2);
  const bool in = inside(p);
  sp.gap = in ? -d : d;
  sp.patch = best.patch;
  if (best.face) {
    sp.normal = best.face_normal;
  } else if (d > 1e-12 * Rb_) {
    sp.normal = (in ? (best.q - p) : (p - best.q)) / d;
  } else {
    // On an edge: the mean of the flank normal and the radial direction.
    Vec3 n = best.face_normal;
    if (best.patch == kPushingCrestEdge || best.patch == kTrailingCrestEdge) n += er;
    if (best.patch == kPushingRootEdge || best.patch == kTrailingRootEdge) n -= er;
    sp.normal = n.normalized();
  }
  return sp;
}

SurfacePoint HelicalFlight::closest_seed_approximate(const Vec3& p) const {
  const auto [rho, ca, sa, alpha] = polar(p);
  const Vec3 er(0, ca, sa);
  const Real rc = std::clamp(rho, Rr_, Rb_);
  const Real cphi = rc / std::hypot(rc, b_);
  const Real w = band_offset(p.x(), alpha);
  // Nearest flank at the pellet's own angle: pushing (w ≥ 0, at w = a/2) or trailing (at −a/2).
  const int side = w >= 0 ? 1 : -1;
  const Real s = (std::abs(w) - 0.5 * a_) * cphi;  // signed normal distance, < 0 inside the band
  const Real inv = side / std::hypot(rc, b_);
  const Vec3 nf(rc * inv, -b_ * (-sa) * inv, -b_ * ca * inv);  // (rc e_x − b e_θ) side-signed
  const Real out = rho - Rb_, in = Rr_ - rho;
  SurfacePoint sp;
  if (s >= 0) {
    if (out > 0) {
      sp.gap = std::hypot(s, out);
      sp.normal = (s * nf + out * er) / sp.gap;
      sp.patch = side > 0 ? kPushingCrestEdge : kTrailingCrestEdge;
    } else if (in > 0) {
      sp.gap = std::hypot(s, in);
      sp.normal = (s * nf - in * er) / sp.gap;
      sp.patch = side > 0 ? kPushingRootEdge : kTrailingRootEdge;
    } else {
      sp.gap = s;
      sp.normal = nf;
      sp.patch = side > 0 ? kPushingFlank : kTrailingFlank;
    }
  } else if (out >= 0) {
    sp.gap = out;
    sp.normal = er;
    sp.patch = kCrest;
  } else if (in > 0) {
    sp.gap = std::hypot(s, in);
    sp.normal = (s * nf - in * er) / sp.gap;
    sp.patch = side > 0 ? kPushingRootEdge : kTrailingRootEdge;
  } else if (-out < -s) {
    sp.gap = out;
    sp.normal = er;
    sp.patch = kCrest;
  } else {
    sp.gap = s;
    sp.normal = nf;
    sp.patch = side > 0 ? kPushingFlank : kTrailingFlank;
  }
  if (sp.gap == 0 && sp.normal.hasNaN()) sp.normal = nf;
  return sp;
}

}  // namespace fz::dem
