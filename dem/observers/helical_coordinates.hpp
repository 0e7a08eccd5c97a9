// Helical channel coordinates of the screw (the seed's §2.4 eqs 19–21, after Germano, derived
// again here because the printed ones are garbled): where a lab point sits in the channel (how far
// down the channel, across it, how deep) and how a velocity splits into radial, down-channel and
// cross-channel parts, in the barrel (lab) frame and in the rotating screw frame. Pure functions of
// the flight geometry and the screw's angle; nothing here writes any state.
//
// Frame (as dem/walls/helical_flight.hpp): screw axis +x, y = r cos θ, z = r sin θ, right-handed
// flight x = b θ + const, b = L/2π. The screw has turned by `angle` (WallMotion::angle) about +x,
// so a lab point at angle θ has the screw-frame angle θ' = θ − angle; it conveys towards +x while
// ω = −2π rpm/60 < 0. P = L/n (n starts), a = axial flight thickness, W = P − a = the channel's
// axial width (constant at every radius: both flanks are helicoids of the same b).
//
// Channel j is the channel just downstream of the band of start j: bounded at its −x side by start
// j's PUSHING flank (+x face of that band) and at its +x side by the TRAILING flank (−x face) of
// the next band. The cylinder r = const developed flat, screw frame (x to the right, θ' up):
//
//   θ' ^      band j          channel j           next band
//      |       ////   xi = 1 ........... xi = 0   ////      e_l (down-channel, s grows)
//      |      ////  pushing             trailing ////       ^  = (b e_x + r e_θ)/N
//      |     ////   flank (+x face)  (-x face)  ////       /
//      |    ////        e_w <-----------       ////       /
//      |   ////     (trailing -> pushing)     ////       +----> x
//      +-----------------------------------------------------> x
//   Along x at fixed θ': band j | pushing flank, ξ = 1 ... ξ = 0, trailing flank | next band.
//   e_w = (b e_θ − r e_x)/N points from the trailing to the pushing flank (towards −x, +θ).
//
//   s  [rad]  down-channel angle: the channel's centre line (ξ = 1/2) at this point's cross-section
//             is at axial position x_c = x0 + b s (the SAME relation for every channel; s = 0 where
//             a channel's centre line crosses the flight start plane x = x0). Along a channel s =
//             θ' + const_j, i.e. the screw-frame angle unwrapped along the channel; s increases
//             downstream (+x). s = θ' − θ0 + π/n − 2πj/n + 2πm (m = that channel's turn count).
//             Surfaces s = const are meridian half-planes θ' = const (within one channel).
//   turn      floor(s / 2π): 0 for the first lead from the flight start.
//   channel   j ∈ [0, n): start whose pushing flank bounds the channel behind.
//   ξ  [1]    cross-channel position, AXIAL: ξ = 0 on the trailing flank, 1 on the pushing one,
//             linear in x at fixed θ' (x = x_c + (1/2 − ξ) W). Inside a band ξ lies just outside
//             [0, 1] (down to −a/2W, up to 1 + a/2W: the split is at the band's mid-plane).
//   w  [m]    the same as an axial distance from the trailing flank: w = ξ W.
//   depth [m] r − R_r (0 at the root, H = R_b − R_r at the flight tips / barrel).
//   down-channel length [m] at radius R: l = s √(R² + b²) (arc length of the helix at R).
//
// Unit vectors at a point (lab components; e_x, e_r, e_θ right-handed):
//   e_r = (0, cos θ, sin θ),  e_θ = (0, −sin θ, cos θ),
//   e_l = (b e_x + r e_θ)/N   helix tangent at the point's own radius, pointing downstream;
//   e_w = (b e_θ − r e_x)/N   in the cylinder surface, ⟂ e_l, along ∇ξ: trailing → pushing flank.
//   (e_l, e_r, e_w) is right-handed (e_l × e_r = e_w). With the helix angle φ at the point's
//   radius (tan φ = b/r, seed eq. 13): e_l = sin φ e_x + cos φ e_θ, e_w = sin φ e_θ − cos φ e_x.
//   The seed's eq. 20 κ = r/N is cos φ; its eq. 21 "τ" must be b/N = sin φ to be a direction
//   cosine (printed b²/N, not dimensionless); its eq. 19 rows are these vectors, axis renamed.
// Velocities: lab components v·e_r, v·e_l, v·e_w; screw frame: the same of v − ω e_x × x (the
// velocity relative to the turning screw; e_x × x = r e_θ). A pellet riding with the screw has
// zero screw-frame velocity. A pellet at rest in the lab under a conveying screw (ω < 0) has
// screw-frame down-channel velocity −ω r²/N > 0 and cross-channel −ω r b/N > 0 (towards the
// pushing flank): the drag picture of the classical theory.
#pragma once
#include "dem/core/vec3.hpp"
#include "dem/walls/helical_flight.hpp"

namespace fz::dem {

// Where a point is in the channel (see the file comment for each convention).
struct HelicalPoint {
  Real s = 0;       // down-channel angle [rad], x_c(s) = x0 + b s
  int turn = 0;     // floor(s / 2π)
  int channel = 0;  // j ∈ [0, starts)
  Real xi = 0;      // cross-channel position [1], 0 trailing flank .. 1 pushing flank
  Real w = 0;       // ξ W: axial distance from the trailing flank [m]
  Real r = 0;       // distance from the screw axis [m]
  Real depth = 0;   // r − R_r [m]
  Real theta = 0;   // screw-frame angle θ' = θ_lab − angle [rad] (not wrapped)
};

// The local helical basis at a point, lab components.
struct HelicalBasis {
  Vec3 e_r = Vec3::Zero(), e_theta = Vec3::Zero(), e_l = Vec3::Zero(), e_w = Vec3::Zero();
};

// A velocity split along (e_r, e_l, e_w) [m/s].
struct ChannelComponents {
  Real radial = 0, down = 0, cross = 0;
};
struct ChannelVelocity {
  ChannelComponents lab;    // of v (barrel frame)
  ChannelComponents screw;  // of v − ω e_x × x (screw frame)
};

class HelicalFrame {
 public:
  // Throws std::invalid_argument (from HelicalFlight) for a bad geometry.
  explicit HelicalFrame(const HelicalFlightParams& params);
  explicit HelicalFrame(const HelicalFlight& flight);

  // Lab point x at screw angle `angle` [rad] -> helical coordinates. Any point off the axis.
  HelicalPoint locate(const Vec3& x, Real angle) const;
  // Inverse: (s, channel, ξ, r) -> lab point at screw angle `angle`.
  Vec3 to_lab(Real s, int channel, Real xi, Real r, Real angle) const;
  Vec3 to_lab(const HelicalPoint& h, Real angle) const {
    return to_lab(h.s, h.channel, h.xi, h.r, angle);
  }

  // Basis at lab point x (depends on the lab angle and radius only, not on the screw's angle).
  HelicalBasis basis(const Vec3& x) const;
  // v at lab point x, screw turning at ω [rad/s] about +x.
  ChannelVelocity velocity(const Vec3& x, const Vec3& v, Real omega) const;

  // Helix arc length [m] of a down-channel angle s at radius R: s √(R² + b²).
  Real down_channel_length(Real s, Real radius) const;
  // Down-channel angle whose channel centre line is at axial position x: (x − x0)/b.
  Real s_at_axial(Real x) const { return (x - x0_) / b_; }
  Real axial_at_s(Real s) const { return x0_ + b_ * s; }
  // Screw-frame angle θ' of channel j's centre line at s (one representative, not wrapped).
  Real theta_at(Real s, int channel) const;

  Real root_radius() const { return Rr_; }
  Real barrel_radius() const { return Rb_; }
  Real depth() const { return Rb_ - Rr_; }     // H [m]
  Real lead() const { return L_; }             // L [m]
  Real pitch() const { return P_; }            // L/n [m]
  Real helix_b() const { return b_; }          // L/2π [m/rad]
  Real axial_thickness() const { return a_; }  // a [m]
  Real channel_width() const { return W_; }    // W = P − a, axial [m]
  int starts() const { return n_; }
  Real x0() const { return x0_; }
  Real x1() const { return x1_; }
  Real s_end() const { return (x1_ - x0_) / b_; }  // s of a centre line at x1

 private:
  Real Rr_, Rb_, L_, P_, b_, a_, W_, x0_, x1_, theta0_;
  int n_;
};

}  // namespace fz::dem
