// The OpenMP wait policy chosen from the load (app/cli/wait_policy.hpp): the rule, and that a run
// executed again with passive waiting ends in the same state as one that spins.
#include "app/cli/wait_policy.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

using test::run_feedzone_with_env;
using test::TempDir;

TEST(WaitPolicy, PassiveOnlyWhenARunThreadWouldShareACore) {
  // 2 cores, 2 threads: one other runnable task (now, or most of the last minute) shares a core.
  EXPECT_TRUE(choose_wait_policy(2, 2, 1, 0).passive);
  EXPECT_TRUE(choose_wait_policy(2, 2, 0, 0.8).passive);
  EXPECT_FALSE(choose_wait_policy(2, 2, 0, 0.3).passive);
  // One thread never waits at a barrier.
  EXPECT_FALSE(choose_wait_policy(2, 1, 5, 5).passive);
  // 16 cores, 8 threads: 8 others fit on the free cores, a 9th does not.
  EXPECT_FALSE(choose_wait_policy(16, 8, 8, 0).passive);
  EXPECT_TRUE(choose_wait_policy(16, 8, 9, 0).passive);
  EXPECT_FALSE(choose_wait_policy(16, 8, 0, 8.4).passive);
  EXPECT_TRUE(choose_wait_policy(16, 8, 0, 8.6).passive);
  // More threads than cores: every other task shares a core with the run.
  EXPECT_TRUE(choose_wait_policy(2, 4, 0, 0.6).passive);
  EXPECT_NE(choose_wait_policy(2, 2, 1, 0).why.find("OMP_WAIT_POLICY=PASSIVE"), std::string::npos);
}

// 1,000 pellets dropped into a box (above the engine's 512-pellet threshold for threading), 600
// steps on two threads.
std::string box_case() {
  return "[run]\nduration = 0.006\ndt = 1e-5\nseed = 3\n"
         "[output]\nsummary_only = true\n"
         "[particles]\ncount = 1000\ndiameter = 0.003\ndensity = 945\nvelocity = [0, 0, -0.5]\n"
         "[insert]\nlo = [0.0015, 0.0015, 0.0015]\nhi = [0.0585, 0.0585, 0.04]\n"
         "[contact]\nstiffness = 375\nrestitution = 0.5\nfriction = 0.3\n"
         "[[walls]]\ntype = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n"
         "[[walls]]\ntype = \"plane\"\npoint = [0, 0, 0]\nnormal = [1, 0, 0]\n"
         "[[walls]]\ntype = \"plane\"\npoint = [0.06, 0, 0]\nnormal = [-1, 0, 0]\n"
         "[[walls]]\ntype = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 1, 0]\n"
         "[[walls]]\ntype = \"plane\"\npoint = [0, 0.06, 0]\nnormal = [0, -1, 0]\n";
}

nlohmann::json summary_of(const std::filesystem::path& dir) {
  std::ifstream in(dir / "summary.json");
  return nlohmann::json::parse(in);
}

TEST(WaitPolicy, PassiveRunIsExecutedAgainAndEndsInTheSameState) {
  TempDir tmp;
  tmp.write("box.toml", box_case());
  const auto spin = run_feedzone_with_env(tmp, "run box.toml --out spin --threads 2",
                                          "unset OMP_WAIT_POLICY; FEEDZONE_WAIT_POLICY=keep ");
  ASSERT_EQ(spin.code, 0) << spin.err;
  // OMP_WAIT_POLICY empty is still "set": unset it for the passive run.
  const auto passive = run_feedzone_with_env(tmp, "run box.toml --out passive --threads 2",
                                             "unset OMP_WAIT_POLICY; FEEDZONE_WAIT_POLICY=passive ");
  ASSERT_EQ(passive.code, 0) << passive.err;
  EXPECT_NE(passive.out.find("threads wait passively"), std::string::npos) << passive.out;
  EXPECT_EQ(spin.out.find("threads wait passively"), std::string::npos) << spin.out;
  const auto a = summary_of(tmp.path() / "spin"), b = summary_of(tmp.path() / "passive");
  EXPECT_EQ(a["threads"], 2);
  EXPECT_EQ(b["threads"], 2);
  EXPECT_EQ(a["steps"], 600);
  // The policy decides only how threads wait: the same state, bit for bit.
  EXPECT_EQ(a["state_hash"], b["state_hash"]);
}

TEST(WaitPolicy, AUserPolicyIsNeverChanged) {
  TempDir tmp;
  tmp.write("box.toml", box_case());
  const auto r = run_feedzone_with_env(tmp, "run box.toml --out user --threads 2",
                                       "FEEDZONE_WAIT_POLICY=passive OMP_WAIT_POLICY=ACTIVE ");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("threads wait passively"), std::string::npos) << r.out;
}

TEST(WaitPolicy, AnUnknownChoiceIsRefusedBeforeAnythingIsWritten) {
  TempDir tmp;
  tmp.write("box.toml", box_case());
  const auto r = run_feedzone_with_env(tmp, "run box.toml --out typo --threads 2",
                                       "unset OMP_WAIT_POLICY; FEEDZONE_WAIT_POLICY=pasive ");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("FEEDZONE_WAIT_POLICY = \"pasive\""), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\"keep\" and \"passive\""), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "typo"));
}

}  // namespace
}  // namespace fz::coupling
