// The built feedzone binary: `check` on a bad file exits with 2 and names the key on stderr;
// on a good file it exits with 0 and prints ok and the hash. The test target depends on feedzone;
// a missing binary fails.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>

#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

struct Result {
  int code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

Result run(const TempDir& tmp, const std::string& args) {
  const fs::path exe = fs::path(FZ_BINARY_DIR) / "feedzone";
  const auto out = tmp.path() / "stdout", err = tmp.path() / "stderr";
  const std::string cmd = "cd '" + tmp.path().string() + "' && '" + exe.string() + "' " + args +
                          " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

bool have_binary() { return fs::exists(fs::path(FZ_BINARY_DIR) / "feedzone"); }

TEST(Cli, CheckBadFileExitsTwoAndNamesTheKey) {
  ASSERT_TRUE(have_binary()) << "build/feedzone missing: the test target depends on feedzone";
  TempDir tmp;
  tmp.write("bad.toml", test::replace_line(12, "restitution = 1.5"));
  const Result r = run(tmp, "check bad.toml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(
                "feedzone: error: bad.toml:12:1: contact.restitution = 1.5 is out of range (0, 1]"),
            std::string::npos)
      << r.err;
}

TEST(Cli, CheckGoodFilePrintsOkAndHash) {
  ASSERT_TRUE(have_binary()) << "build/feedzone missing: the test target depends on feedzone";
  TempDir tmp;
  tmp.write("good.toml", test::base_case());
  const Result r = run(tmp, "check good.toml --set contact.restitution=0.9");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("ok ", 0), 0u) << r.out;
  // "ok " and the 16 hex digits of the hash on the first line; the dry run's lines follow.
  EXPECT_EQ(r.out.find('\n'), 3u + 16u) << r.out;
  EXPECT_NE(r.out.find("  time step "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pellets: 10 at the start"), std::string::npos) << r.out;
}

TEST(Cli, BadSetAndBadUsageExitTwo) {
  ASSERT_TRUE(have_binary()) << "build/feedzone missing: the test target depends on feedzone";
  TempDir tmp;
  tmp.write("good.toml", test::base_case());
  Result r = run(tmp, "check good.toml --set particles.densty=1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("particles.densty"), std::string::npos) << r.err;
  r = run(tmp, "check");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("feedzone: error: "), std::string::npos) << r.err;
  r = run(tmp, "frobnicate");
  EXPECT_EQ(r.code, 2);
  r = run(tmp, "check missing.toml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.toml"), std::string::npos) << r.err;
}

TEST(Cli, RunRefusesAnExistingOutputFolder) {
  ASSERT_TRUE(have_binary()) << "build/feedzone missing: the test target depends on feedzone";
  TempDir tmp;
  tmp.write("good.toml", test::base_case());
  fs::create_directories(tmp.path() / "results" / "good");
  tmp.write("results/good/keep.txt", "keep");
  const Result r = run(tmp, "run good.toml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(tmp.path() / "results" / "good" / "keep.txt"), "keep");
}

TEST(Cli, VersionAndSchema) {
  ASSERT_TRUE(have_binary()) << "build/feedzone missing: the test target depends on feedzone";
  TempDir tmp;
  Result r = run(tmp, "--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_FALSE(r.out.empty());
  r = run(tmp, "schema --out ref/parameters.md");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(tmp.path() / "ref" / "parameters.md").find("## [contact]"), std::string::npos);
}

}  // namespace
}  // namespace fz::coupling
