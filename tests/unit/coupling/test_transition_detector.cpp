// The plug-onset detector (coupling/transition/transition_detector.*): a planted step in packing
// and coordination is found within one bin; one noisy bin above the thresholds is not a plug;
// a profile below the thresholds gives "none" with the right maxima and where; the spread of the
// location between windows enters the uncertainty, in quadrature with half a bin width; a bin
// exactly at the thresholds passes, a NaN inside a plug run breaks it.
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/transition/transition_detector.hpp"

namespace fz::coupling {
namespace {

// The seed's channel: D_b = L = 50.8 mm; 7 turns; bins of 1/8 turn.
constexpr double kDb = 0.0508, kLead = 0.0508;
constexpr int kBins = 56;
constexpr double kWidth = 7 * kLead / kBins;

AxialProfile loose(const std::string& label) {
  AxialProfile p;
  p.label = label;
  for (int i = 0; i < kBins; ++i) {
    p.x.push_back((i + 0.5) * kWidth);
    p.width.push_back(kWidth);
    // loose and granular: packing 0.50-0.54, coordination 3.0-3.6 with a little ripple
    p.packing.push_back(0.52 + 0.02 * std::sin(1.3 * i));
    p.coordination.push_back(3.3 + 0.3 * std::cos(0.7 * i));
  }
  return p;
}

// Packing 0.61 and coordination 5.2 from x_step on.
AxialProfile stepped(double x_step, const std::string& label = "w") {
  AxialProfile p = loose(label);
  for (int i = 0; i < kBins; ++i)
    if (p.x[i] - 0.5 * kWidth >= x_step - 1e-12) p.packing[i] = 0.61, p.coordination[i] = 5.2;
  return p;
}

const ChannelScale kScale{kDb, kLead, 0.0};

TEST(Transition, PlantedStepIsFoundWithinOneBin) {
  const double x_step = 3.25 * kLead;  // 3 1/4 turns, on a bin edge
  const auto r = detect_transition({stepped(x_step, "rev 5"), stepped(x_step, "rev 6")}, {}, kScale);
  ASSERT_TRUE(r.found) << r.describe();
  EXPECT_LE(std::abs(r.x - x_step), kWidth);
  EXPECT_NEAR(r.x, x_step + 0.5 * kWidth, 1e-12);  // the centre of the first plug bin
  EXPECT_NEAR(r.x_over_d, r.x / kDb, 1e-12);
  EXPECT_NEAR(r.turns, r.x / kLead, 1e-12);
  EXPECT_DOUBLE_EQ(r.half_bin, 0.5 * kWidth);
  EXPECT_DOUBLE_EQ(r.window_spread, 0.0);
  EXPECT_NEAR(r.uncertainty_x_over_d, 0.5 * kWidth / kDb, 1e-12);
  EXPECT_EQ(r.windows_found, 2u);
  EXPECT_DOUBLE_EQ(r.sustain_length, 0.5 * kLead);  // default: half a turn
  EXPECT_NE(r.describe().find("plug onset"), std::string::npos);

  // A step inside a bin (not on an edge) is still found within one bin.
  const double x_mid = 2.6 * kLead;
  AxialProfile w = loose("mid");
  for (int i = 0; i < kBins; ++i) {
    const double lo = w.x[i] - 0.5 * kWidth, hi = w.x[i] + 0.5 * kWidth;
    const double frac = std::clamp((hi - x_mid) / kWidth, 0.0, 1.0);  // bin average
    w.packing[i] = (1 - frac) * w.packing[i] + frac * 0.61;
    w.coordination[i] = (1 - frac) * w.coordination[i] + frac * 5.2;
    (void)lo;
  }
  const auto m = detect_transition({w}, {}, kScale);
  ASSERT_TRUE(m.found);
  EXPECT_LE(std::abs(m.x - x_mid), kWidth);
}

TEST(Transition, OneNoisyBinAboveTheThresholdsIsIgnored) {
  AxialProfile w = loose("noisy");
  w.packing[10] = 0.66, w.coordination[10] = 6.0;  // one bin: 1/8 turn < sustain of 1/2 turn
  w.packing[30] = 0.62, w.coordination[30] = 5.0;
  w.packing[31] = 0.62, w.coordination[31] = 5.0;  // two bins: 1/4 turn, still too short
  const auto r = detect_transition({w}, {}, kScale);
  EXPECT_FALSE(r.found) << r.describe();
  // With a sustain length of one bin the noisy bin would be taken.
  TransitionCriteria one_bin;
  one_bin.sustain_length = kWidth;
  const auto s = detect_transition({w}, one_bin, kScale);
  ASSERT_TRUE(s.found);
  EXPECT_NEAR(s.x, w.x[10], 1e-12);
  // A passing run cut off by the domain end is not confirmed.
  AxialProfile e = loose("end");
  for (int i = kBins - 3; i < kBins; ++i) e.packing[i] = 0.62, e.coordination[i] = 5.0;
  EXPECT_FALSE(detect_transition({e}, {}, kScale).found);
  // Packing alone is not enough: both criteria must hold.
  AxialProfile p = stepped(kLead);
  for (int i = 0; i < kBins; ++i) p.coordination[i] = 4.4;
  EXPECT_FALSE(detect_transition({p}, {}, kScale).found);
}

TEST(Transition, BelowTheThresholdsIsNoneWithTheRightMaxima) {
  AxialProfile a = loose("a"), b = loose("b");
  a.packing[20] = 0.575, b.packing[20] = 0.565;            // mean 0.570 at bin 20
  a.coordination[41] = 4.45, b.coordination[41] = 4.35;    // mean 4.40 at bin 41
  b.packing[5] = std::nan("");                             // an empty bin is skipped
  const auto r = detect_transition({a, b}, {}, kScale);
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.windows_found, 0u);
  EXPECT_NEAR(r.max_packing, 0.570, 1e-12);
  EXPECT_NEAR(r.max_packing_x, a.x[20], 1e-12);
  EXPECT_NEAR(r.max_coordination, 4.40, 1e-12);
  EXPECT_NEAR(r.max_coordination_x, a.x[41], 1e-12);
  EXPECT_NE(r.describe().find("none inside the DEM domain"), std::string::npos);
  EXPECT_NE(r.describe().find("0.57"), std::string::npos);
}

// The thresholds are inclusive (packing >= min_packing, coordination >= min_coordination): a plug
// whose first bin sits exactly at both defaults starts there; a hair below, one bin later.
TEST(Transition, ABinExactlyAtTheThresholdsPasses) {
  const TransitionCriteria c;
  ASSERT_EQ(c.min_packing, 0.58);
  ASSERT_EQ(c.min_coordination, 4.5);
  const double x_step = 3.0 * kLead;
  const int first = static_cast<int>(std::lround(x_step / kWidth));  // bin 24 starts at 3 turns
  AxialProfile w = stepped(x_step, "at");
  ASSERT_EQ(w.packing[first], 0.61);
  ASSERT_EQ(w.packing[first - 1], loose("x").packing[first - 1]);
  w.packing[first] = 0.58, w.coordination[first] = 4.5;
  const auto at = detect_transition({w}, c, kScale);
  ASSERT_TRUE(at.found) << at.describe();
  EXPECT_NEAR(at.x, w.x[first], 1e-12);
  AxialProfile p = w;
  p.packing[first] = std::nextafter(0.58, 0.0);
  const auto below_packing = detect_transition({p}, c, kScale);
  ASSERT_TRUE(below_packing.found);
  EXPECT_NEAR(below_packing.x, w.x[first + 1], 1e-12);
  AxialProfile z = w;
  z.coordination[first] = std::nextafter(4.5, 0.0);
  const auto below_coordination = detect_transition({z}, c, kScale);
  ASSERT_TRUE(below_coordination.found);
  EXPECT_NEAR(below_coordination.x, w.x[first + 1], 1e-12);
}

// A NaN (an empty bin) inside a plug breaks the run: it neither passes nor is skipped over. The
// plug from 3 turns with a NaN packing in its third bin leaves a run of two bins (1/4 turn, short
// of the half-turn sustain length) and the run after the NaN, which is where the onset lands.
TEST(Transition, ANaNInsideAPlugRunBreaksTheRun) {
  const double x_step = 3.0 * kLead;
  const int first = static_cast<int>(std::lround(x_step / kWidth));
  for (const auto onset : {TransitionCriteria::Onset::first, TransitionCriteria::Onset::persistent}) {
    TransitionCriteria c;
    c.onset = onset;
    AxialProfile w = stepped(x_step, "nan");
    ASSERT_TRUE(detect_transition({w}, c, kScale).found);
    EXPECT_NEAR(detect_transition({w}, c, kScale).x, w.x[first], 1e-12);
    w.packing[first + 2] = std::nan("");
    const auto r = detect_transition({w}, c, kScale);
    ASSERT_TRUE(r.found) << r.describe();
    EXPECT_NEAR(r.x, w.x[first + 3], 1e-12);
    AxialProfile zc = stepped(x_step, "nan z");
    zc.coordination[first + 2] = std::nan("");
    EXPECT_NEAR(detect_transition({zc}, c, kScale).x, w.x[first + 3], 1e-12);
  }
}

TEST(Transition, WindowSpreadEntersTheUncertainty) {
  // Three windows with the step at 2, 2.5 and 3 turns: mean 2.5 turns + half a bin.
  const auto r = detect_transition(
      {stepped(2.0 * kLead, "r4"), stepped(2.5 * kLead, "r5"), stepped(3.0 * kLead, "r6")}, {},
      kScale);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.x, 2.5 * kLead + 0.5 * kWidth, 1e-12);
  EXPECT_NEAR(r.window_spread, 0.5 * kLead, 1e-12);  // half the range
  EXPECT_NEAR(r.uncertainty_x, std::hypot(0.5 * kWidth, 0.5 * kLead), 1e-12);
  EXPECT_NEAR(r.uncertainty_x_over_d, r.uncertainty_x / kDb, 1e-12);
  EXPECT_GT(r.uncertainty_x, 0.5 * kWidth);
  ASSERT_EQ(r.window_x.size(), 3u);
  EXPECT_NEAR(*r.window_x[0], 2.0 * kLead + 0.5 * kWidth, 1e-12);

  // One window without a plug: not found unless fewer windows are required.
  const std::vector<AxialProfile> mixed = {stepped(2.0 * kLead), loose("none"),
                                           stepped(2.0 * kLead)};
  EXPECT_FALSE(detect_transition(mixed, {}, kScale).found);
  TransitionCriteria two;
  two.windows_required = 2;
  const auto m = detect_transition(mixed, two, kScale);
  EXPECT_TRUE(m.found);
  EXPECT_EQ(m.windows_found, 2u);
  EXPECT_FALSE(m.window_x[1].has_value());
}

TEST(Transition, OptionalCriteriaAndMalformedInput) {
  AxialProfile w = stepped(kLead);
  TransitionCriteria c;
  c.min_pressure = 500.0;
  EXPECT_THROW(detect_transition({w}, c, kScale), std::invalid_argument);  // no pressure field
  w.pressure.assign(kBins, 100.0);
  for (int i = 0; i < kBins; ++i)
    if (w.x[i] > 4 * kLead) w.pressure[i] = 800.0;  // stress builds up later than the packing
  const auto r = detect_transition({w}, c, kScale);
  ASSERT_TRUE(r.found);
  EXPECT_GT(r.x, 4 * kLead);
  EXPECT_LT(r.x, 4 * kLead + kWidth);
  c.max_fluctuation = 0.2;
  w.fluctuation.assign(kBins, 3.0);  // granular everywhere
  EXPECT_FALSE(detect_transition({w}, c, kScale).found);

  AxialProfile bad = loose("bad");
  bad.packing.pop_back();
  EXPECT_THROW(detect_transition({bad}, {}, kScale), std::invalid_argument);
  AxialProfile shifted = loose("shifted");
  shifted.x[3] += 1e-4;
  EXPECT_THROW(detect_transition({loose("a"), shifted}, {}, kScale), std::invalid_argument);
  TransitionCriteria silly;
  silly.min_packing = 0.8;
  EXPECT_THROW(detect_transition({loose("a")}, silly, kScale), std::invalid_argument);
  EXPECT_THROW(detect_transition({}, {}, kScale), std::invalid_argument);
}

// A bed packed under the hopper (turns 1-2.5 pass), loose from there, and a plug from 5 turns to
// the end: the first rule takes the intake, the persistent rule the plug that reaches the end.
TEST(Transition, PersistentOnsetIsThePlugThatHoldsToTheDomainsEnd) {
  AxialProfile w = stepped(5.0 * kLead, "w");
  for (int i = 0; i < kBins; ++i)
    if (w.x[i] > 1.0 * kLead && w.x[i] < 2.5 * kLead) w.packing[i] = 0.60, w.coordination[i] = 4.8;
  TransitionCriteria first;
  first.onset = TransitionCriteria::Onset::first;
  const auto a = detect_transition({w}, first, kScale);
  ASSERT_TRUE(a.found);
  EXPECT_NEAR(a.x, 1.0 * kLead + 0.5 * kWidth, 1e-12);  // the intake
  TransitionCriteria persistent;
  persistent.onset = TransitionCriteria::Onset::persistent;
  const auto b = detect_transition({w}, persistent, kScale);
  ASSERT_TRUE(b.found) << b.describe();
  EXPECT_NEAR(b.x, 5.0 * kLead + 0.5 * kWidth, 1e-12);  // the plug's first bin

  // The intake alone (nothing dense downstream): first finds it, persistent reports none.
  AxialProfile intake = loose("intake");
  for (int i = 0; i < kBins; ++i)
    if (intake.x[i] > 1.0 * kLead && intake.x[i] < 2.5 * kLead)
      intake.packing[i] = 0.60, intake.coordination[i] = 4.8;
  EXPECT_TRUE(detect_transition({intake}, first, kScale).found);
  EXPECT_FALSE(detect_transition({intake}, persistent, kScale).found);

  // The plug need only reach within the sustain length of domain_end: bins past the DEM's end
  // (here loose beyond 6.5 turns) do not break it; past that margin they do.
  AxialProfile cut = stepped(5.0 * kLead, "cut");
  for (int i = 0; i < kBins; ++i)
    if (cut.x[i] > 6.5 * kLead) cut.packing[i] = 0.3, cut.coordination[i] = 2.0;
  persistent.domain_end = 6.75 * kLead;  // the plug ends 1/4 turn short: within L/2
  const auto c = detect_transition({cut}, persistent, kScale);
  ASSERT_TRUE(c.found) << c.describe();
  EXPECT_NEAR(c.x, 5.0 * kLead + 0.5 * kWidth, 1e-12);
  persistent.domain_end = 7.0 * kLead + 1e-3;  // 1/2 turn + 1 mm short: out
  EXPECT_FALSE(detect_transition({cut}, persistent, kScale).found);
}

}  // namespace
}  // namespace fz::coupling
