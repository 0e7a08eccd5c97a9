// `feedzone run` on a coupled case (coupling/run_case.cpp, docs/coupling.md §5), end to end on a
// small open screw (two leads, 300 pellets placed in the channel, a back-pressure zone at the
// discharge, a fraction of a revolution): one-way writes the feed-section keys and the plug
// profile; the hand-off values in summary.json are the DEM's measured values (read back from
// results.h5 and its time series, exact); two-way stops with the iteration-limit message and its
// history (exit 1, results written) or converges under loose tolerances. Each run is a few
// seconds on one core. Monotonicity over back pressure: transition_monotonicity_test.cpp (a
// denser case, one revolution) and the sweep of cases/seed/feed-section.toml (docs/coupling.md).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "coupling/case/case.hpp"
#include "coupling/handoff/plug_handoff.hpp"
#include "coupling/output/output_dir.hpp"
#include "coupling/run_case.hpp"
#include "tests/unit/coupling/case_test_util.hpp"

namespace fz::coupling {
namespace {

using test::TempDir;
using json = nlohmann::json;

// The seed extruder's channel over two leads with 300 pellets, 100 rpm, a back pressure of
// `pressure` Pa on the last 12 mm; the plug from the DEM's end to 4 leads against 40 Pa.
std::string small_case(const std::string& coupling_extra, double pressure = 20.0,
                       double duration = 0.3) {
  return "[run]\nduration = " + std::to_string(duration) +
         "\ndt = 4e-5\nprogress_interval = 0.1\n"
         "[contact]\nstiffness = 375\nrestitution = 0.5\nfriction = 0.29\n"
         "[particles]\ncount = 300\ndiameter = 0.003\ndensity = 945\n"
         "[kinematics]\nrpm = 100.0\n"
         "[output]\nobserve_every_deg = 12\naverage_start_fraction = 0.5\nflow_section_LD = 1.0\n"
         "across_LD = 1.0\nsnapshot_every_turns = 0\n" +
         test::seed_channel_coupled(0.1016, pressure, 40.0) +
         "[coupling]\nwindows = 2\n" +
         (coupling_extra.find("window_revolutions") == std::string::npos
              ? std::string("window_revolutions = 0.1\n")
              : std::string()) +
         coupling_extra;
}

struct Ran {
  int rc = -1;
  json summary;
  std::filesystem::path dir;
};

Ran run(const TempDir& tmp, const std::string& name, const std::string& text) {
  const auto file = tmp.write(name + ".toml", text);
  const Case c = Case::load(file);
  RunOptions opt;
  opt.out_dir = tmp.path() / name;
  opt.threads = 1;
  opt.case_path = file.string();
  Ran r;
  r.rc = run_case(c, opt);
  // A run that failed leaves its results in the staging folder, not in the output folder.
  r.dir = r.rc == 0 ? opt.out_dir : staging_path(opt.out_dir);
  EXPECT_EQ(std::filesystem::exists(opt.out_dir), r.rc == 0);
  std::ifstream in(r.dir / "summary.json");
  r.summary = json::parse(in);
  return r;
}

std::pair<int, std::string> shell(const std::string& cmd) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> p(::popen((cmd + " 2>&1").c_str(), "r"), ::pclose);
  if (!p) return {-1, ""};
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), buf.size(), p.get())) out += buf.data();
  const int st = ::pclose(p.release());
  return {WEXITSTATUS(st), out};
}

bool have_h5py() { return shell("/usr/bin/python3 -c 'import h5py'").first == 0; }

TEST(CouplingRun, OneWayWritesTheFeedSectionKeysAndThePlugProfile) {
  TempDir tmp;
  const Ran r = run(tmp, "one", small_case("mode = \"one_way\"\n"));
  ASSERT_EQ(r.rc, 0) << r.summary.dump(2);
  const json& s = r.summary;
  for (const char* k : {"mass_flow_kg_per_h", "transition_location_LD", "transition_uncertainty_LD",
                        "pressure_at_transition_Pa", "pressure_end_Pa", "coupling_iterations",
                        "coupling", "back_pressure"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_EQ(s["coupling_iterations"], 1);
  const json& c = s["coupling"];
  EXPECT_EQ(c["mode"], "one_way");
  EXPECT_TRUE(c["converged"].get<bool>());
  EXPECT_EQ(c["transition"]["windows"], 2);
  // Found: a number with its uncertainty; none: null for both, the maxima reported.
  if (c["transition"]["found"].get<bool>()) {
    EXPECT_TRUE(s["transition_location_LD"].is_number());
    EXPECT_GT(s["transition_uncertainty_LD"].get<double>(), 0);
  } else {
    EXPECT_TRUE(s["transition_location_LD"].is_null());
    EXPECT_TRUE(s["transition_uncertainty_LD"].is_null());
    EXPECT_GT(c["transition"]["max_packing"].get<double>(), 0);
    EXPECT_EQ(c["interface"]["source"], "fallback");
    EXPECT_DOUBLE_EQ(c["interface"]["position_m"].get<double>(), 0.1016 - 0.012);
  }
  // The zone reports what it applied: P A times the share of the face its pellets cover.
  const json& bp = s["back_pressure"];
  EXPECT_DOUBLE_EQ(bp["target_pressure_Pa"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(bp["applied_pressure_Pa"].get<double>(), 20.0);  // ramp over by 0.05 s
  if (bp["pellets_in_zone"].get<int>() > 0) {
    const double cover = bp["coverage"].get<double>();
    EXPECT_GT(cover, 0.0);
    EXPECT_LE(cover, 1.0);
    EXPECT_NEAR(bp["applied_force_N"].get<double>(), -20.0 * bp["area_m2"].get<double>() * cover,
                1e-12);
  }
  // The plug section from the interface: its pressure at the interface is the DEM's stress, the
  // comparison with the plug's own open discharge is there.
  if (s["pressure_at_transition_Pa"].is_number()) {
    EXPECT_GT(s["pressure_end_Pa"].get<double>(), 0);
    EXPECT_DOUBLE_EQ(c["plug"]["section_end_m"].get<double>(), 0.2032);
    EXPECT_EQ(c["plug"]["pressure_in_Pa"], s["pressure_at_transition_Pa"]);
  }
  EXPECT_NEAR(c["plug_open_discharge"]["case_bulk_density"]["specific_output_kg_per_h_per_rpm"]
                  .get<double>(),
              0.9704, 5e-4);  // the seed's Darnell–Mol G0/N, channel area (plug-table2.toml)
  EXPECT_TRUE(std::filesystem::exists(r.dir / "results.h5"));
  std::printf("one-way: %s; G = %.4g kg/h; interface %.4g Pa at x = %.4g m; plug end %s Pa\n",
              c["transition"]["describe"].get<std::string>().c_str(),
              s["mass_flow_kg_per_h"].get<double>(),
              c["interface"]["stress_Pa"].get<double>(), c["interface"]["position_m"].get<double>(),
              s["pressure_end_Pa"].dump().c_str());
}

// The hand-off's values in summary.json are what the DEM measured, in SI and to the last bit:
// the mass flow from the flow section's time series over the windows, the packing and -sigma_xx
// of the window-mean bin in results.h5, and they round-trip through interface_from_json.
TEST(CouplingRun, HandoffValuesInTheSummaryAreTheDemsMeasuredValues) {
  if (!have_h5py()) GTEST_SKIP() << "needs /usr/bin/python3 with h5py";
  TempDir tmp;
  const Ran r = run(tmp, "rt", small_case("mode = \"one_way\"\n"));
  ASSERT_EQ(r.rc, 0) << r.summary.dump(2);
  const json& s = r.summary;
  const json& i = s["coupling"]["interface"];
  const InterfaceState st = interface_from_json(nlohmann::ordered_json::parse(i.dump()));
  EXPECT_EQ(st.mass_flow * 3600, s["mass_flow_kg_per_h"].get<double>());
  EXPECT_EQ(st.bulk_density, i["packing"].get<double>() * 945.0);
  if (s["pressure_at_transition_Pa"].is_number()) {
    EXPECT_EQ(st.stress, s["pressure_at_transition_Pa"].get<double>());
  }
  const std::string script =
      "import h5py, json, numpy as np\n"
      "f = h5py.File('" + (r.dir / "results.h5").string() + "', 'r')\n"
      "s = json.load(open('" + (r.dir / "summary.json").string() + "'))\n"
      "w = s['transition_windows']\n"
      "t = f['time_series/time_s'][()]; m = f['time_series/mass_beyond_section_kg'][()]\n"
      "a = int(np.flatnonzero(t == w['start_s'])[0]); b = int(np.flatnonzero(t == w['end_s'])[0])\n"
      "g = (m[b] - m[a]) / (t[b] - t[a])\n"
      "p = f['coupling/dem_profile']\n"
      "k = int(np.flatnonzero(p['x_m'][()] == s['coupling']['interface']['bin_x_m'])[0])\n"
      "print(json.dumps({'G': float(g), 'packing': float(p['packing'][k]),"
      " 'stress': float(p['axial_stress_Pa'][k])}))\n";
  const auto py = tmp.write("check.py", script);
  const auto [rc, out] = shell("/usr/bin/python3 " + py.string());
  ASSERT_EQ(rc, 0) << out;
  const json m = json::parse(out);
  EXPECT_EQ(st.mass_flow, m["G"].get<double>());
  EXPECT_EQ(i["packing"].get<double>(), m["packing"].get<double>());
  EXPECT_EQ(st.stress, m["stress"].get<double>());
  EXPECT_GT(st.mass_flow, 0);
}

TEST(CouplingRun, TwoWayStopsAtTheIterationLimitWithTheHistory) {
  TempDir tmp;
  const Ran r = run(tmp, "two", small_case("mode = \"two_way\"\nmax_iterations = 2\n"));
  const json& s = r.summary;
  const json& c = s["coupling"];
  if (c["converged"].get<bool>()) {  // converged in two runs: allowed, then exit 0
    EXPECT_EQ(r.rc, 0);
  } else {
    EXPECT_EQ(r.rc, 1) << s.dump(2);
    const std::string e = c["error"].get<std::string>();
    EXPECT_NE(e.find("did not converge in max_iterations = 2"), std::string::npos) << e;
    EXPECT_NE(e.find("lower the relaxation or raise max_iterations"), std::string::npos) << e;
  }
  EXPECT_EQ(s["coupling_iterations"], 2);
  ASSERT_TRUE(c["history"].contains("1"));
  // The second run is at the relaxed pressure P_0 + 0.5 (P_plug,0 - P_0), for a further
  // windows x window_revolutions = 0.2 turns.
  const json& h0 = c["history"]["0"];
  const json& h1 = c["history"]["1"];
  EXPECT_NEAR(h1["back_pressure_Pa"].get<double>(),
              std::max(0.0, 20.0 + 0.5 * (h0["plug_pressure_Pa"].get<double>() - 20.0)), 1e-9);
  EXPECT_NEAR(h1["revolutions"].get<double>(), 0.2, 0.02);
  EXPECT_EQ(c["iteration_cost"]["further_dem_runs"], 1);
  EXPECT_TRUE(std::filesystem::exists(r.dir / "summary.json"));  // results kept either way
}

TEST(CouplingRun, TwoWayConvergesUnderLooseTolerances) {
  TempDir tmp;
  const Ran r = run(tmp, "conv", small_case("mode = \"two_way\"\nmax_iterations = 3\n"
                                            "pressure_tolerance = 1.0\nmass_flow_tolerance = 1.0\n"));
  EXPECT_EQ(r.rc, 0) << r.summary.dump(2);
  EXPECT_TRUE(r.summary["coupling"]["converged"].get<bool>());
  EXPECT_EQ(r.summary["coupling_iterations"], 2);  // the mass-flow residual needs a second run
}

// Found after the DEM run: a failed run (exit 1, its results in DIR.partial), not exit 2, which
// means nothing was written.
TEST(CouplingRun, TooShortARunForOneWindowFailsWithTheKeyToChange) {
  TempDir tmp;
  const Ran r = run(tmp, "short", small_case("mode = \"one_way\"\nwindow_revolutions = 2.0\n",
                                             20.0, 0.05));
  EXPECT_EQ(r.rc, 1);
  const std::string e = r.summary["coupling"]["error"].get<std::string>();
  EXPECT_NE(e.find("no complete transition window"), std::string::npos) << e;
  EXPECT_NE(e.find("run.duration"), std::string::npos) << e;
  EXPECT_TRUE(r.summary["transition_location_LD"].is_null());
}

}  // namespace
}  // namespace fz::coupling
