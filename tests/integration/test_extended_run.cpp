// A finished run extended to a later end (`feedzone run --resume DIR --set run.duration=T`): the
// extruder demo shortened to 1200 steps (feed from its generator, a turning screw, the observers)
// and extended to 3000 ends in the state of a run straight to 3000 steps, bit for bit (positions,
// velocities, spins, ids, time, steps; the feed count, screw turns and the observers' output
// rate too, since its averaging window had not begun when the short run ended). A shorter end,
// or any key other than run.duration, is refused with exit 2 naming it.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/config/case.hpp"
#include "app/output/checkpoint.hpp"
#include "app/output/output_dir.hpp"
#include "app/run/checkpointing.hpp"
#include "app/run/run_case.hpp"
#include "tests/case_test_util.hpp"
#include "tests/physics/same_state.hpp"

namespace fz::coupling {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

nlohmann::json summary(const fs::path& dir) {
  return nlohmann::json::parse(test::slurp(dir / "summary.json"));
}

const fs::path kDemo = fs::path(FZ_SOURCE_DIR) / "cases" / "filling-demo.toml";

Case demo(double duration) {
  return Case::load(kDemo, {"run.duration=" + std::to_string(duration), "run.dt=1e-5",
                            "run.progress_interval=0.006", "output.observe_every_deg=9"});
}

RunOptions options(const fs::path& out) {
  RunOptions o;
  o.out_dir = out;
  o.threads = 1;
  o.case_path = kDemo.string();
  return o;
}

TEST(ExtendedRun, FinishedRunExtendedEqualsARunStraightToTheNewEnd) {
  TempDir tmp;
  const fs::path whole = tmp.path() / "whole", extended = tmp.path() / "extended";
  ASSERT_EQ(run_case(demo(0.03), options(whole)), 0);
  ASSERT_EQ(run_case(demo(0.012), options(extended)), 0);
  const auto short_end = read_checkpoint(extended / "checkpoint.h5");
  ASSERT_EQ(short_end.state.steps, 1200u);

  RunOptions more;
  more.threads = 1;
  more.resume_sets = {"run.duration=0.03"};
  ASSERT_EQ(resume_run(extended, more), 0);
  EXPECT_FALSE(fs::exists(staging_path(extended)));
  const auto a = read_checkpoint(whole / "checkpoint.h5");
  const auto b = read_checkpoint(extended / "checkpoint.h5");
  EXPECT_EQ(b.state.steps, 3000u);
  fz::test::expect_same_state(a.state, b.state);
  EXPECT_EQ(b.meta.integers.at("end_step"), 3000);
  const auto ref = summary(whole), ext = summary(extended);
  EXPECT_EQ(ext["state_hash"], ref["state_hash"]);
  EXPECT_EQ(ext["case"]["hash"], ref["case"]["hash"]);  // the extended case is the longer one
  EXPECT_EQ(ext["ledger"], ref["ledger"]);
  EXPECT_GT(ref["ledger"]["inserted"].get<int>(), short_end.meta.integers.at("extruder.feed_inserted"));
  EXPECT_EQ(ext["feed"], ref["feed"]);
  EXPECT_EQ(ext["screw_turns"], ref["screw_turns"]);
  EXPECT_EQ(ext["kinetic_energy_max_J"], ref["kinetic_energy_max_J"]);
  // The observers: every observation of the whole span, and the window's output rate (the
  // window's nominal start is computed from the restored clock: equal to rounding).
  EXPECT_EQ(ext["measurements"]["observations"], ref["measurements"]["observations"]);
  EXPECT_EQ(ext["measurements"]["snapshots"], ref["measurements"]["snapshots"]);
  EXPECT_NEAR(ext["measurements"]["window_start_s"].get<double>(),
              ref["measurements"]["window_start_s"].get<double>(), 1e-15);
  EXPECT_EQ(ext["mass_flow_kg_per_h"], ref["mass_flow_kg_per_h"]);
  EXPECT_EQ(ext["mass_flow_window"], ref["mass_flow_window"]);
}

TEST(ExtendedRun, AShorterEndOrAnotherKeyIsRefusedNamingIt) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "short";
  ASSERT_EQ(run_case(demo(0.002), options(dir)), 0);
  RunOptions shorter;
  shorter.resume_sets = {"run.duration=0.001"};
  try {
    resume_run(dir, shorter);
    ADD_FAILURE() << "a shorter end was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--set: run.duration = 0.001 s would end the run before its own end "
                     "(run.duration = 0.002 s)"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("allowed: run.duration >= 0.002"), std::string::npos) << m;
  }
  // The program: exit 2 and the key on stderr, for a shorter end and for another key; the
  // finished run's folder untouched.
  const auto before = test::slurp(dir / "summary.json");
  const auto r = test::run_feedzone(tmp, "run --resume '" + dir.string() + "' --set run.duration=0.001");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("run.duration = 0.001 s"), std::string::npos) << r.err;
  const auto k = test::run_feedzone(tmp, "run --resume '" + dir.string() + "' --set contact.friction=0.5");
  EXPECT_EQ(k.code, 2) << k.err;
  EXPECT_NE(k.err.find("--set contact.friction=0.5: only run.duration may change"), std::string::npos)
      << k.err;
  EXPECT_EQ(test::slurp(dir / "summary.json"), before);
  EXPECT_FALSE(fs::exists(staging_path(dir)));
}

}  // namespace
}  // namespace fz::coupling
