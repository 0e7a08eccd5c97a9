// The stability guards through run_case: a time step above the stable limit is refused
// before anything is written (InputError naming run.dt and the limit; exit 2 from the binary); a
// run that the overlap guard stops mid-run keeps its last good checkpoint, readable, from a step
// before the failure, and its error names the cause and that checkpoint; with
// run.allow_unstable_dt the run starts and a guard stops it at the first landing, naming the cause.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "app/config/case.hpp"
#include "app/scene/dem_scene.hpp"
#include "app/output/checkpoint.hpp"
#include "app/output/output_dir.hpp"
#include "app/run/run_case.hpp"
#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

// Pellets thrown down at `speed` onto the floor of a 30 mm box from 30-60 mm up: with k1 = 375 N/m
// a 3 mm pellet landing at 4 m/s overlaps the floor by v sqrt(m/k1) = 0.76 mm = 0.25 d, above the
// guard's default 0.2; nothing touches anything before the first landing at about 7 ms.
std::string throw_down_case(const std::string& run_extra, double speed, double checkpoint_interval,
                            double duration = 0.02) {
  return fmt::format(
      "[run]\nduration = {}\nseed = 3\n{}\n"
      "[output]\ncheckpoint_interval = {}\nsummary_only = true\n"
      "[particles]\ncount = 20\ndiameter = 0.003\ndensity = 945\nvelocity = [0, 0, {}]\n"
      "[insert]\nlo = [0.0015, 0.0015, 0.03]\nhi = [0.0285, 0.0285, 0.06]\n"
      "[contact]\nlaw = \"walton_braun\"\nstiffness = 375\nrestitution = 0.5\nfriction = 0.29\n"
      "[[walls]]\ntype = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n"
      "[[walls]]\ntype = \"plane\"\npoint = [0, 0, 0]\nnormal = [1, 0, 0]\n"
      "[[walls]]\ntype = \"plane\"\npoint = [0.03, 0, 0]\nnormal = [-1, 0, 0]\n"
      "[[walls]]\ntype = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 1, 0]\n"
      "[[walls]]\ntype = \"plane\"\npoint = [0, 0.03, 0]\nnormal = [0, -1, 0]\n",
      duration, run_extra, checkpoint_interval, -speed);
}

RunOptions options(const fs::path& dir, const fs::path& case_file) {
  RunOptions opt;
  opt.out_dir = dir;
  opt.threads = 1;
  opt.case_path = case_file.string();
  return opt;
}

// The stable limit of the case: 2 sqrt(m_eff / k2), m_eff = m/2 of a 3 mm pellet, k2 = k1/e^2.
double stable_limit() {
  const double m = 945 * 4.0 / 3.0 * M_PI * std::pow(1.5e-3, 3);
  return 2 * std::sqrt(0.5 * m / (375 / 0.25));
}

TEST(StabilityRun, TimeStepAboveTheLimitIsRefusedBeforeAnythingIsWritten) {
  TempDir tmp;
  const double dt = 2 * stable_limit();
  const fs::path file =
      tmp.write("fast.toml", throw_down_case(fmt::format("dt = {:.6g}", dt), 1, 0.002));
  const Case c = Case::load(file);
  const fs::path out = tmp.path() / "out";
  try {
    run_case(c, options(out, file));
    FAIL() << "a dt of twice the stable limit was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    std::printf("%s\n", what.c_str());
    EXPECT_NE(what.find("fast.toml:4:1: run.dt = "), std::string::npos) << what;
    EXPECT_NE(what.find(fmt::format("is above the stable limit {:.4g} s", stable_limit())),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("2 sqrt(m_eff/k)"), std::string::npos) << what;
    EXPECT_NE(what.find("run.allow_unstable_dt"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(staging_path(out)));

  // The automatic step is refused alike when run.dt_fraction puts it above the limit (0.5 of the
  // contact time pi sqrt(m/k2) is 0.79 of 2 sqrt(m/k2): admitted; there is no fraction above 0.5).
  const Case automatic =
      Case::load(tmp.write("auto.toml", throw_down_case("dt_fraction = 0.5", 1, 0)));
  EXPECT_NO_THROW(build_dem_scene(automatic));

  // The binary says it with exit code 2 and writes nothing.
  const fs::path exe = fs::path(FZ_BINARY_DIR) / "feedzone";
  ASSERT_TRUE(fs::exists(exe)) << exe << " missing: the test target depends on feedzone";
  const std::string cmd = fmt::format("cd '{}' && '{}' run fast.toml --out cli >/dev/null 2>err",
                                      tmp.path().string(), exe.string());
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream in(tmp.path() / "err");
  const std::string err((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(err.find("is above the stable limit"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(tmp.path() / "cli"));
  EXPECT_FALSE(fs::exists(tmp.path() / "cli.partial"));
}

TEST(StabilityRun, OverlapGuardMidRunKeepsTheLastGoodCheckpointAndNamesIt) {
  TempDir tmp;
  const fs::path file = tmp.write("drop.toml", throw_down_case("dt = 1e-5", 4, 0.002));
  const Case c = Case::load(file);
  const fs::path out = tmp.path() / "out";
  std::string what;
  try {
    run_case(c, options(out, file));
    FAIL() << "the landing at 4 m/s did not trip the overlap guard";
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  std::printf("%s\n", what.c_str());
  // The cause, with the step it happened at.
  EXPECT_NE(what.find("overlaps by"), std::string::npos) << what;
  EXPECT_NE(what.find("above run.max_overlap_fraction = 0.2"), std::string::npos) << what;
  const auto at = what.find("(stopped at t = ");
  ASSERT_NE(at, std::string::npos) << what;
  const auto step_at = what.find("step ", at);
  const std::uint64_t failed_step = std::stoull(what.substr(step_at + 5));
  EXPECT_GT(failed_step, 600u) << what;  // after the third checkpoint (t = 6 ms)
  // The last good checkpoint, named, with the way to continue.
  const fs::path ckpt = staging_path(out) / "checkpoint.h5";
  const std::uint64_t good = (failed_step - 1) / 200 * 200;  // every 200 steps, the last before
  EXPECT_NE(what.find(fmt::format("the last good checkpoint is {} (t = {:.6g} s, step {})",
                                  ckpt.string(), good * 1e-5, good)),
            std::string::npos)
      << what;
  // Not a resume (it would stop at the same step again) but a run from the checkpoint.
  EXPECT_EQ(what.find("--resume"), std::string::npos) << what;
  EXPECT_NE(what.find("A resume would reach the same stop"), std::string::npos) << what;
  EXPECT_NE(what.find(fmt::format("feedzone run {} --from {} --set KEY=VALUE", file.string(),
                                  ckpt.string())),
            std::string::npos)
      << what;
  EXPECT_NE(what.find("partial results kept in " + staging_path(out).string()), std::string::npos)
      << what;
  EXPECT_FALSE(fs::exists(out));

  // The staging folder's checkpoint is that last good one: readable, from before the failure, its
  // overlaps below the guard (restored and re-evaluated, it is a state the guard lets through).
  const CheckpointData back = read_checkpoint(ckpt);
  EXPECT_EQ(back.state.steps, good);
  EXPECT_LT(back.state.steps, failed_step);
  EXPECT_EQ(back.state.id.size(), 20u);
  DemScene scene = build_dem_scene(c);
  scene.system.restore_state(back.state);
  scene.system.compute_forces();
  EXPECT_LT(scene.system.stats().max_overlap_fraction, 0.2);
  for (const auto& v : back.state.v) EXPECT_TRUE(v.allFinite());
}

TEST(StabilityRun, AllowUnstableDtRunsUntilAGuardStopsItAndSaysWhy) {
  TempDir tmp;
  const double dt = 5 * stable_limit();
  const fs::path file = tmp.write(
      "unstable.toml",
      throw_down_case(fmt::format("dt = {:.6g}\nallow_unstable_dt = true", dt), 1, 0, 0.06));
  const Case c = Case::load(file);
  const fs::path out = tmp.path() / "out";
  std::string what;
  try {
    run_case(c, options(out, file));
    FAIL() << "five times the stable limit ran to the end";
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  std::printf("%s\n", what.c_str());
  const bool named = what.find("overlaps by") != std::string::npos ||
                     what.find("has a non-finite") != std::string::npos;
  EXPECT_TRUE(named) << what;
  EXPECT_NE(what.find("time step too large"), std::string::npos) << what;
  // No checkpoint before the stop (output.checkpoint_interval = 0) and nothing else written: the
  // guard's message as it is, and no folder left behind.
  EXPECT_TRUE(what.rfind("a contact overlaps by", 0) == 0 || what.rfind("particle ", 0) == 0)
      << what;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(staging_path(out)));
}

}  // namespace
}  // namespace fz::coupling
