// ChannelProfile: analytic bin volumes against Monte Carlo (Cartesian points, classified by the
// flight's own inside() test), exact counts for pellets at known places, packing fraction of a
// uniformly (randomly) filled channel against its solid fraction, a rigid rotation with the screw
// at rest in the screw frame in every bin, scalar means and the Love–Weber stress sign.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "dem/observers/channel_profile.hpp"
#include "dem/walls/helical_flight.hpp"

using fz::dem::AcrossChannelBins;
using fz::dem::AlongChannelBins;
using fz::dem::ChannelProfile;
using fz::dem::FlightThickness;
using fz::dem::HelicalFlight;
using fz::dem::HelicalFlightParams;
using fz::dem::HelicalFrame;
using fz::dem::ObservedParticles;
using fz::dem::ProfileData;
using fz::dem::ProfileFields;
using fz::dem::Real;
using fz::dem::Vec3;

namespace {
constexpr Real kPi = std::numbers::pi_v<Real>;

HelicalFlightParams table2(int starts = 1, Real leads = 7) {
  HelicalFlightParams p;
  p.barrel_radius = 0.0254;
  p.root_radius = 0.0254 - 0.01016;
  p.lead = 0.0508;
  p.thickness = 0.00508;
  p.thickness_kind = FlightThickness::Normal;
  p.starts = starts;
  p.start_angle = 0.3;
  p.x0 = 0.0;
  p.x1 = leads * 0.0508;
  return p;
}

// Quasi-random points in [0,1)³ (additive recurrence with the 3-D golden ratio).
struct R3 {
  Real a[3], u[3] = {0.5, 0.5, 0.5};
  R3() {
    const Real g = 1.22074408460575947536;
    a[0] = 1 / g;
    a[1] = 1 / (g * g);
    a[2] = 1 / (g * g * g);
  }
  Vec3 next() {
    for (int k = 0; k < 3; ++k) u[k] = std::fmod(u[k] + a[k], 1.0);
    return Vec3(u[0], u[1], u[2]);
  }
};

// Monte Carlo volume of each bin: Cartesian points in the box x ∈ [xa, xb], (u, v) ∈ [ua, ub] ×
// [va, vb] along (e_r, e_θ) at the lab angle tc, in the channel iff inside the annulus, x ∈
// [x0, x1] and not inside the flight (the flight's own test); `bin(p)` returns the bin or −1.
struct McBox {
  Real xa, xb, tc, ua, ub, va, vb;
};
template <class BinOf>
std::vector<Real> monte_carlo(const HelicalFlight& f, const McBox& box, std::size_t bins, long n,
                              BinOf bin) {
  const auto& q = f.params();
  std::vector<Real> v(bins, 0);
  R3 seq;
  const Real c = std::cos(box.tc), s = std::sin(box.tc);
  const Real cell = (box.xb - box.xa) * (box.ub - box.ua) * (box.vb - box.va) / n;
  for (long i = 0; i < n; ++i) {
    const Vec3 u = seq.next();
    const Real a = box.ua + (box.ub - box.ua) * u[1], b = box.va + (box.vb - box.va) * u[2];
    const Vec3 p(box.xa + (box.xb - box.xa) * u[0], a * c - b * s, a * s + b * c);
    const Real r = std::hypot(p.y(), p.z());
    if (r < q.root_radius || r > q.barrel_radius || p.x() < q.x0 || p.x() > q.x1 || f.inside(p))
      continue;
    const long k = bin(p);
    if (k >= 0 && k < static_cast<long>(bins)) v[k] += cell;
  }
  return v;
}

Vec3 random_channel_point(const HelicalFlight& f, std::mt19937_64& rng, Real xa, Real xb) {
  const auto& p = f.params();
  std::uniform_real_distribution<Real> ux(xa, xb), ut(-kPi, kPi),
      ur2(p.root_radius * p.root_radius, p.barrel_radius * p.barrel_radius);
  for (;;) {
    const Real r = std::sqrt(ur2(rng)), t = ut(rng);
    const Vec3 x(ux(rng), r * std::cos(t), r * std::sin(t));
    if (!f.inside(x)) return x;
  }
}

ObservedParticles view(const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                       const std::vector<Real>& r, Real angle = 0, Real omega = 0) {
  ObservedParticles p;
  p.x = x;
  p.v = v;
  p.radius = r;
  p.screw_angle = angle;
  p.omega = omega;
  return p;
}
}  // namespace

TEST(ChannelProfile, AlongChannelBinVolumesMatchMonteCarlo) {
  for (int starts : {1, 2}) {
    const HelicalFlight flight(table2(starts, starts == 1 ? 2 : 1));
    const HelicalFrame frame(flight);
    const ChannelProfile prof(frame, AlongChannelBins{});
    const ProfileData d = prof.result();
    const auto& lo = d.column("s_lo").values;
    // Analytic formula for a full bin: n (L/n − a) Δs (R_b² − R_r²)/2.
    const Real full = starts * frame.channel_width() * 0.30 * 0.5 *
                      (std::pow(frame.barrel_radius(), 2) - std::pow(frame.root_radius(), 2));
    // Bins whose channel lies wholly in [x0, x1] (s ∈ [W/2b, s_end − W/2b]) are full ones.
    const Real edge = frame.channel_width() / (2 * frame.helix_b());
    int full_bins = 0;
    for (std::size_t k = 0; k < d.bins; ++k) {
      if (lo[k] < edge || lo[k] + 0.30 > frame.s_end() - edge) continue;
      EXPECT_NEAR(prof.bin_volume()[k], full, 1e-12 * full);
      ++full_bins;
    }
    EXPECT_GT(full_bins, 5);
    // Total = channel volume in [x0, x1]: annulus minus the flight's solid (a/P of each section).
    Real total = 0;
    for (Real v : prof.bin_volume()) total += v;
    const Real annulus =
        kPi * (std::pow(frame.barrel_radius(), 2) - std::pow(frame.root_radius(), 2));
    EXPECT_NEAR(total, annulus * (frame.x1() - frame.x0()) * frame.channel_width() / frame.pitch(),
                1e-12 * total);
    const Real R = frame.barrel_radius();
    const McBox box{frame.x0(), frame.x1(), 0, -R, R, -R, R};
    const std::vector<Real> mc = monte_carlo(flight, box, d.bins, 10'000'000, [&](const Vec3& p) {
      const Real s = frame.locate(p, 0).s;
      return static_cast<long>(std::floor((s - lo[0]) / 0.30));
    });
    Real worst = 0;
    for (std::size_t k = 0; k < d.bins; ++k) {
      EXPECT_NEAR(mc[k], prof.bin_volume()[k], 1e-3 * full) << "bin " << k << " starts " << starts;
      worst = std::max(worst, std::abs(mc[k] - prof.bin_volume()[k]) / full);
    }
    std::printf(
        "[ profile ] along-channel bins, %d start(s): %zu bins, worst |MC − analytic| = "
        "%.1e of a full bin\n",
        starts, d.bins, worst);
  }
}

TEST(ChannelProfile, AcrossChannelBinVolumesMatchMonteCarlo) {
  const HelicalFlight flight(table2(1, 5));
  const HelicalFrame frame(flight);
  AcrossChannelBins ab;
  ab.n_w = 5;
  ab.n_h = 2;
  const ChannelProfile prof(frame, ab);
  EXPECT_NEAR(frame.axial_at_s(prof.window_s()), 2.5 * 0.0508, 1e-15);
  const Real slo = prof.window_s() - 0.15, shi = prof.window_s() + 0.15;
  // A box around the window: its sector (lab angle of the centre line ± 0.16 rad) over one pitch
  // and the window's axial drift either side.
  const Real xw = frame.axial_at_s(prof.window_s()), b = frame.helix_b();
  const Real tc = frame.theta_at(prof.window_s(), 0), Rb = frame.barrel_radius();
  const McBox box{xw - frame.pitch() / 2 - 0.2 * b,
                  xw + frame.pitch() / 2 + 0.2 * b,
                  tc,
                  frame.root_radius() * std::cos(0.16),
                  Rb,
                  -Rb * std::sin(0.16),
                  Rb * std::sin(0.16)};
  const std::vector<Real> mc =
      monte_carlo(flight, box, prof.bins(), 4'000'000, [&](const Vec3& p) -> long {
        const auto h = frame.locate(p, 0);
        if (h.s < slo || h.s >= shi || h.xi < 0 || h.xi >= 1) return -1;
        const int iw = static_cast<int>(h.xi * 5),
                  ih = static_cast<int>(h.depth / frame.depth() * 2);
        return ih * 5 + iw;
      });
  Real total = 0;
  for (std::size_t k = 0; k < prof.bins(); ++k) {
    total += prof.bin_volume()[k];
    EXPECT_NEAR(mc[k], prof.bin_volume()[k], 1e-3 * prof.bin_volume()[k]) << "bin " << k;
  }
  EXPECT_NEAR(total,
              frame.channel_width() * 0.30 * 0.5 *
                  (std::pow(frame.barrel_radius(), 2) - std::pow(frame.root_radius(), 2)),
              1e-15);
}

TEST(ChannelProfile, PelletsAtKnownPlacesGiveExactCounts) {
  const HelicalFlight flight(table2(2, 3));
  const HelicalFrame frame(flight);
  const Real angle = 0.77, rm = 0.5 * (frame.root_radius() + frame.barrel_radius());
  const Real radius = 0.4e-3;  // small enough to sit wholly inside one bin at bin centres
  // Along: k pellets (k = 1, 2, 3 cycling) at the centre of bin k, every channel.
  ChannelProfile along(frame, AlongChannelBins{});
  const auto lo = along.result().column("s_lo").values;
  std::vector<Vec3> x, v;
  std::vector<Real> r;
  std::vector<Real> expect(along.bins(), 0);
  for (std::size_t k = 0; k < along.bins(); ++k) {
    const Real s = lo[k] + 0.15;
    if (frame.axial_at_s(s) < frame.x0() + 0.01 || frame.axial_at_s(s) > frame.x1() - 0.01)
      continue;
    for (int m = 0; m < 1 + static_cast<int>(k % 3); ++m) {
      x.push_back(frame.to_lab(s + 0.01 * m, m % 2, 0.2 + 0.2 * m, rm + 1e-3 * m, angle));
      v.push_back(Vec3::Zero());
      r.push_back(radius);
      expect[k] += 1;
    }
  }
  along.observe(view(x, v, r, angle));
  along.observe(view(x, v, r, angle));
  const ProfileData d = along.result();
  const auto& counts = d.column("centres_per_observation").values;
  const auto& solid = d.column("solid_volume_sum").values;
  for (std::size_t k = 0; k < along.bins(); ++k) {
    EXPECT_EQ(counts[k], expect[k]) << "bin " << k;
    EXPECT_NEAR(solid[k], 2 * expect[k] * fz::dem::sphere_volume(radius), 1e-20);
  }
  EXPECT_EQ(d.observations, 2u);

  // Across: one pellet at the centre of each (ξ, depth) bin, both channels, + one outside.
  AcrossChannelBins ab;
  ab.n_w = 6;
  ab.n_h = 3;
  ab.x_position = 1.5 * 0.0508;
  ChannelProfile across(frame, ab);
  x.clear();
  v.clear();
  r.clear();
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 6; ++i)
      for (int ch = 0; ch < 2; ++ch) {
        const Real depth = frame.depth() * (j + 0.5) / 3;
        x.push_back(frame.to_lab(across.window_s() + 0.05 * (ch - 0.5), ch, (i + 0.5) / 6,
                                 frame.root_radius() + depth, angle));
        v.push_back(Vec3::Zero());
        r.push_back(radius);
      }
  x.push_back(frame.to_lab(across.window_s() + 0.2, 0, 0.5, rm, angle));  // outside the window
  v.push_back(Vec3::Zero());
  r.push_back(radius);
  across.observe(view(x, v, r, angle));
  const ProfileData e = across.result();
  for (std::size_t k = 0; k < across.bins(); ++k) {
    EXPECT_EQ(e.column("centre_count_sum").values[k], 2.0) << "bin " << k;
    EXPECT_NEAR(e.column("solid_volume_sum").values[k], 2 * fz::dem::sphere_volume(radius), 1e-20);
  }
}

TEST(ChannelProfile, UniformFillGivesItsSolidFraction) {
  // N overlapping spheres with uniformly random centres in the channel: the expected packing
  // fraction of any interior bin is N v / V_channel (the channel is invariant along s).
  const HelicalFlight flight(table2(1, 4));
  const HelicalFrame frame(flight);
  std::mt19937_64 rng(17);
  const int n = 200000;
  const Real radius = 1.5e-3;
  const Real vch = kPi * (std::pow(frame.barrel_radius(), 2) - std::pow(frame.root_radius(), 2)) *
                   (frame.x1() - frame.x0()) * frame.channel_width() / frame.pitch();
  std::vector<Vec3> x(n), v(n, Vec3::Zero());
  std::vector<Real> r(n, radius);
  for (auto& p : x) p = random_channel_point(flight, rng, frame.x0(), frame.x1());
  const Real phi = n * fz::dem::sphere_volume(radius) / vch;

  ChannelProfile along(frame, AlongChannelBins{});
  along.observe(view(x, v, r));
  const ProfileData d = along.result();
  const auto& pf = d.column("packing_fraction").values;
  const auto& xc = d.column("x_centre").values;
  int tested = 0;
  for (std::size_t k = 0; k < d.bins; ++k) {
    if (xc[k] < frame.x0() + frame.pitch() || xc[k] > frame.x1() - frame.pitch()) continue;
    const Real expected_count = n * along.bin_volume()[k] / vch;
    EXPECT_NEAR(pf[k], phi, 4 * phi / std::sqrt(expected_count)) << "bin " << k;
    ++tested;
  }
  EXPECT_GT(tested, 35);

  // Across, with small spheres so that the part of a sphere beyond the walls (dropped) is small.
  AcrossChannelBins ab;
  ab.n_w = 8;
  ab.n_h = 2;
  ab.ds = 1.0;
  std::vector<Real> rs(n, 0.2e-3);
  const Real phis = n * fz::dem::sphere_volume(0.2e-3) / vch;
  ChannelProfile across(frame, ab);
  across.observe(view(x, v, rs));
  const ProfileData e = across.result();
  for (std::size_t k = 0; k < e.bins; ++k) {
    const Real expected_count = n * across.bin_volume()[k] / vch;
    EXPECT_NEAR(e.column("packing_fraction").values[k], phis, 4 * phis / std::sqrt(expected_count))
        << "bin " << k;
  }
}

TEST(ChannelProfile, RigidRotationWithTheScrewIsAtRestInTheScrewFrame) {
  const HelicalFlight flight(table2(1, 4));
  const HelicalFrame frame(flight);
  const Real omega = -2 * kPi * 100 / 60, angle = -3.3;
  std::mt19937_64 rng(4);
  const int n = 30000;
  std::vector<Vec3> x(n), v(n);
  std::vector<Real> r(n, 1.5e-3), coord(n);
  std::vector<Eigen::Matrix3d> lw(n);
  for (int i = 0; i < n; ++i) {
    x[i] = random_channel_point(flight, rng, frame.x0(), frame.x1());
    v[i] = omega * Vec3::UnitX().cross(x[i]);
    coord[i] = 6.0;
    lw[i] = -2e-6 * Eigen::Matrix3d::Identity();  // compressive: l·f < 0
  }
  // (The random points were drawn in the unturned screw frame; turning them by `angle` keeps them
  // in the channel of the turned screw.)
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(angle, Vec3::UnitX()).toRotationMatrix();
  for (int i = 0; i < n; ++i) {
    x[i] = rot * x[i];
    v[i] = omega * Vec3::UnitX().cross(x[i]);
  }
  ProfileFields fields;
  fields.scalar_names = {"coordination_number"};
  fields.scalar_units = {"1"};
  fields.love_weber = true;
  const std::span<const double> spans[1] = {coord};
  AcrossChannelBins ab;
  ab.n_w = 6;
  ab.n_h = 2;
  ab.ds = 0.6;
  for (int layout = 0; layout < 2; ++layout) {
    ChannelProfile prof = layout == 0 ? ChannelProfile(frame, AlongChannelBins{}, fields)
                                      : ChannelProfile(frame, ab, fields);
    ObservedParticles p = view(x, v, r, angle, omega);
    p.scalars = spans;
    p.love_weber = lw;
    prof.observe(p);
    const ProfileData d = prof.result();
    for (const char* c : {"v_screw_radial", "v_screw_down", "v_screw_cross", "v_screw_down_rms"}) {
      for (std::size_t k = 0; k < d.bins; ++k) {
        if (d.column("solid_volume_sum").values[k] == 0) continue;
        EXPECT_NEAR(d.column(c).values[k], 0, 1e-12) << c << " bin " << k;
      }
    }
    for (std::size_t k = 0; k < d.bins; ++k) {
      if (d.column("solid_volume_sum").values[k] == 0) continue;
      EXPECT_NEAR(d.column("coordination_number").values[k], 6.0, 1e-10);
      EXPECT_LT(d.column("v_lab_down").values[k],
                0);  // the flights' own motion, seen from the barrel
      // Stress: tension-positive, p = −tr σ /3 > 0 for these compressive tensors, and the sum is
      // the volume share of each pellet's tensor.
      const Real p_k = d.column("pressure").values[k];
      EXPECT_GT(p_k, 0);
      const Real shares = d.column("solid_volume_sum").values[k] / fz::dem::sphere_volume(1.5e-3);
      EXPECT_NEAR(d.column("love_weber_sum").values[9 * k], -2e-6 * shares, 1e-15);
      EXPECT_NEAR(p_k, 2e-6 * shares / prof.bin_volume()[k], 1e-9 * p_k);
    }
  }
}

TEST(ChannelProfile, RejectsBadInput) {
  const HelicalFrame frame{HelicalFlight(table2(1, 4))};
  EXPECT_THROW(ChannelProfile(frame, AlongChannelBins{-1.0}), std::invalid_argument);
  AcrossChannelBins ab;
  ab.x_position = 0.001;
  EXPECT_THROW(ChannelProfile(frame, ab), std::invalid_argument);
  ChannelProfile prof(frame, AlongChannelBins{});
  std::vector<Vec3> x(3, Vec3(0.05, 0.02, 0)), v(2);
  std::vector<Real> r(3, 1e-3);
  EXPECT_THROW(prof.observe(view(x, v, r)), std::invalid_argument);
}

TEST(ChannelProfile, LabFixedWindowFollowsItsLabAngle) {
  const HelicalFrame frame{HelicalFlight(table2(1, 5))};
  AcrossChannelBins ab;
  ab.lab_angle = -kPi / 2;  // the bottom of the barrel
  ChannelProfile prof(frame, ab);
  const std::vector<Vec3> none;
  const std::vector<Real> no_r;
  for (Real angle : {0.0, -0.5, -2.0, -7.0}) {
    prof.observe(view(none, none, no_r, angle));
    // The window's centre line is at the lab angle, within half a pitch of 2.5 D_b.
    const Real lab = frame.theta_at(prof.window_s(), 0) + angle;
    EXPECT_NEAR(std::remainder(lab - ab.lab_angle.value(), 2 * kPi), 0, 1e-12);
    EXPECT_LE(std::abs(frame.axial_at_s(prof.window_s()) - 2.5 * 0.0508), frame.pitch() / 2);
  }
  EXPECT_EQ(prof.observations(), 4u);
}
