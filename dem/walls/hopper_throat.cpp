// Hopper throat walls: planar regions, exact closest point (see hopper_throat.hpp).
#include "dem/walls/hopper_throat.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace fz::dem {
namespace {
constexpr Real kPi = std::numbers::pi_v<Real>;
}

HopperThroat::HopperThroat(const HopperThroatParams& prm) : params_(prm) {
  if (!(prm.barrel_radius > 0)) throw std::invalid_argument("HopperThroat: barrel_radius must be > 0");
  if (!(prm.length > 0)) throw std::invalid_argument("HopperThroat: length must be > 0");
  if (!(prm.width > 0 && prm.width < 2 * prm.barrel_radius))
    throw std::invalid_argument("HopperThroat: width must be in (0, 2 barrel_radius)");
  if (!(prm.z_top > prm.barrel_radius))
    throw std::invalid_argument("HopperThroat: z_top must exceed barrel_radius");
  hl_ = 0.5 * prm.length;
  hw_ = 0.5 * prm.width;
  ze_ = std::sqrt(prm.barrel_radius * prm.barrel_radius - hw_ * hw_);
  th_e_ = std::acos(hw_ / prm.barrel_radius);
}

bool HopperThroat::open_side(const Vec3& p) const {
  return (std::abs(p.x() - params_.x) < hl_ && std::abs(p.y()) < hw_) ||
         std::hypot(p.y(), p.z()) < params_.barrel_radius;
}

bool HopperThroat::maybe_within(const Vec3& p, Real cutoff) const {
  const Real dx = std::abs(p.x() - params_.x), ay = std::abs(p.y());
  if (p.z() > params_.z_top + cutoff || p.z() < ze_ - cutoff) return false;
  if (dx > hl_ + cutoff || ay > hw_ + cutoff) return false;
  if (dx < hl_ - cutoff && ay < hw_ - cutoff) return false;  // every wall lies on one of 4 planes
  return true;
}

SurfacePoint HopperThroat::closest(const Vec3& p) const {
  const Real R = params_.barrel_radius, zt = params_.z_top;
  Real best2 = std::numeric_limits<Real>::infinity();
  Vec3 q = Vec3::Zero();
  int patch = 0, wall = 0;
  bool face = false;
  auto offer = [&](const Vec3& c, int w, bool is_face, bool bottom) {
    const Real d2 = (p - c).squaredNorm();
    if (d2 < best2) {
      best2 = d2;
      q = c;
      wall = w;
      face = is_face;
      patch = bottom ? kBottomEdge : w;
    }
  };
  // x walls: region |y| ≤ w/2, sqrt(R² − y²) ≤ z ≤ z_top in their plane.
  for (int w = 0; w < 2; ++w) {
    const Real xw = params_.x + (w == 0 ? -hl_ : hl_);
    const Real y = p.y(), z = p.z();
    if (std::abs(y) <= hw_ && z <= zt && y * y + z * z >= R * R && z > 0) {
      offer(Vec3(xw, y, z), w, true, false);
      continue;
    }
    offer(Vec3(xw, std::clamp(y, -hw_, hw_), zt), w, false, false);         // top
    offer(Vec3(xw, hw_, std::clamp(z, ze_, zt)), w, false, false);          // side y = +w/2
    offer(Vec3(xw, -hw_, std::clamp(z, ze_, zt)), w, false, false);         // side y = −w/2
    const Real al = std::atan2(z, y);  // bottom arc θ ∈ [θ_e, π − θ_e]
    Real th = al;
    if (al < th_e_ || al > kPi - th_e_) th = (al < th_e_ && al > -0.5 * kPi) ? th_e_ : kPi - th_e_;
    offer(Vec3(xw, R * std::cos(th), R * std::sin(th)), w, false, true);
  }
  // y walls: rectangles |x − x_h| ≤ l/2, z_e ≤ z ≤ z_top.
  for (int w = 2; w < 4; ++w) {
    const Real yw = w == 2 ? -hw_ : hw_;
    const Real xc = std::clamp(p.x(), params_.x - hl_, params_.x + hl_);
    const Real zc = std::clamp(p.z(), ze_, zt);
    offer(Vec3(xc, yw, zc), w, xc == p.x() && zc == p.z(), zc == ze_ && p.z() <= ze_);
  }
  static const Vec3 kInward[4] = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)};
  const bool open = open_side(p);
  const Real d = std::sqrt(best2);
  SurfacePoint sp;
  sp.gap = open ? d : -d;
  sp.patch = patch;
  if (face || d <= 1e-12 * R) {
    sp.normal = kInward[wall];
  } else {
    sp.normal = (open ? (p - q) : (q - p)) / d;
  }
  return sp;
}

}  // namespace fz::dem
