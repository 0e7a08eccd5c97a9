// Checkpoint format 2 (the observers' interval and window scalars in positional arrays, read by
// position) is still resumed by this feedzone, which writes format 3 (each scalar by name): the
// extruder demo shortened to 3000 steps, stopped after its checkpoint at step 1170, that
// checkpoint rewritten in format 2's layout and resumed, ends as the uninterrupted run, the
// observers' output rate and observations included.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <hdf5.h>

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

// The format-2 layout of the observers' scalars, from format 3's named ones.
void to_format2(CheckpointMeta& m) {
  auto take = [&](const char* k) {
    const double v = m.reals.at(k);
    m.reals.erase(k);
    return v;
  };
  auto take_count = [&](const char* k) {
    const auto v = static_cast<double>(m.integers.at(k));
    m.integers.erase(k);
    return v;
  };
  const double mass_prev = take("obs.flow_mass_prev_kg"), time_prev_flow = take("obs.flow_time_prev_s");
  const double valid = take_count("obs.flow_prev_valid");
  const double m0 = take("obs.window_mass0_kg"), t0 = take("obs.window_time0_s");
  const double m1 = take("obs.window_mass1_kg"), t1 = take("obs.window_time1_s");
  const double open = take_count("obs.window_open");
  const double tq = take("obs.torque_sum_prev_Nms"), pw = take("obs.power_sum_prev_J");
  const double tp = take("obs.time_prev_s");
  const double n = take_count("obs.coord_window_observations");
  m.arrays["obs.flow"] = {mass_prev, time_prev_flow, valid, m0, t0, m1, t1, open, tq, pw, tp, n};
  const double a = take("obs.speed_interval_max_m_s"), b = take("obs.speed_run_max_m_s");
  const double c = take("obs.speed_run_max_time_s");
  m.arrays["obs.speed"] = {a, b, c};
}

void set_format_version(const fs::path& f, std::int64_t v) {
  const hid_t file = H5Fopen(f.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t attr = H5Aopen(file, "format_version", H5P_DEFAULT);
  ASSERT_GE(attr, 0);
  EXPECT_GE(H5Awrite(attr, H5T_NATIVE_INT64, &v), 0);
  H5Aclose(attr);
  H5Fclose(file);
}

TEST(CheckpointFormat2, IsResumedAndEndsAsTheUninterruptedRun) {
  TempDir tmp;
  const fs::path case_file = fs::path(FZ_SOURCE_DIR) / "cases" / "filling-demo.toml";
  const Case c = Case::load(case_file, {"run.duration=0.03", "run.dt=1e-5",
                                        "run.progress_interval=0.01",
                                        "output.checkpoint_interval=0.0117",
                                        "output.observe_every_deg=9"});
  RunOptions o;
  o.threads = 1;
  o.case_path = case_file.string();
  const fs::path whole = tmp.path() / "whole", stopped = tmp.path() / "stopped";
  o.out_dir = whole;
  ASSERT_EQ(run_case(c, o), 0);
  o.out_dir = stopped;
  o.after_checkpoint = [](const dem::System&) { throw std::runtime_error("stop"); };
  EXPECT_THROW(run_case(c, o), std::runtime_error);

  const fs::path file = staging_path(stopped) / "checkpoint.h5";
  CheckpointData d = read_checkpoint(file);
  ASSERT_EQ(d.state.steps, 1170u);
  ASSERT_TRUE(d.meta.reals.count("obs.window_time0_s"));  // format 3: by name
  to_format2(d.meta);
  write_checkpoint(file, d.state, d.meta);
  set_format_version(file, 2);
  EXPECT_EQ(read_checkpoint(file).meta.arrays.at("obs.flow").size(), 12u);

  RunOptions resume;
  resume.threads = 1;
  ASSERT_EQ(resume_run(stopped, resume), 0);
  const auto ref = nlohmann::json::parse(test::slurp(whole / "summary.json"));
  const auto res = nlohmann::json::parse(test::slurp(stopped / "summary.json"));
  EXPECT_EQ(res["state_hash"], ref["state_hash"]);
  EXPECT_EQ(res["measurements"], ref["measurements"]);
  EXPECT_EQ(res["mass_flow_kg_per_h"], ref["mass_flow_kg_per_h"]);
  EXPECT_EQ(res["max_pellet_speed_m_s"], ref["max_pellet_speed_m_s"]);
  EXPECT_EQ(res["screw_torque"], ref["screw_torque"]);
  fz::test::expect_same_state(read_checkpoint(whole / "checkpoint.h5").state,
                          read_checkpoint(stopped / "checkpoint.h5").state);
}

}  // namespace
}  // namespace fz::coupling
