// `feedzone schema` prints the parameter reference and writes nothing; with --out it writes
// exactly that text to the file.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "app/config/schema.hpp"
#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

namespace fs = std::filesystem;

using test::slurp;

TEST(SchemaCommand, PrintsWithoutOutAndWritesOnlyWhenAsked) {
  const fs::path exe = fs::path(FZ_BINARY_DIR) / "feedzone";
  ASSERT_TRUE(fs::exists(exe)) << "the test needs " << exe;
  test::TempDir tmp;
  const std::string cd = "cd '" + tmp.path().string() + "' && '" + exe.string() + "' schema";
  ASSERT_EQ(std::system((cd + " > printed.md").c_str()), 0);
  EXPECT_EQ(slurp(tmp.path() / "printed.md"), schema_markdown());
  EXPECT_FALSE(fs::exists(tmp.path() / "docs")) << "schema without --out wrote a file";
  ASSERT_EQ(std::system((cd + " --out ref/parameters.md > /dev/null").c_str()), 0);
  EXPECT_EQ(slurp(tmp.path() / "ref" / "parameters.md"), schema_markdown());
}

}  // namespace
}  // namespace fz::coupling
