// The seed's pre-fill protocol ([prefill], docs/extruder-scene.md) through the feedzone program on
// a tiny case: the demo's hopper and screw with 60 pellets fed at 840 per quarter turn in batches
// of 100 steps, settled at 0.05 m g d per pellet (60 pellets alone in the channel roll for long:
// measured 0.85 s to get there). The screw stops at the batch that completes the feed (turns =
// rpm/60 x that time),
// the run ends at the first settling test after prefill.min_settle_time at which the mean kinetic
// energy per pellet is below settle_kinetic_energy x m g d, prefill.h5 holds that state and the
// pre-fill's counters; a run too short to settle exits 1 saying so and writes no prefill.h5.
// Each run is a few seconds on one core.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "app/output/checkpoint.hpp"
#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

namespace fs = std::filesystem;
using test::TempDir;
using json = nlohmann::json;

using test::slurp;

constexpr auto feedzone = test::run_feedzone;

constexpr double kD = 0.003, kRho = 945.0, kG = 9.81;
constexpr int kCount = 60;

// The demo (cases/filling-demo.toml) made a pre-fill of kCount pellets.
std::string tiny_prefill(double duration) {
  return "[run]\nmax_overlap_fraction = 0.5\nduration = " + std::to_string(duration) +
         "\ndt = 2e-5\nseed = 1\nprogress_interval = 0.05\n"
         "[particles]\ncount = " + std::to_string(kCount) +
         "\ndiameter = 0.003\ndensity = 945.0\n"
         "[contact]\nlaw = \"walton_braun\"\nstiffness = 375.0\nrestitution = 0.5\nfriction = 0.29\n"
         "[barrel]\ndiameter = 0.0508\nfriction = 0.28\n"
         "[screw]\nchannel_depth = 0.01016\nlead = 0.0508\nflight_thickness = 0.00508\n"
         "length = 0.2032\nfriction = 0.25\n"
         "[kinematics]\nrpm = 100.0\n"
         "[hopper]\nposition = 0.0381\nlength = 0.0508\nwidth = 0.040\nheight = 0.030\n"
         "[feed]\nmode = \"per_quarter_turn\"\nper_quarter_turn = 840.0\ninterval_steps = 100\n"
         "[discharge]\ntype = \"open\"\n"
         "[output]\nsummary_only = true\nflow_section_LD = 2.5\n"
         "[prefill]\nsettle_kinetic_energy = 0.05\nmin_settle_time = 0.05\ncheck_interval = 500\n";
}

TEST(Prefill, ScrewStopsWhenTheFeedIsDoneAndTheSettledBedIsKept) {
  TempDir tmp;
  tmp.write("pre.toml", tiny_prefill(3.0));
  const test::ProgramResult r = feedzone(tmp, "run pre.toml --out pre --threads 1");
  ASSERT_EQ(r.code, 0) << r.err;
  const json s = json::parse(slurp(tmp.path() / "pre" / "summary.json"));
  const json& p = s["prefill"];
  ASSERT_TRUE(p["settled"].get<bool>()) << p.dump(2);
  EXPECT_EQ(s["feed"]["inserted"], kCount);
  EXPECT_TRUE(s["feed"]["done"].get<bool>());
  EXPECT_EQ(s["ledger"]["inserted"], kCount);

  // The screw stopped at a batch (every 100 steps of 2e-5 s) and turned at 100 rpm until then.
  const double dt = 2e-5, stop = p["screw_stopped_at_s"].get<double>();
  ASSERT_GT(stop, 0);
  const double batches = stop / (100 * dt);
  EXPECT_NEAR(batches, std::round(batches), 1e-6) << "stopped between batches at " << stop;
  // 840 per quarter turn: the feed is due kCount pellets after kCount / 3360 turns, i.e. at the
  // first batch at or after that time (60 pellets: 0.0107 s, the batch at 0.012 s).
  const double due_at = kCount / 3360.0 / (100.0 / 60);
  EXPECT_GE(stop, due_at - 1e-12);
  EXPECT_LT(stop, due_at + 100 * dt);
  EXPECT_NEAR(s["screw_turns"].get<double>(), 100.0 / 60 * stop, 1e-9);
  EXPECT_EQ(s["screw_speed_rpm"].get<double>(), 0.0);

  // Settled: at a settling test (every 500 steps), after min_settle_time, below the threshold,
  // and the run ended there, long before run.duration.
  const double t_end = s["simulated_seconds"].get<double>(), settled = p["settled_at_s"].get<double>();
  EXPECT_DOUBLE_EQ(settled, t_end);
  EXPECT_EQ(s["steps"].get<std::uint64_t>() % 500, 0u);
  EXPECT_GE(t_end - stop, 0.05 - 1e-12);
  EXPECT_LT(t_end, 3.0);
  const double m = kRho * std::numbers::pi / 6 * kD * kD * kD;
  EXPECT_NEAR(p["threshold_J"].get<double>(), 0.05 * m * kG * kD, 1e-6 * 0.05 * m * kG * kD);
  EXPECT_LT(p["kinetic_energy_per_pellet_J"].get<double>(), p["threshold_J"].get<double>());

  // prefill.h5: the settled state with the pre-fill's counters.
  ASSERT_EQ(s["prefill_checkpoint"], "prefill.h5");
  const CheckpointData d = read_checkpoint(tmp.path() / "pre" / "prefill.h5");
  EXPECT_EQ(d.state.steps, s["steps"].get<std::uint64_t>());
  EXPECT_EQ(d.state.id.size(), static_cast<std::size_t>(kCount) - s["ledger"]["discharged"].get<std::size_t>());
  EXPECT_EQ(d.meta.strings.at("written_by"), "prefill");
  EXPECT_EQ(d.meta.integers.at("feed_inserted"), kCount);
  EXPECT_DOUBLE_EQ(d.meta.reals.at("screw_stopped_at_s"), stop);
  EXPECT_NEAR(d.meta.reals.at("screw_turned_rad"), 2 * std::numbers::pi * 100.0 / 60 * stop, 1e-9);
  double ke = 0;
  for (std::size_t k = 0; k < d.state.id.size(); ++k)
    ke += 0.5 * d.state.mass[k] * d.state.v[k].squaredNorm();  // translational part
  EXPECT_LT(ke / static_cast<double>(d.state.id.size()), p["threshold_J"].get<double>());
  std::printf("pre-fill: screw stopped at %.4g s, settled at %.4g s, KE/pellet %.3g J (threshold "
              "%.3g J)\n",
              stop, t_end, p["kinetic_energy_per_pellet_J"].get<double>(),
              p["threshold_J"].get<double>());
}

TEST(Prefill, ABedNotSettledByTheEndExitsOneAndKeepsNoPrefillFile) {
  TempDir tmp;
  tmp.write("pre.toml", tiny_prefill(0.04));  // the screw stops at 0.012 s; no test before 0.062 s
  const test::ProgramResult r = feedzone(tmp, "run pre.toml --out pre --threads 1");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("the pre-fill did not settle within run.duration (the screw had stopped)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("raise run.duration or prefill.settle_kinetic_energy"), std::string::npos)
      << r.err;
  // A failed run commits nothing: its results stay in DIR.partial/, and DIR is not made.
  EXPECT_FALSE(fs::exists(tmp.path() / "pre"));
  const json s = json::parse(slurp(tmp.path() / "pre.partial" / "summary.json"));
  EXPECT_FALSE(s["prefill"]["settled"].get<bool>());
  EXPECT_FALSE(fs::exists(tmp.path() / "pre.partial" / "prefill.h5"));
  EXPECT_FALSE(s.contains("prefill_checkpoint"));
}

}  // namespace
}  // namespace fz::coupling
