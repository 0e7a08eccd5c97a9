// Hopper throat walls: planar regions without a top, exact closest point, one-sided (see
// hopper_throat.hpp).
#include "dem/walls/hopper_throat.hpp"

#include <cmath>
#include <stdexcept>

namespace fz::dem {
namespace {
// A tie between barrel and throat behind both: as in barrel.cpp.
constexpr Real kTie = 1e-12;
}  // namespace

Barrel HopperThroat::barrel_for(const HopperThroatParams& prm) {
  if (!(prm.barrel_radius > 0)) throw std::invalid_argument("HopperThroat: barrel_radius must be > 0");
  if (!(prm.length > 0)) throw std::invalid_argument("HopperThroat: length must be > 0");
  if (!(prm.width > 0 && prm.width < 2 * prm.barrel_radius))
    throw std::invalid_argument("HopperThroat: width must be in (0, 2 barrel_radius)");
  if (!(prm.z_top > prm.barrel_radius))
    throw std::invalid_argument("HopperThroat: z_top must exceed barrel_radius");
  BarrelParams bp;
  bp.radius = prm.barrel_radius;
  bp.has_opening = true;
  bp.opening_x = prm.x;
  bp.opening_length = prm.length;
  bp.opening_width = prm.width;
  return Barrel(bp);
}

HopperThroat::HopperThroat(const HopperThroatParams& prm)
    : params_(prm),
      walls_(prm.barrel_radius, prm.x, prm.length, prm.width),
      barrel_(barrel_for(prm)) {
  hl_ = 0.5 * prm.length;
  hw_ = 0.5 * prm.width;
  ze_ = walls_.rim_height();
}

bool HopperThroat::open_side(const Vec3& p) const {
  return walls_.in_column(p) || std::hypot(p.y(), p.z()) < params_.barrel_radius;
}

bool HopperThroat::maybe_within(const Vec3& p, Real cutoff) const {
  // Closed side (a pellet behind a wall): always a candidate, however deep (one-sided).
  if (!open_side(p)) return true;
  const Real dx = std::abs(p.x() - params_.x), ay = std::abs(p.y());
  if (p.z() < ze_ - cutoff) return false;
  if (dx > hl_ + cutoff || ay > hw_ + cutoff) return false;
  if (dx < hl_ - cutoff && ay < hw_ - cutoff) return false;  // every wall lies on one of 4 planes
  return true;
}

SurfacePoint HopperThroat::closest(const Vec3& p) const {
  const bool open = open_side(p);
  const ThroatWalls::Nearest n = walls_.nearest(p);
  const Real d = std::sqrt(n.d2);
  // Behind both walls the nearer takes the point, both on a tie (barrel.hpp); the barrel's answer
  // is none exactly when the throat is the nearer.
  if (!open) {
    const SurfacePoint b = barrel_.closest(p);
    if (!b.is_none() && -b.gap < d - kTie * params_.barrel_radius) return SurfacePoint::none();
  }
  SurfacePoint sp;
  sp.gap = open ? d : -d;
  sp.patch = n.bottom ? kBottomEdge : n.wall;
  if (n.face || d <= 1e-12 * params_.barrel_radius) {
    sp.normal = ThroatWalls::inward(n.wall);
  } else {
    sp.normal = (open ? (p - n.q) : (n.q - p)) / d;
  }
  return sp;
}

}  // namespace fz::dem
