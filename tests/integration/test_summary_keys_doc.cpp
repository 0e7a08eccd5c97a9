// Every key an extruder run writes into summary.json is documented in docs/summary.md (a key
// added to the file without its row fails here). The table's first column names keys in full or
// in the shorthand "group.a, .b" (group.b), and "group.*" documents a whole group.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "app/config/case.hpp"
#include "app/run/run_case.hpp"
#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

namespace fs = std::filesystem;

std::string trim(std::string s, const std::string& chars = " `*") {
  const auto a = s.find_first_not_of(chars);
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(chars) - a + 1);
}

std::set<std::string> documented_keys(const fs::path& md) {
  std::set<std::string> names;
  std::ifstream in(md);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("|", 0) != 0) continue;
    const auto end = line.find('|', 1);
    std::stringstream cell(line.substr(1, end - 1));
    std::string prev;
    for (std::string tok; std::getline(cell, tok, ',');) {
      tok = trim(tok);
      if (!tok.empty() && tok[0] == '.' && prev.find('.') != std::string::npos)
        tok = prev.substr(0, prev.rfind('.')) + tok;
      names.insert(tok);
      prev = tok;
    }
  }
  return names;
}

void key_paths(const nlohmann::json& j, const std::string& prefix, std::vector<std::string>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string p = prefix + it.key();
    out.push_back(p);
    if (it->is_object() && !it->empty()) key_paths(*it, p + ".", out);
  }
}

bool is_documented(const std::string& key, const std::set<std::string>& names) {
  if (names.count(key)) return true;
  for (auto dot = key.rfind('.'); dot != std::string::npos; dot = key.rfind('.', dot - 1)) {
    // "group.*" (the cell's trim takes the asterisk: "group.") documents the whole group.
    if (names.count(key.substr(0, dot) + ".*") || names.count(key.substr(0, dot) + ".")) return true;
    if (dot == 0) break;
  }
  // A group whose members are documented (e.g. "ledger" for ledger.inserted).
  const auto it = names.lower_bound(key + ".");
  return it != names.end() && it->rfind(key + ".", 0) == 0;
}

TEST(SummaryKeysDoc, EveryKeyOfAnExtruderRunIsInDocsSummary) {
  test::TempDir tmp;
  const fs::path case_file = fs::path(FZ_SOURCE_DIR) / "cases" / "filling-demo.toml";
  const Case c = Case::load(case_file, {"run.duration=0.3", "output.plots=false"});
  RunOptions opt;
  opt.out_dir = tmp.path() / "run";
  opt.threads = 1;
  opt.case_path = case_file.string();
  ASSERT_EQ(run_case(c, opt), 0);
  std::ifstream in(opt.out_dir / "summary.json");
  const auto s = nlohmann::json::parse(in);
  std::vector<std::string> keys;
  key_paths(s, "", keys);
  ASSERT_GT(keys.size(), 50u);
  const auto names = documented_keys(fs::path(FZ_SOURCE_DIR) / "docs" / "summary.md");
  for (const auto& k : keys) EXPECT_TRUE(is_documented(k, names)) << k << " is not in docs/summary.md";
}

}  // namespace
}  // namespace fz::coupling

namespace fz::coupling {
namespace {

// The back-pressure wall's keys (summary.json "back_pressure", docs/summary.md): a two-lead
// channel half filled, 20 ms at 100 rpm against the plate.
TEST(SummaryKeysDoc, EveryKeyOfTheBackPressureWallIsInDocsSummary) {
  test::TempDir tmp;
  const auto file = tmp.write(
      "bp.toml",
      "[run]\nduration = 0.02\ndt = 4e-5\n[particles]\ndiameter = 0.003\ndensity = 945\n"
      "[contact]\nstiffness = 375\nrestitution = 0.5\n[barrel]\ndiameter = 0.0508\n"
      "[screw]\nchannel_depth = 0.01016\nlead = 0.0508\nflight_thickness = 0.00508\n"
      "length = 0.1016\n[kinematics]\nrpm = 100\n[fill]\nmethod = \"lattice\"\n"
      "degree_of_fill = 0.5\nsettle_time = 0.01\n[discharge]\ntype = \"open\"\n"
      "[back_pressure]\npressure = 500\nramp_time = 0.005\n[output]\nplots = false\n"
      "flow_section_LD = 1.0\nacross_LD = 1.0\n");
  RunOptions opt;
  opt.out_dir = tmp.path() / "run";
  opt.threads = 1;
  opt.case_path = file.string();
  ASSERT_EQ(run_case(Case::load(file), opt), 0);
  std::ifstream in(opt.out_dir / "summary.json");
  const auto s = nlohmann::json::parse(in);
  ASSERT_EQ(s["back_pressure"]["boundary"], "wall");
  std::vector<std::string> keys;
  key_paths(s["back_pressure"], "back_pressure.", keys);
  ASSERT_GT(keys.size(), 15u);
  const auto names = documented_keys(fs::path(FZ_SOURCE_DIR) / "docs" / "summary.md");
  for (const auto& k : keys) EXPECT_TRUE(is_documented(k, names)) << k << " is not in docs/summary.md";
}

}  // namespace
}  // namespace fz::coupling
