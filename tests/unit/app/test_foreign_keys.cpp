// Keys other DEM codes use (young_modulus, poisson_ratio, shape, ...) are refused with what
// feedzone takes instead, at their file and line, not with a guess at a typo.
#include <gtest/gtest.h>

#include "app/config/case.hpp"
#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

std::string error_at(const std::string& text) {
  test::TempDir tmp;
  const auto file = tmp.write("foreign.toml", text);
  try {
    Case::load(file);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return {};
}

TEST(ForeignKeys, YoungsModulusPointsToTheStiffness) {
  // Line 11 is `stiffness = 375` in [contact]; the foreign key goes after it as line 12.
  const auto msg = error_at(test::insert_after(11, "young_modulus = 1e9"));
  EXPECT_NE(msg.find("foreign.toml:12:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("contact.young_modulus"), std::string::npos) << msg;
  EXPECT_NE(msg.find("contact.stiffness"), std::string::npos) << msg;
  EXPECT_NE(msg.find("docs/materials.md"), std::string::npos) << msg;
}

TEST(ForeignKeys, SpellingsAndOtherInputsAreRecognised) {
  EXPECT_NE(error_at(test::insert_after(11, "PoissonRatio = 0.4")).find("tangential_stiffness_ratio"),
            std::string::npos);
  EXPECT_NE(error_at(test::insert_after(6, "shape = \"cylinder\"")).find("pellets are spheres"),
            std::string::npos);
  EXPECT_NE(error_at(test::insert_after(2, "time_step = 1e-5")).find("run.dt"), std::string::npos);
  // A near miss that is no other code's key still gets the typo suggestion.
  EXPECT_NE(error_at(test::insert_after(2, "seeed = 3")).find("did you mean run.seed?"),
            std::string::npos);
}

}  // namespace
}  // namespace fz::coupling
