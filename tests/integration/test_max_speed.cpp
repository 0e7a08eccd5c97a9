// The largest pellet speed in the time series and the summary: one pellet in free fall, thrown
// down at 1 m/s, touches nothing for 0.05 s, so at each observation the largest speed over the
// interval is its speed then, v0 + g t (rows of results.h5's time series), and the run's largest
// (summary.json) is the last one.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "app/config/case.hpp"
#include "app/scene/dem_scene.hpp"
#include "app/observe/measurements.hpp"
#include "app/run/run_case.hpp"
#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

namespace fs = std::filesystem;

TEST(MaxPelletSpeed, FreeFallGivesVZeroPlusGT) {
  test::TempDir tmp;
  const fs::path file = tmp.write(
      "fall.toml",
      "[run]\nduration = 0.05\ndt = 1e-5\nseed = 1\n"
      "[output]\nobserve_interval_s = 0.01\nsnapshot_every_turns = 0\nplots = false\n"
      "[particles]\ncount = 1\ndiameter = 0.003\ndensity = 945\nvelocity = [0, 0, -1]\n"
      "[insert]\nlo = [0.0, 0.0, 0.08]\nhi = [0.02, 0.02, 0.1]\n"
      "[contact]\nlaw = \"walton_braun\"\nstiffness = 375\nrestitution = 0.5\n"
      "[[walls]]\ntype = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n");
  const Case c = Case::load(file);
  RunOptions opt;
  opt.out_dir = tmp.path() / "out";
  opt.threads = 1;
  opt.case_path = file.string();
  ASSERT_EQ(run_case(c, opt), 0);
  std::ifstream in(opt.out_dir / "summary.json");
  const auto s = nlohmann::json::parse(in);
  const double g = 9.81;
  // Velocity Verlet is exact for constant acceleration: |v| = 1 + g t at every step end.
  EXPECT_NEAR(s["max_pellet_speed_m_s"].get<double>(), 1 + g * 0.05, 1e-9);
  EXPECT_NEAR(s["max_pellet_speed_time_s"].get<double>(), 0.05, 1e-9);

  // The time series, row by row: the observers over the same case, stepped here.
  DemScene scene = build_dem_scene(c);
  scene.measurements = std::make_shared<Measurements>(c, scene.system, nullptr, 0.0, 0.05);
  advance(scene, 5000);
  const auto& t = scene.measurements->time_series("screw_turns");  // same rows as time_s
  const auto& v = scene.measurements->time_series("max_pellet_speed_m_s");
  ASSERT_EQ(v.size(), t.size());
  ASSERT_GE(v.size(), 6u);  // the first step, then every 0.01 s
  EXPECT_NEAR(v[0], 1 + g * 1e-5, 1e-9);
  for (std::size_t k = 1; k < v.size(); ++k) EXPECT_NEAR(v[k], 1 + g * 0.01 * k, 1e-9) << k;
}

}  // namespace
}  // namespace fz::coupling
