// `feedzone study`: the metrics give known values on synthetic results (total variation of known
// distributions, RMS of known profiles), knobs are parsed and bad ones refused with a message
// naming them, the one-at-a-time expansion gives one run per value with the right overrides and
// shares runs that resolve to the same case, and the whole command (with stand-in runs writing
// summary.json and results.h5) writes its tables, recommends, and resumes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/config/case.hpp"
#include "app/output/results_file.hpp"
#include "app/run/study.hpp"
#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

const fs::path kDemo = fs::path(FZ_SOURCE_DIR) / "cases" / "filling-demo.toml";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

// The demo at the step these tests are written around, 1e-5 s (the shipped demo runs at the
// recommended 2e-5 s): a copy in `tmp` with that one line changed.
fs::path demo_at_1e5(const TempDir& tmp) {
  std::string text = slurp(kDemo);
  const auto at = text.find("\ndt = 2e-5");
  EXPECT_NE(at, std::string::npos) << "cases/filling-demo.toml no longer has dt = 2e-5";
  if (at != std::string::npos) text.replace(at, 11, "\ndt = 1e-5");
  return tmp.write("demo.toml", text);
}

std::string parse_error(const std::vector<std::string>& knobs,
                        const std::vector<std::string>& refs = {},
                        const std::vector<std::string>& sets = {}) {
  try {
    parse_study_args(knobs, refs, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string plan_error(const std::vector<std::string>& knobs, bool check_setup = false) {
  StudyOptions o;
  o.case_file = kDemo;
  o.knobs = knobs;
  o.threads = 1;
  o.out_dir = "unused";
  o.check_setup = check_setup;
  try {
    plan_study(o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StudyMetrics, TotalVariationOfKnownDistributions) {
  // p = (1/4, 1/4, 1/2, 0) over 0..3 contacts, q = (0, 1/4, 1/4, 1/2): TV = (1/4+0+1/4+1/2)/2.
  EXPECT_DOUBLE_EQ(total_variation({0, 1, 2}, {1, 1, 2}, {1, 2, 3}, {10, 10, 20}), 0.5);
  EXPECT_DOUBLE_EQ(total_variation({0, 1, 2}, {3, 0, 1}, {0, 1, 2}, {30, 0, 10}), 0.0);  // scale
  EXPECT_DOUBLE_EQ(total_variation({0, 1}, {5, 0}, {0, 1}, {0, 7}), 1.0);                // disjoint
  EXPECT_TRUE(std::isnan(total_variation({0, 1}, {0, 0}, {0, 1}, {1, 1})));              // empty
}

TEST(StudyMetrics, VelocityRmsOfKnownProfilesOverCommonOccupiedBins) {
  AlongProfile ref{{0.5, 1.0, 1.5, 2.0}, {0.5, 0.5, 0.5, 0.0}, {1, 2, 2, 5}, {0, 0, 0, 0}};
  // The run is 0.1 faster down and 0.3 across in every bin; its last bin (empty in the
  // reference) is far off and must not count; it has one more bin in front (matched by x_LD).
  AlongProfile run{{0.0, 0.5, 1.0, 1.5, 2.0},
                   {0.4, 0.5, 0.5, 0.5, 0.5},
                   {9, 1.1, 2.1, 2.1, 100},
                   {9, 0.3, 0.3, 0.3, 0.3}};
  const VelocityDeviation d = velocity_deviation(run, ref);
  EXPECT_EQ(d.bins, 3u);
  EXPECT_NEAR(d.down, std::sqrt(3 * 0.01 / 9.0), 1e-12);  // RMS 0.1 over RMS sqrt(3)
  EXPECT_TRUE(std::isnan(d.cross));                       // the reference's RMS is 0
  EXPECT_NEAR(d.both, std::sqrt((3 * 0.01 + 3 * 0.09) / 9.0), 1e-12);
  const VelocityDeviation same = velocity_deviation(ref, ref);
  EXPECT_EQ(same.down, 0.0);
  // Without x_LD the bins are matched by index.
  AlongProfile a{{}, {1, 1}, {1, 1}, {1, -1}}, b{{}, {1, 1}, {1, 1}, {-1, 1}};
  EXPECT_NEAR(velocity_deviation(a, b).cross, 2.0, 1e-12);
  EXPECT_NEAR(velocity_deviation(a, b).both, std::sqrt(8.0 / 4.0), 1e-12);
}

TEST(StudyMetrics, DeviationToleranceAndRecommendation) {
  RunFigures ref;
  ref.finished = true;
  ref.wall_seconds = 100;
  ref.mass_flow_kg_per_h = 10;
  ref.packing_fraction_mean = 0.5;
  ref.contacts = {0, 1, 2};
  ref.frequency_end = {1, 2, 1};
  ref.along = {{1, 2}, {0.5, 0.5}, {1, 1}, {0, 0}};
  RunFigures close = ref, off = ref, failed;
  close.wall_seconds = 50;
  close.mass_flow_kg_per_h = 10.1;  // +1 %
  off.wall_seconds = 25;
  off.mass_flow_kg_per_h = 11;  // +10 %
  off.packing_fraction_mean = 0.505;
  const Deviation dc = deviation(close, ref), doff = deviation(off, ref);
  EXPECT_NEAR(dc.output_rel, 0.01, 1e-12);
  EXPECT_NEAR(dc.cost_rel, 0.5, 1e-12);
  EXPECT_NEAR(doff.packing_abs, 0.005, 1e-12);
  EXPECT_EQ(dc.coordination_tv, 0.0);
  RunFigures ref_cpu = ref, close_cpu = close;  // CPU seconds, where both have them, are the cost
  ref_cpu.cpu_seconds = 80;
  close_cpu.cpu_seconds = 20;
  EXPECT_NEAR(deviation(close_cpu, ref_cpu).cost_rel, 0.25, 1e-12);
  EXPECT_NEAR(deviation(close_cpu, ref).cost_rel, 0.5, 1e-12);
  const StudyTolerances tol;
  EXPECT_TRUE(within_tolerances(close, dc, tol));
  EXPECT_FALSE(within_tolerances(off, doff, tol));
  EXPECT_FALSE(within_tolerances(failed, deviation(failed, ref), tol));
  RunFigures no_flow_ref = ref;
  no_flow_ref.mass_flow_kg_per_h = 0;  // nothing crossed: output not comparable, not held against
  EXPECT_TRUE(std::isnan(deviation(off, no_flow_ref).output_rel));

  const StudySpec spec = parse_study_args({"run.dt=1e-5,2e-5,4e-5,8e-5"}, {}, {});
  std::vector<StudyRun> runs;
  for (const auto& v : spec.knobs[0].values) runs.push_back({"run.dt", v, v == "1e-5", {}, 1, v});
  RunFigures same_cost = close;
  same_cost.wall_seconds = 97;  // within tolerance but saves under 5 %
  const std::vector<RunFigures> figs = {ref, close, off, same_cost};
  std::vector<Deviation> devs;
  for (const auto& f : figs) devs.push_back(deviation(f, ref));
  auto rec = recommend(spec, runs, figs, devs, tol);
  ASSERT_EQ(rec.size(), 1u);
  EXPECT_EQ(rec[0].value, "2e-5");  // the cheapest within tolerance
  EXPECT_FALSE(rec[0].reference);
  EXPECT_NEAR(rec[0].cost_rel, 0.5, 1e-12);
  // Only the 3 % saving left within tolerance: the reference is kept.
  const std::vector<RunFigures> figs2 = {ref, off, off, same_cost};
  devs.clear();
  for (const auto& f : figs2) devs.push_back(deviation(f, ref));
  rec = recommend(spec, runs, figs2, devs, tol);
  EXPECT_EQ(rec[0].value, "1e-5");
  EXPECT_TRUE(rec[0].reference);
  EXPECT_NE(rec[0].why.find("2e-5 (output)"), std::string::npos) << rec[0].why;
  // A run that did not finish is named as such.
  const std::vector<RunFigures> figs3 = {ref, failed, off, same_cost};
  devs.clear();
  for (const auto& f : figs3) devs.push_back(deviation(f, ref));
  rec = recommend(spec, runs, figs3, devs, tol);
  EXPECT_NE(rec[0].why.find("not finished: 2e-5"), std::string::npos) << rec[0].why;
  // Tolerances widened to a run-to-run noise of 12 % in output: +10 % is within it.
  Deviation noise = doff;
  noise.output_rel = -0.12;
  const StudyTolerances wide = widened_to_noise(tol, noise);
  EXPECT_DOUBLE_EQ(wide.output_rel, 0.12);
  EXPECT_DOUBLE_EQ(wide.packing_abs, 0.01);  // the noise's 0.005 is below the tolerance
  EXPECT_TRUE(within_tolerances(off, doff, wide));
  EXPECT_EQ(violations(doff, tol), "output");
}

TEST(StudyArgs, KnobsReferencesAndSets) {
  const StudySpec s = parse_study_args({"run.dt=1e-5, 2e-5,4e-5", "stiffness_scale=1,0.3",
                                        "screw.flight_distance=exact,"
                                        "seed_approximate"},
                                       {"run.dt=2e-5"}, {"run.duration=0.6"});
  ASSERT_EQ(s.knobs.size(), 3u);
  EXPECT_EQ(s.knobs[0].values, (std::vector<std::string>{"1e-5", "2e-5", "4e-5"}));
  EXPECT_EQ(s.knobs[0].reference, 1u);
  EXPECT_EQ(s.knobs[1].reference, 0u);  // the first value unless --reference says otherwise
  EXPECT_EQ(s.fixed, (std::vector<std::string>{"run.duration=0.6"}));
}

TEST(StudyArgs, ErrorsNameTheArgument) {
  EXPECT_NE(parse_error({"run.dtt=1,2"}).find("unknown key run.dtt"), std::string::npos);
  EXPECT_NE(parse_error({"speed=1,2"}).find("unknown key speed"), std::string::npos);
  EXPECT_NE(parse_error({"run.dt"}).find("--knob run.dt has no '='"), std::string::npos);
  EXPECT_NE(parse_error({"run.dt=1e-5"}).find("has one value"), std::string::npos);
  EXPECT_NE(parse_error({"run.dt=1e-5,,2e-5"}).find("empty value"), std::string::npos);
  EXPECT_NE(parse_error({"run.dt=1e-5,1e-5"}).find("gives the value 1e-5 twice"),
            std::string::npos);
  EXPECT_NE(parse_error({"run.dt=1,2", "run.dt=3,4"}).find("given twice"), std::string::npos);
  EXPECT_NE(parse_error({"stiffness_scale=1,-0.3"}).find("-0.3 is not a positive number"),
            std::string::npos);
  EXPECT_NE(parse_error({"threads=1,1.5"}).find("1.5 is not a thread count"), std::string::npos);
  EXPECT_NE(parse_error({"run.dt=1e-5,2e-5"}, {"run.dt=3e-5"}).find("3e-5 is not among"),
            std::string::npos);
  EXPECT_NE(parse_error({"run.dt=1e-5,2e-5"}, {"neighbours.skin=0.3"}).find("not a --knob"),
            std::string::npos);
  EXPECT_NE(parse_error({"run.dt=1e-5,2e-5"}, {}, {"run.dt=3e-5"}).find("is a --knob"),
            std::string::npos);
  EXPECT_NE(parse_error({}).find("nothing to study"), std::string::npos);
  // Bad values of case keys are found when the runs' cases are loaded, named by the knob value.
  const std::string e = plan_error({"neighbours.skin=0.3,-1"});
  EXPECT_NE(e.find("--knob neighbours.skin=-1"), std::string::npos) << e;
  const std::string t = plan_error({"turns=4,2"});  // 2 turns end before the flow section
  EXPECT_NE(t.find("--knob turns=2"), std::string::npos) << t;
  EXPECT_NE(t.find("output.flow_section_LD"), std::string::npos) << t;
  const std::string dt = plan_error({"run.dt=1e-5,1e-3"}, true);  // above the stable limit
  EXPECT_NE(dt.find("--knob run.dt=1e-3"), std::string::npos) << dt;
  EXPECT_NE(dt.find("stable limit"), std::string::npos) << dt;
}

TEST(StudyPlan, OneAtATimeAroundTheCaseAndIdenticalRunsShared) {
  TempDir tmp;
  StudyOptions o;
  o.case_file = demo_at_1e5(tmp);
  o.knobs = {"run.dt=1e-5,2e-5", "stiffness_scale=1,0.3", "turns=4,3", "threads=1,2"};
  o.sets = {"run.duration=0.1"};
  o.threads = 1;
  o.out_dir = "unused";
  o.check_setup = false;
  const StudyPlan p = plan_study(o);
  ASSERT_EQ(p.runs.size(), 8u);  // the sum of the values, not their product
  EXPECT_EQ(p.runs[1].overrides, (std::vector<std::string>{"run.duration=0.1", "run.dt=2e-5"}));
  EXPECT_EQ(p.runs[3].overrides,
            (std::vector<std::string>{"run.duration=0.1", "contact.stiffness=112.5", "run.dt=0"}));
  EXPECT_EQ(p.runs[5].overrides,
            (std::vector<std::string>{"run.duration=0.1", "screw.length=0.1524"}));
  EXPECT_EQ(p.runs[7].overrides, (std::vector<std::string>{"run.duration=0.1"}));
  EXPECT_EQ(p.runs[7].threads, 2);
  EXPECT_EQ(p.runs[6].threads, 1);
  EXPECT_TRUE(p.runs[0].reference && p.runs[2].reference && !p.runs[3].reference);
  EXPECT_EQ(p.runs[3].folder, "stiffness_scale=0.3");
  // run.dt=1e-5 (the demo's own), turns=4 and threads=1 are the case itself: one job. The
  // stiffness reference runs with the automatic step, another case.
  ASSERT_EQ(p.jobs.size(), 6u);
  EXPECT_EQ(p.job_of_run[0], p.job_of_run[4]);
  EXPECT_EQ(p.job_of_run[0], p.job_of_run[6]);
  EXPECT_NE(p.job_of_run[0], p.job_of_run[2]);
  EXPECT_EQ(p.jobs[p.job_of_run[6]].folder, "run.dt=1e-5");
}

// Stand-in runs: summary.json and results.h5 whose output grows with the time step (1 % per
// 1e-5 s) and whose wall time falls with it.
int fake_run(const Case& c, const RunOptions& ro, int& calls) {
  ++calls;
  fs::create_directories(ro.out_dir);
  const double dt = c.real("run.dt") > 0 ? c.real("run.dt") : 1e-5;
  nlohmann::ordered_json s;
  s["case"] = {{"path", ro.case_path}, {"hash", c.hash()}};
  s["steps"] = 1000;
  s["wall_seconds"] = 100 * 1e-5 / dt;
  s["particle_steps_per_second"] = 1e6;
  s["dt_s"] = dt;
  s["mass_flow_kg_per_h"] = 10 * (1 + 1000 * dt);
  s["packing_fraction_mean"] = 0.5;
  std::ofstream(ro.out_dir / "summary.json") << s.dump(2);
  Table coord{"coordination", {}, {}, {}};
  coord.columns.push_back(Column::real("contacts", "", "", {0, 1, 2}));
  coord.columns.push_back(Column::real("frequency_end", "", "", {1, 2, 1}));
  Table along{"profiles/along_channel", {}, {}, {}};
  along.columns.push_back(Column::real("x_LD", "", "", {0.5, 1.0}));
  along.columns.push_back(Column::real("packing", "", "", {0.5, 0.4}));
  along.columns.push_back(Column::real("v_down_m_s", "m/s", "", {0.1, 0.1 + dt * 100}));
  along.columns.push_back(Column::real("v_cross_m_s", "m/s", "", {0.0, 0.0}));
  write_results(ro.out_dir / "results.h5", {coord, along});
  return 0;
}

TEST(Study, TablesRecommendationAndResume) {
  TempDir tmp;
  StudyOptions o;
  o.case_file = demo_at_1e5(tmp);
  o.knobs = {"run.dt=1e-5,2e-5,4e-5", "neighbours.skin=0.3,0.15"};
  o.threads = 1;
  o.out_dir = tmp.path() / "study";
  o.plot = false;
  o.measure_cpu = false;  // the stand-ins' wall_seconds are the costs
  int calls = 0;
  o.run = [&calls](const Case& c, const RunOptions& ro) { return fake_run(c, ro, calls); };
  ASSERT_EQ(run_study(o), 0);
  EXPECT_EQ(calls, 4);  // skin = 0.3 is the demo's own, the run.dt=1e-5 run

  const auto j = nlohmann::json::parse(slurp(o.out_dir / "study.json"));
  ASSERT_EQ(j["runs"].size(), 5u);
  EXPECT_EQ(j["runs"][3]["folder"], "run.dt=1e-5");  // shared
  EXPECT_NEAR(j["runs"][1]["deviation"]["output_rel"].get<double>(), 0.1 / 10.1, 1e-12);
  EXPECT_NEAR(j["runs"][1]["deviation"]["cost_rel"].get<double>(), 0.5, 1e-12);
  // v_down: bins (0.1, 0.101) against (0.1, 0.102): RMS diff 0.001/sqrt(2) over RMS.
  EXPECT_NEAR(j["runs"][1]["deviation"]["velocity_rel_rms"].get<double>(),
              0.001 / std::sqrt(0.1 * 0.1 + 0.101 * 0.101), 1e-9);
  EXPECT_EQ(j["runs"][2]["within_tolerances"], false);  // +3 % output
  EXPECT_EQ(j["recommendation"][0]["value"], "2e-5");
  EXPECT_EQ(j["recommendation"][1]["value"], "0.3");  // the reference: no saving
  const std::string csv = slurp(o.out_dir / "study.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6);
  EXPECT_NE(slurp(o.out_dir / "study.md").find("| run.dt | 2e-5 |"), std::string::npos);

  int again = 0;
  o.run = [&again](const Case& c, const RunOptions& ro) { return fake_run(c, ro, again); };
  ASSERT_EQ(run_study(o), 0);
  EXPECT_EQ(again, 0);  // every run finished earlier
  EXPECT_EQ(nlohmann::json::parse(slurp(o.out_dir / "study.json"))["runs"][0]["status"], "earlier");
}

}  // namespace
}  // namespace fz::coupling
