// Splitting a pellet's volume between measurement bins: a fixed set of M sub-points in the unit
// ball with equal weights summing to its exact volume 4π/3 (scaled by R³ for a sphere of radius
// R), and the exact volume of a sphere beyond a plane or inside a slab (spherical cap) to check it
// and to split a sphere exactly where one plane is the only cut.
//
// The point set: a rank-1 lattice in the unit cube, ((i + ½)/M, {½ + i/φ}, {½ + i/φ²}) with φ
// the plastic number (x³ = x + 1, the R2 sequence's generator), mapped to the ball by the
// volume-preserving map (r = u^{1/3}, cos ϑ = 1 − 2v, φ = 2πw), then STRATIFIED along the three
// coordinate axes: for each axis the points are ranked and their coordinate replaced by the (i +
// ½)/M quantile of the ball's marginal density ¾ (1 − t²) (a few passes, pulling points that leave
// the ball back onto it in between; the last pass is a stratification, so a few points end up
// outside: to 1.005 R at M = 1024, 1.017 R at M = 256). The consequence:
//   - a plane normal to one of the three local axes cuts off the exact cap volume to ≤ 1/(2M) of
//     the sphere volume (the projection on that axis is the exact quantile set): 4.9e-4 at the
//     default M = 1024;
//   - an oblique plane: measured worst 1.5e-2, rms 2.5e-3 (M = 1024; 200 random directions ×
//     2001 offsets, test_sphere_sampling); unbiased (the set's centroid is 0), so it averages out
//     over pellets.
// Callers orient the axes to the bin boundaries that matter (ChannelProfile: e_x, e_r, e_θ at the
// pellet: cylinders r = const and meridian planes θ = const are nearly normal to e_r and e_θ).
#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "dem/core/vec3.hpp"

namespace fz::dem {

// Volume of a sphere of radius R [m³].
Real sphere_volume(Real radius);
// Volume of the ball of radius R lying beyond a plane at signed distance d from its centre, i.e.
// of {p : n·(p − c) > d} for a unit n [m³]: the cap of height R − d, π h² (3R − h)/3.
Real sphere_volume_beyond(Real radius, Real d);
// Volume of the ball inside the slab d_lo < n·(p − c) < d_hi [m³].
Real sphere_volume_in_slab(Real radius, Real d_lo, Real d_hi);

class SphereSampling {
 public:
  static constexpr int kDefaultPoints = 1024;
  // Throws std::invalid_argument for points < 8.
  explicit SphereSampling(int points = kDefaultPoints);

  std::size_t size() const { return u_.size(); }
  const std::vector<Vec3>& unit_points() const { return u_; }  // |u| ≤ 1.02
  Real unit_weight() const { return w_; }                      // (4π/3)/M

  // Calls f(point, weight) for each sub-point of the sphere (centre c, radius R) whose local axes
  // are the columns of the orthonormal `axes` (lab components): point = c + R axes u_i, weight =
  // R³ (4π/3)/M, so that the weights sum to the sphere's volume.
  template <class F>
  void for_each(const Vec3& c, Real radius, const Eigen::Matrix3d& axes, F&& f) const {
    const Real w = radius * radius * radius * w_;
    const Eigen::Matrix3d m = radius * axes;
    for (const Vec3& u : u_) f(Vec3(c + m * u), w);
  }

 private:
  std::vector<Vec3> u_;
  Real w_;
};

}  // namespace fz::dem
