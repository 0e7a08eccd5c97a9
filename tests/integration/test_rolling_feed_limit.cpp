// The rolling-resistance keys reach the engine (model only where a coefficient is above 0, the
// wall coefficient on every wall, the time step shortened exactly when the rolling spring outruns
// the normal one), a coefficient out of range is refused by key, and the feed-limit rule.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "app/config/case.hpp"
#include "app/scene/dem_scene.hpp"
#include "app/observe/feed_limit.hpp"

namespace fz::coupling {
namespace {

const std::string kPour = std::string(FZ_SOURCE_DIR) + "/cases/pour.toml";

TEST(RollingKeys, OffByDefaultOnWithACoefficient) {
  const auto off = build_dem_scene(Case::load(kPour));
  EXPECT_TRUE(std::holds_alternative<dem::NoRolling>(off.system.settings().rolling));
  const auto on = build_dem_scene(
      Case::load(kPour, {"contact.rolling_friction=0.2", "contact.wall_rolling_friction=0.1"}));
  EXPECT_TRUE(std::holds_alternative<dem::RollingEpsd>(on.system.settings().rolling));
  EXPECT_EQ(on.system.settings().mu_r, 0.2);
  for (const auto& w : on.system.walls()) EXPECT_EQ(w.mu_r, 0.1) << w.name;
  // Walton-Braun at e = 0.5: k2 = 4 k1 outruns the rolling spring, the step is the law's.
  EXPECT_EQ(on.time_step.dt, off.time_step.dt);
  const auto cdt = build_dem_scene(
      Case::load(kPour, {"contact.wall_rolling_friction=0.3", "contact.rolling_model=cdt"}));
  EXPECT_TRUE(std::holds_alternative<dem::RollingCdt>(cdt.system.settings().rolling));
}

TEST(RollingKeys, StiffRollingSpringShortensTheStep) {
  // e = 1 (k2 = k1) and mu_r = 1: w_r^2 = 2.25 k1 mu_r^2 / (0.4 m) = 5.625 k1 / m is above the
  // pair spring's k1 / (m / 2): the contact time becomes pi / w_r.
  const auto c = Case::load(kPour, {"contact.restitution=1", "contact.rolling_friction=1"});
  const auto s = build_dem_scene(c);
  const double d = 0.003, m = 945 * std::numbers::pi / 6 * d * d * d;
  const double w = std::sqrt(2.25 * 375 / (0.4 * m));
  EXPECT_NEAR(s.time_step.contact_time, std::numbers::pi / w, 1e-12 * s.time_step.contact_time);
  EXPECT_NEAR(s.time_step.stable_limit, 2 / w, 1e-12 * s.time_step.stable_limit);
}

TEST(RollingKeys, OutOfRangeIsRefusedByKey) {
  try {
    Case::load(kPour, {"contact.rolling_friction=1.5"});
    FAIL() << "accepted mu_r = 1.5";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("contact.rolling_friction"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(Case::load(kPour, {"contact.rolling_model=spring"}), InputError);
}

TEST(FeedLimit, Rule) {
  const double d = 0.003;
  FeedLimitFigures f{0.52, 0.045, d, 0};  // full, a standing head: the screw
  EXPECT_EQ(judge_feed_limit(f), "screw");
  f.packing_under_hopper = 0.30;  // a head but the channel under it not full: the intake
  EXPECT_EQ(judge_feed_limit(f), "intake");
  f.head_height = 0;
  f.backlog = 12;  // no head, but pellets due that found no room: still waiting
  EXPECT_EQ(judge_feed_limit(f), "intake");
  f.backlog = 0;  // nothing waits: the feed rate set the output, full channel or not
  EXPECT_EQ(judge_feed_limit(f), "feed");
  f.packing_under_hopper = 0.52;
  f.head_height = 0.5 * d;  // less than a diameter is not a head
  EXPECT_EQ(judge_feed_limit(f), "feed");
}

}  // namespace
}  // namespace fz::coupling
