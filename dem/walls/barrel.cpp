// Barrel with a feed opening: radial projection or exact rim (see barrel.hpp).
#include "dem/walls/barrel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace fz::dem {
namespace {
constexpr Real kPi = std::numbers::pi_v<Real>;
// Behind both barrel and throat, distances within this fraction of the barrel radius of each
// other are a tie (rounding, as on the rim itself): both act. The same in hopper_throat.cpp.
constexpr Real kTie = 1e-12;
}  // namespace

Barrel::Barrel(const BarrelParams& prm) : params_(prm) {
  if (!(prm.radius > 0)) throw std::invalid_argument("Barrel: radius must be > 0");
  if (prm.has_opening) {
    if (!(prm.opening_length > 0)) throw std::invalid_argument("Barrel: opening_length must be > 0");
    if (!(prm.opening_width > 0 && prm.opening_width < 2 * prm.radius))
      throw std::invalid_argument("Barrel: opening_width must be in (0, 2 radius)");
  }
  const Real hw = 0.5 * prm.opening_width;
  ze_ = std::sqrt(std::max<Real>(0, prm.radius * prm.radius - hw * hw));
  th_e_ = std::acos(std::min<Real>(1, hw / prm.radius));
  if (prm.has_opening)
    throat_ = ThroatWalls(prm.radius, prm.opening_x, prm.opening_length, prm.opening_width);
}

bool Barrel::in_throat_column(const Vec3& p) const {
  return params_.has_opening && p.z() > 0 &&
         std::abs(p.x() - params_.opening_x) < 0.5 * params_.opening_length &&
         std::abs(p.y()) < 0.5 * params_.opening_width;
}

bool Barrel::open_side(const Vec3& p) const {
  return std::hypot(p.y(), p.z()) < params_.radius || in_throat_column(p);
}

bool Barrel::maybe_within(const Vec3& p, Real cutoff) const {
  const Real rho = std::hypot(p.y(), p.z());
  if (rho < params_.radius - cutoff) return false;
  // Inside the throat column only the rim can be near: it lies at r = R_b and on the column's
  // sides, so either distance bounds the gap from below.
  if (in_throat_column(p)) {
    const Real side = std::min(0.5 * params_.opening_length - std::abs(p.x() - params_.opening_x),
                               0.5 * params_.opening_width - std::abs(p.y()));
    if (rho > params_.radius + cutoff || side > cutoff) return false;
  }
  return true;
}

SurfacePoint Barrel::closest(const Vec3& p) const {
  const Real R = params_.radius;
  const Real rho = std::hypot(p.y(), p.z());
  Real ca = 1, sa = 0;
  if (rho > 0) {
    ca = p.y() / rho;
    sa = p.z() / rho;
  }
  const bool open = open_side(p);
  SurfacePoint sp;
  const Real hl = 0.5 * params_.opening_length, hw = 0.5 * params_.opening_width;
  // Radial projection (R ca, R sa) in the opening?
  const bool proj_in_opening = params_.has_opening && sa > 0 &&
                               std::abs(p.x() - params_.opening_x) < hl && std::abs(R * ca) < hw;
  Real best2 = std::numeric_limits<Real>::infinity();
  Vec3 q = Vec3::Zero();
  if (!proj_in_opening) {
    sp.gap = R - rho;
    sp.normal = Vec3(0, -ca, -sa);
    sp.patch = kSurface;
    if (!params_.has_opening) return sp;
    best2 = sp.gap * sp.gap;
  }
  bool rim = false;
  auto offer = [&](const Vec3& c, int patch) {
    const Real d2 = (p - c).squaredNorm();
    if (d2 < best2) {
      best2 = d2;
      q = c;
      sp.patch = patch;
      rim = true;
    }
  };
  // Rim lines y = ±w/2, z = z_e, x ∈ [x_h − l/2, x_h + l/2].
  const Real xl = std::clamp(p.x(), params_.opening_x - hl, params_.opening_x + hl);
  offer(Vec3(xl, hw, ze_), kRimLinePlusY);
  offer(Vec3(xl, -hw, ze_), kRimLineMinusY);
  // Rim arcs in x = x_h ∓ l/2: angle clamped onto [θ_e, π − θ_e] (wrap-aware nearest end).
  const Real al = std::atan2(sa, ca);
  Real th = al;
  if (al < th_e_ || al > kPi - th_e_) {
    // outside the arc: nearest end by angular distance on the circle
    auto angdist = [](Real a, Real b) {
      Real d = std::fmod(std::abs(a - b), 2 * kPi);
      return d > kPi ? 2 * kPi - d : d;
    };
    th = angdist(al, th_e_) <= angdist(al, kPi - th_e_) ? th_e_ : kPi - th_e_;
  }
  const Vec3 arc(0, R * std::cos(th), R * std::sin(th));
  offer(Vec3(params_.opening_x - hl, arc.y(), arc.z()), kRimArcUpstream);
  offer(Vec3(params_.opening_x + hl, arc.y(), arc.z()), kRimArcDownstream);
  // Behind both the barrel and a throat wall: the nearer one takes the point (see barrel.hpp);
  // on a tie (within rounding, as on the rim itself) both do.
  if (!open && std::sqrt(throat_.nearest(p).d2) < std::sqrt(best2) - kTie * R)
    return SurfacePoint::none();
  if (rim) {
    const Real d = std::sqrt(best2);
    sp.gap = open ? d : -d;
    if (d > 1e-12 * R) {
      sp.normal = (open ? (p - q) : (q - p)) / d;
    } else {
      sp.normal = Vec3(0, -q.y(), -q.z()) / R;  // on the rim: the barrel's own normal
    }
  }
  return sp;
}

}  // namespace fz::dem
