// Helical channel coordinates (conventions and derivation in helical_coordinates.hpp).
//
// Locating a point: at its screw-frame angle θ' the band centres of all starts and turns sit at
// x = x0 + b (θ' − θ0) + k P (k ∈ Z; start j's centres are those with k ≡ −j mod n, since start j
// is offset by −jL/n). With q = (x − x0 − b (θ' − θ0)) / P the point lies between band k = ⌊q⌋ and
// band k + 1, in the channel downstream of band k, whose centre line at θ' is at q = k + 1/2, i.e.
// x_c = x0 + b (θ' − θ0) + (k + 1/2) P, so s = (x_c − x0)/b = θ' − θ0 + (k + 1/2) 2π/n. Writing
// k = m n − j (j ∈ [0, n)) names the start j = (−k) mod n. Within the channel the pushing flank of
// band k is at q = k + a/2P and the trailing flank of band k+1 at q = k + 1 − a/2P, so the axial
// distance from the trailing flank is w = (1 − f) P − a/2 with f = q − k, and ξ = w / W.
#include "dem/observers/helical_coordinates.hpp"

#include <cmath>
#include <numbers>

namespace fz::dem {
namespace {
constexpr Real kTwoPi = 2 * std::numbers::pi_v<Real>;
}

HelicalFrame::HelicalFrame(const HelicalFlightParams& params)
    : HelicalFrame(HelicalFlight(params)) {}

HelicalFrame::HelicalFrame(const HelicalFlight& flight) {
  const HelicalFlightParams& p = flight.params();
  Rr_ = p.root_radius;
  Rb_ = p.barrel_radius;
  L_ = p.lead;
  n_ = p.starts;
  P_ = L_ / n_;
  b_ = flight.helix_b();
  a_ = flight.axial_thickness();
  W_ = P_ - a_;
  x0_ = p.x0;
  x1_ = p.x1;
  theta0_ = p.start_angle;
}

HelicalPoint HelicalFrame::locate(const Vec3& x, Real angle) const {
  HelicalPoint h;
  h.r = std::hypot(x.y(), x.z());
  h.depth = h.r - Rr_;
  h.theta = std::atan2(x.z(), x.y()) - angle;
  const Real q = (x.x() - x0_ - b_ * (h.theta - theta0_)) / P_;
  const Real k = std::floor(q);
  const Real f = q - k;
  const long kk = static_cast<long>(k);
  h.channel = static_cast<int>(((-kk) % n_ + n_) % n_);
  h.s = h.theta - theta0_ + (k + 0.5) * (kTwoPi / n_);
  h.turn = static_cast<int>(std::floor(h.s / kTwoPi));
  h.w = (1 - f) * P_ - 0.5 * a_;
  h.xi = h.w / W_;
  return h;
}

Real HelicalFrame::theta_at(Real s, int channel) const {
  return s + theta0_ - (0.5 - channel) * (kTwoPi / n_);
}

Vec3 HelicalFrame::to_lab(Real s, int channel, Real xi, Real r, Real angle) const {
  const Real th = theta_at(s, channel) + angle;
  return Vec3(x0_ + b_ * s + (0.5 - xi) * W_, r * std::cos(th), r * std::sin(th));
}

HelicalBasis HelicalFrame::basis(const Vec3& x) const {
  HelicalBasis e;
  const Real r = std::hypot(x.y(), x.z());
  const Real c = x.y() / r, sn = x.z() / r;
  e.e_r = Vec3(0, c, sn);
  e.e_theta = Vec3(0, -sn, c);
  const Real inv_n = 1 / std::hypot(r, b_);
  e.e_l = (b_ * Vec3::UnitX() + r * e.e_theta) * inv_n;
  e.e_w = (b_ * e.e_theta - r * Vec3::UnitX()) * inv_n;
  return e;
}

ChannelVelocity HelicalFrame::velocity(const Vec3& x, const Vec3& v, Real omega) const {
  const HelicalBasis e = basis(x);
  const Vec3 rel = v - omega * Vec3(0, -x.z(), x.y());  // v − ω e_x × x
  ChannelVelocity out;
  out.lab = {v.dot(e.e_r), v.dot(e.e_l), v.dot(e.e_w)};
  out.screw = {rel.dot(e.e_r), rel.dot(e.e_l), rel.dot(e.e_w)};
  return out;
}

Real HelicalFrame::down_channel_length(Real s, Real radius) const {
  return s * std::hypot(radius, b_);
}

}  // namespace fz::dem
