// Screw root: point-to-segment projection in the meridian half-plane (see screw_root.hpp).
#include "dem/walls/screw_root.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fz::dem {

ScrewRoot::ScrewRoot(const ScrewRootParams& prm) : params_(prm) {
  if (!(prm.x1 > prm.x0)) throw std::invalid_argument("ScrewRoot: x1 must exceed x0");
  if (!(prm.radius0 > 0 && prm.radius1 > 0))
    throw std::invalid_argument("ScrewRoot: radius0 and radius1 must be > 0");
  const Real dx = prm.x1 - prm.x0, dr = prm.radius1 - prm.radius0;
  len_ = std::hypot(dx, dr);
  tx_ = dx / len_;
  tr_ = dr / len_;
  rmin_ = std::min(prm.radius0, prm.radius1);
  rmax_ = std::max(prm.radius0, prm.radius1);
}

Real ScrewRoot::radius_at(Real x) const {
  const Real s = std::clamp((x - params_.x0) / (params_.x1 - params_.x0), Real(0), Real(1));
  return params_.radius0 + s * (params_.radius1 - params_.radius0);
}

bool ScrewRoot::maybe_within(const Vec3& p, Real cutoff) const {
  if (p.x() < params_.x0 - cutoff || p.x() > params_.x1 + cutoff) return false;
  const Real rho = std::hypot(p.y(), p.z());
  if (rho > rmax_ + cutoff) return false;
  // Deep inside the solid (an escaped pellet) is also more than cutoff from the surface.
  if (rho < rmin_ - cutoff && p.x() > params_.x0 + cutoff && p.x() < params_.x1 - cutoff)
    return false;
  return true;
}

SurfacePoint ScrewRoot::closest(const Vec3& p) const {
  const Real rho = std::hypot(p.y(), p.z());
  Real ca = 1, sa = 0;
  if (rho > 0) {
    ca = p.y() / rho;
    sa = p.z() / rho;
  }
  // Meridian coordinates relative to (x0, R0); s = arc length along the profile.
  const Real qx = p.x() - params_.x0, qr = rho - params_.radius0;
  const Real s = qx * tx_ + qr * tr_;
  const Real h = -qx * tr_ + qr * tx_;  // signed distance from the profile line, > 0 outward
  SurfacePoint sp;
  const bool inside = rho < radius_at(p.x()) && p.x() >= params_.x0 && p.x() <= params_.x1;
  if (s > 0 && s < len_) {
    // Outward normal in the meridian plane: (−tr, tx) → 3D. A point beyond an end of a taper
    // (outside the solid) can project onto the surface from its inner side (h < 0): then the
    // normal points towards it, from the wall into the open side.
    const Real sg = (inside || h >= 0) ? 1 : -1;
    sp.gap = inside ? -std::abs(h) : std::abs(h);
    sp.patch = kSurface;
    sp.normal = sg * Vec3(-tr_, tx_ * ca, tx_ * sa);
    return sp;
  }
  const bool start = s <= 0;
  const Real ex = start ? 0 : len_ * tx_, er = start ? 0 : len_ * tr_;
  const Real dx = qx - ex, dr = qr - er, d = std::hypot(dx, dr);
  sp.patch = start ? kStartRim : kEndRim;
  sp.gap = inside ? -d : d;
  if (d > 0) {
    const Real sg = inside ? -1 : 1;
    sp.normal = Vec3(sg * dx / d, sg * dr / d * ca, sg * dr / d * sa);
  } else {
    sp.normal = Vec3(-tr_, tx_ * ca, tx_ * sa);
  }
  return sp;
}

}  // namespace fz::dem
