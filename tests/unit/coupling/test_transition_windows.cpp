// The transition windows (coupling/transition/transition_windows.hpp) on constructed
// observations: pellets held at known places in the seed's channel, a coordination that is k at
// observation k, the mass beyond the flow section rising linearly in time. Asserted: a window is
// complete after its observations and only the latest `kept` are kept; each window's
// coordination is the mean of its observations' values (k..k+2 -> k+1) and the window-mean bin
// the mean of the windows'; the mass flow is the slope of the mass over the complete windows'
// span; the saved state restored into a fresh value continues bit for bit like the uninterrupted
// one; clear() drops everything.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "coupling/transition/transition_windows.hpp"
#include "dem/observers/helical_coordinates.hpp"

namespace fz::coupling {
namespace {

using dem::Real;
using dem::Vec3;
constexpr Real kPi = std::numbers::pi_v<Real>;

dem::HelicalFrame seed_frame() {
  dem::HelicalFlightParams p;  // the seed's Table 2 screw, three leads
  p.barrel_radius = 0.0254;
  p.root_radius = 0.0254 - 0.01016;
  p.lead = 0.0508;
  p.thickness = 0.00508;
  p.thickness_kind = dem::FlightThickness::Normal;
  p.starts = 1;
  p.x0 = 0.0;
  p.x1 = 3 * 0.0508;
  return dem::HelicalFrame(p);
}

// Pellets of 1 mm radius at mid-depth along the lab angle 0, each well inside one turn's bin
// (bins of one turn, ds = 2 pi) and away from the flanks.
std::vector<Vec3> placed_pellets(const dem::HelicalFrame& f) {
  std::vector<Vec3> out;
  const Real r = f.root_radius() + 0.5 * f.depth();
  for (Real x = 0.005; x < f.x1() - 0.005; x += 0.0021) {
    const Vec3 c(x, r, 0);
    const auto h = f.locate(c, 0.0);
    const Real in_turn = h.s / (2 * kPi) - std::floor(h.s / (2 * kPi));
    if (h.xi > 0.3 && h.xi < 0.7 && in_turn > 0.3 && in_turn < 0.7) out.push_back(c);
  }
  return out;
}

struct Observer {
  std::vector<Vec3> x, v;
  std::vector<Real> radius;
  std::vector<double> z;
  std::vector<Eigen::Matrix3d> lw;
  explicit Observer(std::vector<Vec3> at)
      : x(std::move(at)), v(x.size(), Vec3::Zero()), radius(x.size(), 0.001), z(x.size()),
        lw(x.size(), -1e-4 * Eigen::Matrix3d::Identity()) {}
  // Observation k: coordination k for every pellet.
  void feed(TransitionWindows& w, int k) {
    std::fill(z.begin(), z.end(), static_cast<double>(k));
    const std::span<const double> scalars_all[] = {std::span<const double>(z)};
    dem::ObservedParticles obs;
    obs.x = x;
    obs.v = v;
    obs.radius = radius;
    obs.scalars = std::span<const std::span<const double>>(scalars_all, 1);
    obs.love_weber = lw;
    const double t = 0.1 * k, mass = 0.5 + 0.02 * t;  // 0.02 kg/s through the section
    w.observe(obs, t, mass, 0.25 * k);
  }
};

dem::ChannelProfile turn_bins(const dem::HelicalFrame& f) {
  dem::ProfileFields fields;
  fields.scalar_names = {"coordination"};
  fields.scalar_units = {"1"};
  fields.love_weber = true;
  dem::AlongChannelBins along;
  along.ds = 2 * kPi;
  return dem::ChannelProfile(f, along, fields);
}

TEST(TransitionWindows, KeepsTheLatestCompleteWindowsWithTheirMeansAndMassFlow) {
  const auto frame = seed_frame();
  Observer o(placed_pellets(frame));
  ASSERT_GE(o.x.size(), 6u);
  TransitionWindowSettings s;
  s.observations_per_window = 3;
  s.kept = 2;
  s.bin_width = 2 * kPi * frame.helix_b();
  TransitionWindows w(turn_bins(frame), s);
  for (int k = 1; k <= 8; ++k) o.feed(w, k);
  ASSERT_EQ(w.complete().size(), 2u);  // 1-3, 4-6; 7-8 still filling
  o.feed(w, 9);
  ASSERT_EQ(w.complete().size(), 2u);  // 4-6 and 7-9, the first dropped
  EXPECT_DOUBLE_EQ(w.time_first(), 0.4);
  EXPECT_DOUBLE_EQ(w.time_last(), 0.9);
  EXPECT_NEAR(w.mass_flow(), 0.02, 1e-12);
  const auto a = w.axial_profiles();
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].label, "turns 1.00-1.50 (t = 0.4-0.6 s)");
  std::size_t occupied = 0;
  for (std::size_t k = 0; k < a[0].x.size(); ++k) {
    EXPECT_DOUBLE_EQ(a[0].width[k], s.bin_width);
    if (!(a[0].packing[k] > 0)) continue;
    ++occupied;
    EXPECT_NEAR(a[0].coordination[k], 5.0, 1e-12);  // mean of 4, 5, 6
    EXPECT_NEAR(a[1].coordination[k], 8.0, 1e-12);  // mean of 7, 8, 9
    EXPECT_EQ(a[0].packing[k], a[1].packing[k]);    // the same pellets in both
    EXPECT_GT(a[0].axial_stress[k], 0.0);           // -sigma_xx of a compressive moment
    const auto b = w.mean_at(a[0].x[k]);
    EXPECT_EQ(b.bin, k);
    EXPECT_NEAR(b.coordination, 6.5, 1e-12);
    EXPECT_EQ(b.packing, a[0].packing[k]);
    EXPECT_NEAR(b.axial_stress, a[0].axial_stress[k], 1e-12 * b.axial_stress);
  }
  EXPECT_EQ(occupied, 3u);  // one bin per turn, every turn holds pellets
  w.clear();
  EXPECT_TRUE(w.complete().empty());
  EXPECT_TRUE(std::isnan(w.mass_flow()));
  EXPECT_TRUE(w.axial_profiles().empty());
}

TEST(TransitionWindows, RestoredStateContinuesBitForBit) {
  const auto frame = seed_frame();
  Observer o(placed_pellets(frame));
  TransitionWindowSettings s;
  s.observations_per_window = 3;
  s.kept = 2;
  s.bin_width = 2 * kPi * frame.helix_b();
  TransitionWindows straight(turn_bins(frame), s), resumed(turn_bins(frame), s);
  for (int k = 1; k <= 8; ++k) o.feed(straight, k);
  const auto saved = straight.save();
  ASSERT_EQ(saved.complete.size(), 2u);
  ASSERT_TRUE(saved.filling.has_value());  // 7-8
  resumed.restore(saved);
  for (int k = 9; k <= 10; ++k) {
    o.feed(straight, k);
    o.feed(resumed, k);
  }
  const auto a = straight.axial_profiles(), b = resumed.axial_profiles();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t w = 0; w < a.size(); ++w) {
    EXPECT_EQ(a[w].label, b[w].label);
    for (std::size_t k = 0; k < a[w].x.size(); ++k) {
      EXPECT_TRUE(a[w].packing[k] == b[w].packing[k] ||
                  (std::isnan(a[w].packing[k]) && std::isnan(b[w].packing[k])));
      EXPECT_TRUE(a[w].coordination[k] == b[w].coordination[k] ||
                  (std::isnan(a[w].coordination[k]) && std::isnan(b[w].coordination[k])));
    }
  }
  EXPECT_EQ(straight.mass_flow(), resumed.mass_flow());
  // Sums of another layout are refused.
  TransitionWindows::State bad = saved;
  bad.complete.front().sums.pop_back();
  EXPECT_THROW(resumed.restore(bad), std::invalid_argument);
  EXPECT_THROW(TransitionWindows(turn_bins(frame), TransitionWindowSettings{0, 1, 0, false}),
               std::invalid_argument);
}

}  // namespace
}  // namespace fz::coupling
