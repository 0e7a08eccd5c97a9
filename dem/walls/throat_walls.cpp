// Throat walls without a top: planar regions, exact closest point (see throat_walls.hpp).
#include "dem/walls/throat_walls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace fz::dem {

ThroatWalls::ThroatWalls(Real barrel_radius, Real x, Real length, Real width)
    : R_(barrel_radius), x_(x), hl_(0.5 * length), hw_(0.5 * width) {
  ze_ = std::sqrt(std::max<Real>(0, R_ * R_ - hw_ * hw_));
  th_e_ = std::acos(std::min<Real>(1, hw_ / R_));
}

bool ThroatWalls::in_column(const Vec3& p) const {
  return p.z() > 0 && std::abs(p.x() - x_) < hl_ && std::abs(p.y()) < hw_;
}

Vec3 ThroatWalls::inward(int wall) {
  static const Vec3 kInward[4] = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)};
  return kInward[wall];
}

ThroatWalls::Nearest ThroatWalls::nearest(const Vec3& p) const {
  constexpr Real kPi = std::numbers::pi_v<Real>;
  Nearest best;
  best.d2 = std::numeric_limits<Real>::infinity();
  auto offer = [&](const Vec3& c, int w, bool face, bool bottom) {
    const Real d2 = (p - c).squaredNorm();
    if (d2 < best.d2) best = {d2, c, w, face, bottom};
  };
  // x walls: region |y| ≤ w/2, z ≥ sqrt(R² − y²) in their plane.
  for (int w = 0; w < 2; ++w) {
    const Real xw = x_ + (w == 0 ? -hl_ : hl_);
    const Real y = p.y(), z = p.z();
    if (std::abs(y) <= hw_ && y * y + z * z >= R_ * R_ && z > 0) {
      offer(Vec3(xw, y, z), w, true, false);
      continue;
    }
    offer(Vec3(xw, hw_, std::max(z, ze_)), w, false, false);   // side y = +w/2
    offer(Vec3(xw, -hw_, std::max(z, ze_)), w, false, false);  // side y = −w/2
    const Real al = std::atan2(z, y);  // bottom arc θ ∈ [θ_e, π − θ_e]
    Real th = al;
    if (al < th_e_ || al > kPi - th_e_) th = (al < th_e_ && al > -0.5 * kPi) ? th_e_ : kPi - th_e_;
    offer(Vec3(xw, R_ * std::cos(th), R_ * std::sin(th)), w, false, true);
  }
  // y walls: half-strips |x − x_h| ≤ l/2, z ≥ z_e.
  for (int w = 2; w < 4; ++w) {
    const Real yw = w == 2 ? -hw_ : hw_;
    const Real xc = std::clamp(p.x(), x_ - hl_, x_ + hl_);
    const Real zc = std::max(p.z(), ze_);
    offer(Vec3(xc, yw, zc), w, xc == p.x() && zc == p.z(), zc == ze_ && p.z() <= ze_);
  }
  return best;
}

}  // namespace fz::dem
