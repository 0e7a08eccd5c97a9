// The case fuzzer: mutated cases generated from the declared schema (out of range, wrong type,
// NaN/inf, missing and extra keys, unknown sections, random in-range values of several keys at
// once for cross-key contradictions), each judged as `feedzone check` judges it and as the set-up
// of `feedzone run` does (scene, observers, output folder; no step). For every case: accepted or
// an InputError (exit 2) that names a key or section, never another exception (exit 1) or a
// crash, and the same verdict from both. A seeded subset runs here (FZ_FUZZ_CASES, default 150;
// FZ_FUZZ_SEED, default 1); scripts/fuzz_cases.sh runs the full set. A few of the cases also go
// through the binary, whose exit code must be 0 or 2.
#include <gtest/gtest.h>
#include <fmt/format.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include "app/config/case.hpp"
#include "app/config/schema.hpp"
#include "app/run/run_case.hpp"
#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

using test::slurp;

// The base cases the mutations start from: every section of the schema is in at least one.
struct Base {
  std::string name;
  std::string text;
};

std::vector<Base> bases() {
  const fs::path src(FZ_SOURCE_DIR);
  std::vector<Base> b;
  for (const char* f : {"cases/seed/feed-section.toml", "cases/seed/prefill.toml",
                        "cases/seed/plug-table2.toml", "cases/filling-demo.toml"})
    b.push_back({f, slurp(src / f)});
  b.push_back({"box", std::string(test::base_case()) +
                          "[[walls]]\ntype = \"cylinder_inside\"\npoint = [0.05, 0.05, 0]\n"
                          "axis = [0, 0, 1]\nradius = 0.06\n[neighbours]\nskin = 0.3\n"});
  b.push_back({"periodic",
               "[run]\nduration = 0.01\ndt = 1e-5\n[contact]\nstiffness = 375\nrestitution = 0.5\n"
               "[particles]\ncount = 50\ndiameter = 0.003\ndensity = 945\n[kinematics]\n"
               "rpm = 100.0\n[output]\nsummary_only = true\n[barrel]\ndiameter = 0.0508\n"
               "[screw]\nchannel_depth = 0.01016\nlead = 0.0508\nflight_thickness = 0.00508\n"
               "[periodic]\nlength = 0.1016\n"});
  return b;
}

// Every key of the schema, as "section.name" or "section[0].name" for arrays.
std::vector<const KeySpec*> all_keys() {
  std::vector<const KeySpec*> keys;
  for (const auto& s : schema())
    for (const auto& k : s.keys) keys.push_back(&k);
  return keys;
}

std::string key_name(const KeySpec& k) {
  const SectionSpec* s = find_section(k.section());
  return s && s->array ? fmt::format("{}[0].{}", k.section(), k.name()) : k.key;
}

std::string number(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::string s = fmt::format("{:.17g}", x);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

// A value for spec: inside its range (valid = true) or not.
std::string in_range(const KeySpec& k, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  if (!k.range.allowed.empty())
    return fmt::format("\"{}\"", k.range.allowed[rng() % k.range.allowed.size()]);
  double lo = k.range.min ? k.range.min->value : -10, hi = k.range.max ? k.range.max->value : 10;
  if (!k.range.max) hi = std::max(lo, 0.0) + (u(rng) < 0.5 ? 1 : 1e3) * (std::abs(lo) + 1);
  double x = lo + (hi - lo) * u(rng);
  if (k.type == ValueType::Integer) return std::to_string(static_cast<std::int64_t>(std::llround(x)));
  if (k.type == ValueType::Boolean) return u(rng) < 0.5 ? "true" : "false";
  if (k.type == ValueType::String) return "\"fuzz\"";
  if (k.type == ValueType::RealVector3)
    return fmt::format("[{}, {}, {}]", number(x), number(lo + (hi - lo) * u(rng)),
                       number(lo + (hi - lo) * u(rng)));
  if (k.type == ValueType::RealList) return fmt::format("[{}, {}]", number(x), number(x));
  return number(x);
}

std::string bad_value(const KeySpec& k, std::mt19937_64& rng) {
  std::vector<std::string> v = {"nan", "inf", "-inf", "\"text\"", "true", "[1.0, 2.0]",
                                "{ a = 1 }", "1e300", "-1e300", "0", "-1", "3000.0"};
  if (k.range.min) {
    const double m = k.range.min->value;
    v.push_back(number(k.range.min->closed ? m - 1e-9 * (std::abs(m) + 1) : m));
  }
  if (k.range.max) {
    const double m = k.range.max->value;
    v.push_back(number(k.range.max->closed ? m + 1e-9 * (std::abs(m) + 1) : m));
  }
  if (k.type == ValueType::RealVector3) v.insert(v.end(), {"[1.0, 2.0]", "[nan, 0.0, 0.0]"});
  if (!k.range.allowed.empty()) v.push_back("\"" + k.range.allowed.front() + "x\"");
  return v[rng() % v.size()];
}

struct Mutant {
  std::string label;                // what was done, for the failure message
  std::string text;                 // the case file
  std::vector<std::string> sets;    // --set overrides
};

// One mutated case.
Mutant mutate(const std::vector<Base>& b, const std::vector<const KeySpec*>& keys,
              std::mt19937_64& rng) {
  const Base& base = b[rng() % b.size()];
  Mutant m{base.name, base.text, {}};
  const int kind = static_cast<int>(rng() % 10);
  const KeySpec& k = *keys[rng() % keys.size()];
  if (kind <= 3) {  // one key with a bad value
    m.sets.push_back(key_name(k) + "=" + bad_value(k, rng));
  } else if (kind <= 6) {  // several keys at random values in range: cross-key contradictions
    const int n = 1 + static_cast<int>(rng() % 3);
    for (int i = 0; i < n; ++i) {
      const KeySpec& q = *keys[rng() % keys.size()];
      m.sets.push_back(key_name(q) + "=" + in_range(q, rng));
    }
  } else if (kind == 7) {  // a line of the file removed (a key, or a section header)
    auto lines = test::lines_of(m.text);
    if (!lines.empty()) {
      const std::size_t i = rng() % lines.size();
      m.label += " without line " + std::to_string(i + 1) + " '" + lines[i] + "'";
      lines.erase(lines.begin() + static_cast<long>(i));
    }
    m.text = test::join(lines);
  } else if (kind == 8) {  // an extra key in a section, or an unknown section
    // Built by appending: GCC 12's -Wrestrict misreads `"[" + std::string` (a false positive of
    // the inlined insert at position 0), and CI builds with warnings as errors.
    m.text += rng() % 2 ? std::string("[").append(k.section()).append("]\nbogus_key = 1\n")
                        : std::string("[bogus_section]\nx = 1\n");
  } else {  // a key set twice in the file (a TOML error) or an empty value
    m.text += rng() % 2 ? "[run]\nduration = 1.0\n" : "[run]\nseed =\n";
  }
  for (const auto& s : m.sets) m.label += " --set " + s;
  return m;
}

// Whether an error message names a key or a section of the schema.
bool names_a_key(const std::string& message) {
  static const std::set<std::string> names = [] {
    std::set<std::string> n;
    for (const auto& s : schema()) {
      n.insert("[" + s.name + "]");
      n.insert("[[" + s.name + "]]");
      for (const auto& k : s.keys) n.insert(s.array ? s.name + "[" : k.key);
    }
    return n;
  }();
  for (const auto& n : names)
    if (message.find(n) != std::string::npos) return true;
  // An unknown key or section is named as given, with "unknown"; a TOML syntax error by line.
  return message.find("unknown ") != std::string::npos ||
         message.find("TOML syntax error") != std::string::npos ||
         message.find("not a TOML value") != std::string::npos;
}

struct Verdict {
  int code = 0;  // 0 accepted, 2 InputError, 1 anything else
  std::string message;
};

// `feedzone check`'s judgement.
Verdict judge_check(const fs::path& file, const std::vector<std::string>& sets) {
  try {
    const Case c = Case::load(file, sets);
    check_run_set_up(c);
    return {0, ""};
  } catch (const InputError& e) {
    return {2, e.what()};
  } catch (const std::exception& e) {
    return {1, e.what()};
  }
}

// The set-up of `feedzone run`, stopped before its first step. Plug-only cases: not a run.
struct SetUpDone {};
Verdict judge_run(const fs::path& file, const std::vector<std::string>& sets, const fs::path& out) {
  try {
    const Case c = Case::load(file, sets);
    RunOptions opt;
    opt.out_dir = out;
    opt.threads = 1;
    opt.force = true;
    opt.after_set_up = [] { throw SetUpDone{}; };
    run_case(c, opt);
    return {1, "the run did not stop after its set-up"};
  } catch (const SetUpDone&) {
    return {0, ""};
  } catch (const InputError& e) {
    return {2, e.what()};
  } catch (const std::exception& e) {
    return {1, e.what()};
  }
}

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

TEST(CaseFuzz, EveryMutantIsAcceptedOrRefusedNamingAKeyAndCheckAgreesWithRun) {
  const int n = env_int("FZ_FUZZ_CASES", 150);
  const int seed = env_int("FZ_FUZZ_SEED", 1);
  const auto b = bases();
  const auto keys = all_keys();
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  TempDir tmp;
  int accepted = 0, refused = 0, failures = 0;
  for (int i = 0; i < n; ++i) {
    const Mutant m = mutate(b, keys, rng);
    const fs::path file = tmp.write("case.toml", m.text);
    const Verdict check = judge_check(file, m.sets);
    EXPECT_NE(check.code, 1) << "case " << i << " (" << m.label << "): internal error from check: "
                             << check.message;
    if (check.code == 2) {
      EXPECT_TRUE(names_a_key(check.message)) << "case " << i << " (" << m.label << "): "
                                              << check.message;
    }
    bool plug = false;
    try {
      plug = check.code == 0 && !check_run_set_up(Case::load(file, m.sets));
    } catch (...) {
    }
    if (!plug) {
      const Verdict run = judge_run(file, m.sets, tmp.path() / "out");
      EXPECT_EQ(run.code, check.code) << "case " << i << " (" << m.label << "): check says "
                                      << check.message << "; run says " << run.message;
      if (run.code == 2 && check.code == 2) {
        EXPECT_EQ(run.message, check.message) << m.label;
      }
      std::error_code ec;
      fs::remove_all(tmp.path() / "out", ec);
      fs::remove_all(tmp.path() / "out.partial", ec);
    }
    (check.code == 0 ? accepted : refused)++;
    if (::testing::Test::HasFailure() && ++failures > 20) break;
  }
  std::printf("case fuzzer: seed %d, %d cases: %d accepted, %d refused with a key named\n", seed,
              n, accepted, refused);
  EXPECT_GT(refused, n / 4);  // the mutations do reach the checks
  EXPECT_GT(accepted, 0);
}

// A handful through the binary: exit 0 or 2 only, never 1 or a signal.
TEST(CaseFuzz, BinaryCheckExitsZeroOrTwo) {
  const fs::path exe = fs::path(FZ_BINARY_DIR) / "feedzone";
  const auto b = bases();
  const auto keys = all_keys();
  std::mt19937_64 rng(static_cast<std::uint64_t>(env_int("FZ_FUZZ_SEED", 1)) + 99);
  TempDir tmp;
  for (int i = 0; i < env_int("FZ_FUZZ_BINARY_CASES", 25); ++i) {
    const Mutant m = mutate(b, keys, rng);
    tmp.write("case.toml", m.text);
    std::string cmd = "cd '" + tmp.path().string() + "' && '" + exe.string() + "' check case.toml";
    for (const auto& s : m.sets) cmd += " --set '" + s + "'";
    cmd += " >/dev/null 2>stderr";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << m.label;
    const int code = WEXITSTATUS(status);
    EXPECT_TRUE(code == 0 || code == 2) << m.label << ": exit " << code << ": "
                                        << slurp(tmp.path() / "stderr");
  }
}

}  // namespace
}  // namespace fz::coupling
