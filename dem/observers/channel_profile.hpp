// Channel profiles (the seed's Figs 10–12, 14, 15): per-bin packing fraction, pellet
// counts, mean velocities and their fluctuations (radial, down-channel, cross-channel; barrel and
// screw frame), means of per-pellet scalars (coordination number) and sums of a per-pellet tensor
// (the Love–Weber sum, for the bin stress), accumulated over a window of observations. It reads
// positions, velocities and radii passed in; it writes nothing else.
//
// Coordinates, bases and signs: dem/observers/helical_coordinates.hpp (s down-channel angle with
// x_c(s) = x0 + b s, ξ = 0 at the trailing flank .. 1 at the pushing flank, depth = r − R_r).
//
// Two layouts:
//  (a) AlongChannelBins: bins [k Δs, (k+1) Δs) of s (default Δs = 0.30 rad, the seed's Fig 7
//      volume, "0.30 rad measured at the screw root" ≈ 1.5 pellet diameters there), each the whole
//      cross-section of the channel between the flights, over every start (with n starts the n
//      channel pieces at one s sit at the same axial position, 2π/n apart), from the first s whose
//      channel reaches into [x0, x1] to the last. Bin surfaces s = const are meridian half-planes,
//      so a pellet split between two bins is split EXACTLY by the cap formula (no sampling error);
//      its whole volume counts as channel (a pellet overlapping a wall, or bulging above r = R_b
//      under the hopper opening, is not clipped).
//  (b) AcrossChannelBins: one Δs window centred at an axial position (default 2.5 D_b from x = 0:
//      "2.5 L/D"), n_w bins in ξ (trailing → pushing) × n_h bins in depth (root → barrel), over
//      every start. The window is fixed in the SCREW frame (it turns with the screw), or, with
//      lab_angle set, recentred at each observation on the channel centre line at that lab angle
//      nearest the axial position (then its axial centre moves within ±P/2 of it). Pellets cut by
//      a bin surface are split with SphereSampling sub-points oriented along (e_x, e_r, e_θ) at
//      the pellet; sub-points outside the channel (in a flight, root or barrel) are dropped.
//
// Bin volumes are analytic. The channel at fixed s is the axial interval [x_c − W/2, x_c + W/2]
// (W = L/n − a) at every radius, and dV = r dr dθ dx with dθ = ds along a channel, so one channel
// over Δs has (L/n − a) Δs (R_b² − R_r²)/2; layout (a)'s end bins are clipped to x ∈ [x0, x1]
// (the clipped length is piecewise linear in s, integrated exactly); layout (b)'s bin (i, j) has
// n (W/n_w) Δs (r_{j+1}² − r_j²)/2.
//
// Weighting: every mean is VOLUME-weighted over the pellet volume inside the bin (equal to mass
// weighting for one density): mean v = Σ V_ib v_i / Σ V_ib, rms = √(Σ V_ib v_i²/Σ V_ib − mean²),
// the same for each scalar. Tensor: each pellet adds the fraction V_ib/V_i of its tensor. For the
// Love–Weber stress pass T_i = Σ_c l_c ⊗ f_c [N m] with l_c from the centre to contact point c
// and f_c the force ON pellet i there: σ = Σ T / (V_bin · observations) is then tension-positive
// (a compressive contact has f_c·l_c < 0), and p = −tr(σ)/3 is positive in compression.
#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dem/observers/helical_coordinates.hpp"
#include "dem/observers/sphere_sampling.hpp"

namespace fz::dem {

struct AlongChannelBins {
  Real ds = 0.30;  // Δs [rad]
};

struct AcrossChannelBins {
  // Axial position of the window's centre [m]; NaN: 2.5 barrel diameters (x = 5 R_b).
  Real x_position = std::numeric_limits<Real>::quiet_NaN();
  int n_w = 10;                   // bins across the channel, trailing → pushing
  int n_h = 1;                    // bins in depth, root → barrel
  Real ds = 0.30;                 // window width Δs [rad]
  std::optional<Real> lab_angle;  // window follows this lab angle θ [rad] (e.g. −π/2: bottom)
  int sub_points = SphereSampling::kDefaultPoints;
};

// Optional per-pellet inputs, named at construction.
struct ProfileFields {
  std::vector<std::string> scalar_names;  // e.g. "coordination_number"
  std::vector<std::string> scalar_units;  // e.g. "1"; same length
  bool love_weber = false;                // accumulate a per-pellet 3×3 tensor
};

// One observation: views of the pellet arrays (same length), the screw's angle and speed.
struct ObservedParticles {
  std::span<const Vec3> x;                           // centre [m], lab
  std::span<const Vec3> v;                           // velocity [m/s], lab
  std::span<const Real> radius;                      // [m]
  std::span<const std::span<const double>> scalars;  // one span per ProfileFields scalar
  std::span<const Eigen::Matrix3d> love_weber;       // Σ_c l_c ⊗ f_c per pellet [N m]
  Real screw_angle = 0;                              // WallMotion::angle of the screw [rad]
  Real omega = 0;                                    // screw angular velocity about +x [rad/s]
};

// A named per-bin column; `components` values per bin (9 for tensors, row-major).
struct ProfileColumn {
  std::string name;
  std::string unit;
  std::vector<double> values;
  int components = 1;
};

struct ProfileData {
  std::string layout;  // "along_channel" or "across_channel"
  std::size_t bins = 0;
  std::size_t observations = 0;
  std::vector<ProfileColumn> columns;
  // The column of that name; throws std::out_of_range if none.
  const ProfileColumn& column(const std::string& name) const;
};

class ChannelProfile {
 public:
  // Throws std::invalid_argument for a bad layout (Δs ≤ 0, n_w < 1, a window outside [x0, x1],
  // scalar names and units of different lengths).
  ChannelProfile(const HelicalFrame& frame, const AlongChannelBins& bins,
                 ProfileFields fields = {});
  ChannelProfile(const HelicalFrame& frame, const AcrossChannelBins& bins,
                 ProfileFields fields = {});

  // Adds one observation. Spans must have the particle count (scalars/love_weber: as declared).
  // Throws std::invalid_argument on a size mismatch. No allocation.
  void observe(const ObservedParticles& p);
  void reset();  // clears the sums, keeps the layout

  // The accumulated sums as one flat array (for checkpoints) and their exact restoration into a
  // profile of the same layout and fields; load_sums throws std::invalid_argument otherwise.
  std::vector<double> save_sums() const;
  void load_sums(const std::vector<double>& sums);

  ProfileData result() const;

  std::size_t bins() const { return volume_.size(); }
  std::size_t observations() const { return observations_; }
  const std::vector<Real>& bin_volume() const { return volume_; }  // [m³]
  Real window_s() const { return s_window_; }  // (b): centre of the window at the last observation

 private:
  struct Kinematics;
  void check(const ObservedParticles& p) const;
  void deposit(std::size_t bin, Real vol, Real frac, const Kinematics& k,
               const ObservedParticles& p, std::size_t i);
  void observe_along(const ObservedParticles& p);
  void observe_across(const ObservedParticles& p);
  void allocate();

  HelicalFrame frame_;
  bool along_;
  ProfileFields fields_;
  // (a)
  Real ds_ = 0.30;
  long k_first_ = 0;  // bin 0 is [k_first Δs, (k_first + 1) Δs)
  // (b)
  AcrossChannelBins across_;
  Real x_window_ = 0;
  Real s_window_ = 0;
  std::optional<SphereSampling> sampling_;

  std::vector<Real> volume_;
  std::size_t observations_ = 0;
  std::vector<Real> solid_, centres_;
  std::vector<Real> sum_v_[6], sum_v2_[6];  // lab r, l, w; screw r, l, w
  std::vector<std::vector<Real>> sum_scalar_;
  std::vector<Real> sum_tensor_;  // 9 per bin
};

}  // namespace fz::dem
