// `feedzone plug` at the command level (run_plug_command on case files in a temporary folder):
// the seed case exits 0 and its summary.json holds the headline figures, with the open-discharge
// specific output equal to eq (1.3) computed here from the geometry alone, and the back-pressure
// headline (docs/plug-model.md §7) equal to the constant-coefficient closed form; every bad
// input tried here exits 2 with a message naming the input (file:line:key where the case
// gives it) and leaves no output folder behind.
#include "app/run/plug_alone.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>

#include "app/config/case.hpp"
#include "app/scene/dem_scene.hpp"
#include "tests/darnell_mol_reference.hpp"
#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

const fs::path seed_case = fs::path(FZ_SOURCE_DIR) / "cases/seed/plug-table2.toml";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

// The seed case's text with the line that sets `key` (in any section) replaced by `line`; an empty
// `line` deletes it. Fails the test when the key is not found.
std::string with_line(const std::string& text, const std::string& key, const std::string& line) {
  auto lines = test::lines_of(text);
  const std::regex re("^" + key + "\\s*=.*");
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (std::regex_match(lines[i], re)) {
      if (line.empty())
        lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i));
      else
        lines[i] = line;
      return test::join(lines);
    }
  ADD_FAILURE() << "no line sets " << key;
  return text;
}

// 1-based line of the first line starting with `prefix`, 0 when none.
int line_of(const std::string& text, const std::string& prefix) {
  const auto lines = test::lines_of(text);
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].rfind(prefix, 0) == 0) return static_cast<int>(i) + 1;
  return 0;
}

struct Result {
  int code = -1;
  std::string out, err;
};

// run_plug_command with stdout and stderr captured.
Result run_plug(const fs::path& case_file, const fs::path& out_dir,
                const std::vector<std::string>& sets = {}) {
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  Result r;
  r.code = run_plug_command(case_file, out_dir, false, sets);
  std::fflush(stdout);
  std::fflush(stderr);
  r.out = testing::internal::GetCapturedStdout();
  r.err = testing::internal::GetCapturedStderr();
  return r;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A bad input: exit code 2, every `parts` in the message, and no output folder (nor its staging
// folder) created.
void expect_refused(const std::string& case_text, const std::vector<std::string>& parts,
                    const std::vector<std::string>& sets = {}) {
  TempDir tmp;
  const fs::path file = tmp.write("plug.toml", case_text);
  const fs::path out = tmp.path() / "out";
  const Result r = run_plug(file, out, sets);
  EXPECT_EQ(r.code, 2) << r.err;
  for (const auto& p : parts)
    EXPECT_TRUE(contains(r.err, p)) << "expected '" << p << "' in\n" << r.err;
  EXPECT_FALSE(contains(r.err, "nan")) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "output folder written for a refused case";
  EXPECT_FALSE(fs::exists(out.string() + ".partial")) << "staging folder left for a refused case";
}

// Darnell & Mol (1956) / Tadmor & Klein (1970) for the seed geometry (docs/plug-model.md §1-§3),
// written out here independently of fz::plug:
// helix angles, widths, K and M0 of eq (1.6), theta0 from its explicit solution, and the
// open-discharge specific output of eq (1.3), 60 rho_b pi^2 H D_b (D_b - H) F(theta0) [kg/h/rpm].
struct SeedTheory {
  double Db = 0.0508, H = 0.01016, L = 0.0508, e = 0.00508, fb = 0.28, fs = 0.25, rho = 524.475;
  double rpm = 100.0;
  double Dm = Db - H, Ds = Db - 2 * H;
  double tb = std::atan(L / (std::numbers::pi * Db));
  double tm = std::atan(L / (std::numbers::pi * Dm));
  double ts = std::atan(L / (std::numbers::pi * Ds));
  double Wb = L * std::cos(tb) - e, Ws = L * std::cos(ts) - e;
  double K = (Dm / Db) * (std::sin(tm) + fs * std::cos(tm)) / (std::cos(tm) - fs * std::sin(tm));
  double M0 = 2 * (H / Wb) * (fs / fb) * std::sin(tb) * (K + (Dm / Db) / std::tan(tm)) +
              (Ws / Wb) * (fs / fb) * std::sin(tb) * (K + (Ds / Db) / std::tan(ts));
  double theta0 = std::acos(M0 / std::sqrt(1 + K * K)) - std::atan(K);
  double F = std::tan(theta0) * std::tan(tb) / (std::tan(theta0) + std::tan(tb));
  double specific_output = 60 * rho * std::numbers::pi * std::numbers::pi * H * Db * (Db - H) * F;
  // Positive displacement (theta = 90 deg): rho_b N L times the annulus pi Dbar H [kg/h].
  double pd_kg_per_h = rho * (rpm / 60) * L * std::numbers::pi * Dm * H * 3600;
};

TEST(PlugCommand, SeedCaseSummaryHoldsTheClosedFormOpenDischargeOutput) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const Result r = run_plug(seed_case, out);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "profile.csv"));
  EXPECT_TRUE(fs::exists(out / "profile.h5"));
  const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  for (const char* key : {"model", "mass_flow_kg_per_h", "specific_output_kg_per_h_per_rpm",
                          "conveying_angle_deg", "pressure_in_Pa", "pressure_out_Pa"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j.at("model"), "darnell_mol");
  EXPECT_EQ(j.at("mode"), "pressure_out");
  EXPECT_EQ(j.at("pressure_in_Pa").get<double>(), 1e3);
  EXPECT_NEAR(j.at("pressure_out_Pa").get<double>(), 1e5, 1e5 * 1e-8);
  EXPECT_EQ(j.at("case").at("hash").get<std::string>(), Case::load(seed_case).hash());

  const SeedTheory t;
  EXPECT_NEAR(t.K, 0.57556, 5e-6);  // the figures docs/plug-model.md §3 quotes
  EXPECT_NEAR(t.M0, 0.75297, 5e-6);
  const fz::test::DarnellMolReference ref;  // the same formulas, the second copy the plug tests use
  EXPECT_NEAR(t.K, ref.K(), 1e-14);
  EXPECT_NEAR(t.M0, ref.M0(), 1e-14);
  const auto& od = j.at("open_discharge");
  EXPECT_NEAR(od.at("specific_output_kg_per_h_per_rpm").get<double>(), t.specific_output,
              1e-9 * t.specific_output);
  EXPECT_NEAR(od.at("conveying_angle_deg").get<double>(), t.theta0 * 180 / std::numbers::pi, 1e-9);
  // A back pressure above P1 needs theta below theta0: less than the open-discharge output.
  EXPECT_LT(j.at("specific_output_kg_per_h_per_rpm").get<double>(), t.specific_output);
  EXPECT_TRUE(contains(r.out, "G0/N = 1.0874 kg/h/rpm")) << r.out;
}

// The back-pressure headline of docs/plug-model.md §7: P1 = 1 kPa to P_out = 0.1 MPa over five
// turns with constant coefficients is P = P1 e^{a l}, a = ln(100)/0.254 m; the angle follows from
// eq (1.6) with M = M0 + B a sin(thetabar), G from eq (1.3), the torque from eq (1.5).
TEST(PlugCommand, SeedBackPressureHeadlineIsTheClosedForm) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const Result r = run_plug(seed_case, out);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  const fz::test::DarnellMolReference ref;  // the seed case's inputs (plug-table2.toml)
  ASSERT_EQ(j.at("flow_area"), "annulus");
  const double a = std::log(1e5 / 1e3) / 0.254;
  const double theta = ref.theta_for_dlnP_dl(a);
  const double G = ref.mass_flow(theta, ref.annulus_area()) * 3600;
  const double torque = ref.torque(theta, 1e3, 0.254);
  EXPECT_NEAR(j.at("mass_flow_kg_per_h").get<double>(), G, 1e-7 * G);
  EXPECT_NEAR(j.at("conveying_angle_deg").get<double>(), theta * 180 / std::numbers::pi, 1e-6);
  EXPECT_NEAR(j.at("screw_torque_N_m").get<double>(), torque, 1e-6 * torque);
  EXPECT_NEAR(j.at("open_discharge").at("K").get<double>(), ref.K(), 1e-12);
  EXPECT_NEAR(j.at("open_discharge").at("M0").get<double>(), ref.M0(), 1e-12);
  EXPECT_NEAR(j.at("open_discharge").at("B_m").get<double>(), ref.B(), 1e-14);
  // The figures as docs/plug-model.md §7 prints them.
  EXPECT_NEAR(G, 49.19, 5e-3);
  EXPECT_NEAR(theta * 180 / std::numbers::pi, 5.653, 5e-4);
  EXPECT_NEAR(a, 18.13, 5e-3);
  EXPECT_NEAR(torque, 4.72, 5e-3);
  // With the flights' volume removed (eq (1.2)) the open discharge is the case header's 0.9704.
  EXPECT_NEAR(ref.specific_output(ref.theta0(), ref.channel_area()), 0.9704, 5e-5);
}

TEST(PlugCommand, PressureOutEqualToPressureInIsOpenDischarge) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const Result r = run_plug(seed_case, out, {"plug.pressure_out=1.0e3"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  const SeedTheory t;
  EXPECT_EQ(j.at("mode"), "open_discharge");
  EXPECT_NEAR(j.at("specific_output_kg_per_h_per_rpm").get<double>(), t.specific_output,
              1e-9 * t.specific_output);
  EXPECT_NEAR(j.at("mass_flow_kg_per_h").get<double>(), t.specific_output * t.rpm,
              1e-9 * t.specific_output * t.rpm);
  EXPECT_NEAR(j.at("pressure_out_Pa").get<double>(), 1e3, 1e3 * 1e-8);  // dP/dz = 0
}

TEST(PlugCommand, FrictionAndDepthTablesThatAreConstantGiveTheConstantResult) {
  const std::string seed = slurp(seed_case);
  std::string text = with_line(seed, "barrel",
                               "barrel_position = [0.0, 0.1, 0.254]\n"
                               "barrel_value = [0.28, 0.28, 0.28]");
  text = with_line(text, "screw",
                   "screw_temperature = [300.0, 400.0]\nscrew_value = [0.25, 0.25]\n"
                   "temperature_profile_position = [0.0, 0.254]\n"
                   "temperature_profile_value = [320.0, 380.0]");
  text =
      with_line(text, "channel_depth",
                "channel_depth_position = [0.0, 0.254]\nchannel_depth_value = [0.01016, 0.01016]");
  TempDir tmp;
  const Result a = run_plug(tmp.write("tables.toml", text), tmp.path() / "a");
  const Result b = run_plug(seed_case, tmp.path() / "b");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  const auto ja = nlohmann::json::parse(slurp(tmp.path() / "a/summary.json"));
  const auto jb = nlohmann::json::parse(slurp(tmp.path() / "b/summary.json"));
  const double Ga = ja.at("mass_flow_kg_per_h"), Gb = jb.at("mass_flow_kg_per_h");
  EXPECT_NEAR(Ga, Gb, 1e-8 * Gb);
}

TEST(PlugCommand, ScrewFrictionAboveBarrelFrictionWithPressureRiseHasNoConveyingAngle) {
  std::string text = with_line(slurp(seed_case), "barrel", "barrel = 0.2");
  text = with_line(text, "screw", "screw = 0.3");
  expect_refused(
      text,
      {"plug.toml:" + std::to_string(line_of(text, "barrel =")) + ":1: plug_friction.barrel: ",
       "no open-discharge conveying angle in (0, 90 deg)", "M0 = ", ">= 1", "must exceed"});
}

TEST(PlugCommand, MassFlowAbovePositiveDisplacementLimitNamesTheLimit) {
  const std::string text = with_line(slurp(seed_case), "pressure_out", "mass_flow = 0.1");
  const SeedTheory t;
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const Result r = run_plug(tmp.write("plug.toml", text), out);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "plug.toml:" + std::to_string(line_of(text, "mass_flow")) +
                                  ":1: plug.mass_flow: mass_flow = 360 kg/h"))
      << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, std::regex("limit rho_b N L area = ([0-9.e+]+) kg/h")))
      << r.err;
  EXPECT_NEAR(std::stod(m[1]), t.pd_kg_per_h, 1e-5 * t.pd_kg_per_h);  // printed to 6 digits
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
}

TEST(PlugCommand, ZeroSpeedIsRefused) {
  const std::string text = with_line(slurp(seed_case), "screw_speed_rpm", "screw_speed_rpm = 0");
  expect_refused(text, {"plug.toml:" + std::to_string(line_of(text, "screw_speed_rpm")) +
                        ":1: plug_operation.screw_speed_rpm = 0 is out of range (0, 6000]"});
}

TEST(PlugCommand, ZeroBarrelFrictionIsRefused) {
  const std::string text = with_line(slurp(seed_case), "barrel", "barrel = 0.0");
  expect_refused(text, {"plug_friction.barrel", "barrel_friction must be > 0"});
}

TEST(PlugCommand, NegativeInputsAreRefused) {
  const std::string seed = slurp(seed_case);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"barrel_diameter", "plug_geometry.barrel_diameter"},
      {"channel_depth", "plug_geometry.channel_depth"},
      {"lead", "plug_geometry.lead"},
      {"flight_width", "plug_geometry.flight_width"},
      {"length", "plug_geometry.length"},
      {"screw_speed_rpm", "plug_operation.screw_speed_rpm"},
      {"barrel", "plug_friction.barrel"},
      {"screw", "plug_friction.screw"},
      {"value", "plug_bulk_density.value"},
      {"pressure_in", "plug.pressure_in"},
      {"pressure_out", "plug.pressure_out"},
      {"rel_tol", "plug_solver.rel_tol"},
  };
  for (const auto& [name, key] : cases) {
    SCOPED_TRACE(key);
    const std::string text = with_line(seed, name, name + " = -1.0");
    expect_refused(text, {"plug.toml:" + std::to_string(line_of(text, name + " = -1.0")) +
                          ":1: " + key + " = -1 is out of range"});
  }
  expect_refused(with_line(seed, "pressure_out", "mass_flow = -0.01"),
                 {"plug.mass_flow = -0.01 is out of range"});
}

TEST(PlugCommand, BothOrNeitherEndConditionIsRefused) {
  const std::string seed = slurp(seed_case);
  const std::string both = with_line(seed, "pressure_in", "pressure_in = 1.0e3\nmass_flow = 0.01");
  expect_refused(both,
                 {"plug.toml:" + std::to_string(line_of(both, "pressure_out")) +
                      ":1: plug.pressure_out is given together with plug.mass_flow (at ",
                  "plug.toml:" + std::to_string(line_of(both, "mass_flow")) + ":1)", "not both"});
  expect_refused(with_line(seed, "pressure_out", ""),
                 {"[plug] needs one end condition: plug.mass_flow", "plug.pressure_out"});
  // The same check for an override.
  expect_refused(seed, {"plug.pressure_out", "plug.mass_flow", "not both"},
                 {"plug.mass_flow=0.01"});
}

TEST(PlugCommand, PressureThatWouldOverflowIsRefusedAtMaxPressure) {
  std::string text = with_line(slurp(seed_case), "pressure_out", "mass_flow = 0.001");
  text = with_line(text, "length", "length = 5.0");
  expect_refused(text, {"plug.max_pressure: pressure reaches max_pressure = 1e+09 Pa at l = ",
                        "ln(P/P1) limit 13.8155"});
  // An end pressure at or above max_pressure is refused by the schema's cross-check.
  expect_refused(with_line(slurp(seed_case), "pressure_out", "pressure_out = 1.0e9"),
                 {"plug.pressure_out = 1000000000 Pa must be below plug.max_pressure"});
}

TEST(PlugCommand, SchemaErrorsNameFileLineAndKey) {
  const std::string seed = slurp(seed_case);
  const std::string typo = with_line(seed, "barrel", "barell = 0.28");
  const int line = line_of(typo, "barell");
  expect_refused(typo, {"plug.toml:" + std::to_string(line) +
                        ":1: unknown key plug_friction.barell (did you mean "
                        "plug_friction.barrel?)"});
  expect_refused(with_line(seed, "model", "model = \"darnell\""),
                 {"plug.model = \"darnell\" is not one of \"darnell_mol\", \"tadmor_klein\""});
  expect_refused(with_line(seed, "flights", "flights = 1.5"),
                 {"plug_geometry.flights = 1.5 has the wrong type: expected an integer"});
  expect_refused(seed, {"plug.toml: --set plug_operation.screw_speed_rpm=fast: value 'fast'"},
                 {"plug_operation.screw_speed_rpm=fast"});
  // Stress ratios mean something only for Tadmor–Klein.
  expect_refused(seed + "\n[plug_stress_ratios]\nbarrel = 0.5\n",
                 {"[plug_stress_ratios] applies only when plug.model is \"tadmor_klein\""});
}

TEST(PlugCommand, DemCaseIsRefusedNamingTheMissingSections) {
  expect_refused(slurp(fs::path(FZ_SOURCE_DIR) / "cases/filling-demo.toml"),
                 {"missing [plug], [plug_geometry], [plug_operation], [plug_friction], "
                  "[plug_bulk_density]: feedzone plug needs"});
}

TEST(PlugCommand, PlugAndDemCasesBothValidateAgainstTheOneSchema) {
  const Case plug = Case::load(seed_case);
  EXPECT_TRUE(plug.declared("plug"));
  EXPECT_FALSE(plug.declared("particles"));
  EXPECT_FALSE(plug.has("plug.mass_flow"));  // optional key left out: no value
  EXPECT_EQ(plug.real("plug.pressure_out"), 1e5);
  const Case dem = Case::load(fs::path(FZ_SOURCE_DIR) / "cases/filling-demo.toml");
  EXPECT_FALSE(dem.declared("plug"));
  EXPECT_FALSE(dem.has("plug.model"));
  // A DEM run of the plug-only case names the DEM sections it lacks.
  try {
    (void)build_dem_scene(plug);
    ADD_FAILURE() << "build_dem_scene accepted a case without DEM sections";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(),
                         "missing [run], [particles], [insert], [contact]: a DEM run "
                         "needs"))
        << e.what();
  }
}

TEST(PlugCommand, FeedzoneCheckAcceptsThePlugCase) {
  TempDir tmp;
  // The arguments by appending (GCC 12's -Wrestrict misreads `"..." + std::string` here).
  const auto r =
      test::run_feedzone(tmp, std::string("check '").append(seed_case.string()).append("'"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "ok " + Case::load(seed_case).hash() + "\n");
}

}  // namespace
}  // namespace fz::coupling
