// The channel plug criteria of the detector (coupling/transition/transition_detector.hpp,
// docs/coupling.md §1.1) on constructed profiles: a loose upstream part and, from a known bin
// on, a bed that is full (packing 0.95 of the channel's reference packing or more), carries load
// through a connected network (backbone coordination 5) and whose axial stress exceeds the
// threshold and rises downstream. The transition is found at that bin; each criterion failing
// alone, over the first bins of the bed, moves it downstream by exactly those bins, and failing
// over the whole bed removes it; a falling stress removes it; the bulk criteria on the same
// profile (the mechanical coordination with its rattlers, 3.6 here) find nothing.
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/transition/transition_detector.hpp"

namespace fz::coupling {
namespace {

constexpr double kDb = 0.0508, kLead = 0.0508;
constexpr int kBins = 56;  // seven turns, eight bins a turn
constexpr double kWidth = 7 * kLead / kBins;
constexpr int kStep = 30;  // the bed starts at bin 30
constexpr double kRef = 0.49, kFill = 0.95;  // threshold 0.4655
const ChannelScale kScale{kDb, kLead, 0.0};

AxialProfile profile(double stress_slope = 1) {
  AxialProfile p;
  p.label.push_back('w');  // not = "w": GCC 12 misreads that assignment (-Wrestrict)
  for (int i = 0; i < kBins; ++i) {
    const double x = (i + 0.5) * kWidth;
    const bool bed = i >= kStep;
    p.x.push_back(x);
    p.width.push_back(kWidth);
    p.packing.push_back(bed ? 0.475 + 0.003 * std::sin(1.7 * i) : 0.38);
    p.coordination.push_back(bed ? 3.6 : 2.5);  // rattlers counted: below 4.5 everywhere
    p.backbone_coordination.push_back(bed ? 5.0 + 0.1 * std::cos(i) : 3.2);
    // Exponential build-up along the bed from 800 Pa (Darnell–Mol's ln P linear in x), or, with
    // stress_slope = -1, a fall from 8 kPa that stays above 2 kPa; 40 Pa of the loose bed's
    // weight upstream.
    const double l = (i - kStep) * kWidth;
    p.axial_stress.push_back(!bed ? 40.0
                             : stress_slope > 0 ? 800 * std::exp(8.0 * l)
                                                : 8000 * std::exp(-8.0 * l));
  }
  return p;
}

TransitionCriteria channel() {
  TransitionCriteria c;
  c.reference_packing = kRef;
  c.min_fill_fraction = kFill;
  c.backbone = true;
  c.min_coordination = 4.5;
  c.min_axial_stress = 500;
  c.stress_rises = true;
  c.onset = TransitionCriteria::Onset::persistent;
  return c;
}

double bin_x(int i) { return (i + 0.5) * kWidth; }

TEST(ChannelCriteria, TransitionAtTheKnownBin) {
  const auto r = detect_transition({profile(), profile()}, channel(), kScale);
  ASSERT_TRUE(r.found) << r.describe();
  EXPECT_NEAR(r.x, bin_x(kStep), 1e-12);
  EXPECT_DOUBLE_EQ(r.packing_threshold, kFill * kRef);
  EXPECT_NEAR(r.max_coordination, 5.1, 1e-3);  // the backbone's, not the mechanical 3.6
  // The bulk criteria on the same bins: no plug (mechanical coordination 3.6 < 4.5).
  TransitionCriteria bulk;
  bulk.min_packing = 0.45;
  EXPECT_FALSE(detect_transition({profile()}, bulk, kScale).found);
}

// One criterion fails over bins [kStep, kStep + k): the onset moves to kStep + k.
TEST(ChannelCriteria, EachCriterionFailingAloneMovesTheOnset) {
  const int k = 5;
  for (int which = 0; which < 3; ++which) {
    AxialProfile p = profile();
    for (int i = kStep; i < kStep + k; ++i) {
      if (which == 0) p.packing[i] = kFill * kRef - 0.002;  // not full
      if (which == 1) p.backbone_coordination[i] = 4.4;     // no connected network
      if (which == 2) p.axial_stress[i] = 450;              // below the 500 Pa threshold
    }
    const auto r = detect_transition({p}, channel(), kScale);
    ASSERT_TRUE(r.found) << "criterion " << which << ": " << r.describe();
    EXPECT_NEAR(r.x, bin_x(kStep + k), 1e-12) << "criterion " << which;
  }
}

TEST(ChannelCriteria, EachCriterionFailingOverTheBedRemovesIt) {
  for (int which = 0; which < 4; ++which) {
    AxialProfile p = which == 3 ? profile(-1) : profile();  // 3: stress falls downstream
    for (int i = kStep; i < kBins; ++i) {
      if (which == 0) p.packing[i] = kFill * kRef - 0.002;
      if (which == 1) p.backbone_coordination[i] = 4.4;
      if (which == 2) p.axial_stress[i] = 450;
    }
    const auto r = detect_transition({p}, channel(), kScale);
    EXPECT_FALSE(r.found) << "criterion " << which << ": " << r.describe();
  }
  // Without the rise test the falling stress (above 2 kPa everywhere in the bed) is accepted:
  // the rise test is what removed it.
  auto no_rise = channel();
  no_rise.stress_rises = false;
  no_rise.onset = TransitionCriteria::Onset::first;
  const auto r = detect_transition({profile(-1)}, no_rise, kScale);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.x, bin_x(kStep), 1e-12);
}

TEST(ChannelCriteria, TheRiseIsJudgedUpToTheDomainsEnd) {
  // The bed's stress rises gently (1000 -> 1100 Pa) up to a back-pressure zone over the last
  // three bins, whose body force takes it out (510 Pa there, still above the threshold). Over
  // the whole run the least-squares slope is negative; up to the zone's face (domain_end) it is
  // positive: the plug is found, at the known bin, only when the rise is judged up to the face.
  AxialProfile p = profile();
  const int face = kBins - 3;
  for (int i = kStep; i < kBins; ++i)
    p.axial_stress[i] = i < face ? 1000 + 100.0 * (i - kStep) / (face - 1 - kStep) : 510;
  auto c = channel();
  EXPECT_FALSE(detect_transition({p}, c, kScale).found);
  c.domain_end = face * kWidth;
  const auto r = detect_transition({p}, c, kScale);
  ASSERT_TRUE(r.found) << r.describe();
  EXPECT_NEAR(r.x, bin_x(kStep), 1e-12);
  // A bed whose stress falls everywhere upstream of the face is no plug.
  EXPECT_FALSE(detect_transition({profile(-1)}, c, kScale).found);
}

TEST(ChannelCriteria, TheReferencePackingSetsTheThreshold) {
  // A bed at 0.475 is full for a channel whose jammed packing is 0.49 (threshold 0.4655), not for
  // one at 0.52 (0.494): the same profile, another channel.
  auto c = channel();
  c.reference_packing = 0.52;
  EXPECT_FALSE(detect_transition({profile()}, c, kScale).found);
  c.min_fill_fraction = 0.90;  // 0.468
  EXPECT_TRUE(detect_transition({profile()}, c, kScale).found);
}

TEST(ChannelCriteria, MissingProfilesAndBadValuesAreRefused) {
  AxialProfile p = profile();
  p.backbone_coordination.clear();
  EXPECT_THROW(detect_transition({p}, channel(), kScale), std::invalid_argument);
  p = profile();
  p.axial_stress.clear();
  EXPECT_THROW(detect_transition({p}, channel(), kScale), std::invalid_argument);
  auto c = channel();
  c.min_fill_fraction = 1.2;
  EXPECT_THROW(detect_transition({profile()}, c, kScale), std::invalid_argument);
  c = channel();
  c.reference_packing = 0.8;
  EXPECT_THROW(detect_transition({profile()}, c, kScale), std::invalid_argument);
}

}  // namespace
}  // namespace fz::coupling
