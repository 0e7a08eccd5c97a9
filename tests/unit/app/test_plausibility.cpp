// Unit slips inside the allowed ranges are warned about with the value probably meant; the
// seed's own values give no warning.
#include <gtest/gtest.h>

#include "app/config/case.hpp"
#include "app/config/plausibility.hpp"
#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

std::vector<std::string> warnings_for(const std::vector<std::string>& sets) {
  const auto demo = std::filesystem::path(FZ_SOURCE_DIR) / "cases" / "filling-demo.toml";
  return unit_slip_warnings(Case::load(demo, sets));
}

TEST(Plausibility, TheDemoHasNoUnitSlip) { EXPECT_TRUE(warnings_for({}).empty()); }

TEST(Plausibility, MillimetresAndGramsPerCubicCentimetreAreCaught) {
  const auto w = warnings_for({"particles.density=0.945"});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("particles.density = 0.945"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("did you mean 945"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("--set"), std::string::npos) << w[0];  // where it was given
}

TEST(Plausibility, ALengthInMillimetresIsCaughtAtItsLine) {
  test::TempDir tmp;
  // The base case's pellets at 3 "m": line 5 of the file.
  const auto file = tmp.write("mm.toml", test::replace_line(5, "diameter = 3"));
  const auto w = unit_slip_warnings(Case::load(file));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("mm.toml:5:"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("did you mean 0.003 (3 mm)"), std::string::npos) << w[0];
}

}  // namespace
}  // namespace fz::coupling
