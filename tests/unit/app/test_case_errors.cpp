// Every kind of bad case input raises InputError naming the file, the line and the key (and the
// allowed type or range); all errors of a file are reported together.
#include <gtest/gtest.h>

#include "app/config/case.hpp"
#include "tests/case_test_util.hpp"

namespace fz::coupling {
namespace {

using test::insert_after;
using test::replace_line;
using test::TempDir;

// Loads text as a case file and returns the InputError message; fails the test if none.
std::string error_of(const TempDir& tmp, const std::string& text,
                     const std::vector<std::string>& overrides = {}) {
  const auto file = tmp.write("bad.toml", text);
  try {
    Case::load(file, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return {};
}

// Asserts the message names the file, "file:line:" and each fragment.
void expect_error(const std::string& text, int line, const std::vector<std::string>& fragments) {
  TempDir tmp;
  const std::string msg = error_of(tmp, text);
  const std::string file = (tmp.path() / "bad.toml").string();
  EXPECT_NE(msg.find(file + ":" + std::to_string(line) + ":"), std::string::npos)
      << "expected " << file << ":" << line << ": in\n"
      << msg;
  for (const auto& f : fragments)
    EXPECT_NE(msg.find(f), std::string::npos) << "expected '" << f << "' in\n" << msg;
}

TEST(CaseErrors, BaseCaseIsValid) {
  TempDir tmp;
  EXPECT_NO_THROW(Case::load(tmp.write("ok.toml", test::base_case())));
}

TEST(CaseErrors, UnknownKey) {
  expect_error(insert_after(2, "colour = 3"), 3, {"unknown key run.colour"});
}

TEST(CaseErrors, NearMissKeySuggestsTheRightOne) {
  expect_error(insert_after(2, "seeed = 3"), 3, {"run.seeed", "did you mean run.seed?"});
  expect_error(insert_after(4, "diametre = 0.003"), 5,
               {"particles.diametre", "did you mean particles.diameter?"});
}

TEST(CaseErrors, KeyInTheWrongSectionSuggestsItsSection) {
  expect_error(insert_after(2, "restitution = 0.5"), 3,
               {"run.restitution", "did you mean contact.restitution?"});
}

TEST(CaseErrors, UnknownSection) {
  expect_error(std::string(test::base_case()) + "[cooling]\nx = 1\n", 17,
               {"unknown section [cooling]"});
  expect_error(std::string(test::base_case()) + "[neighbors]\nskin = 1\n", 17,
               {"unknown section [neighbors]", "did you mean [neighbours]?"});
}

TEST(CaseErrors, WrongType) {
  expect_error(replace_line(4, "count = \"ten\""), 4, {"particles.count", "wrong type", "integer"});
  expect_error(replace_line(4, "count = 10.5"), 4, {"particles.count", "wrong type", "integer"});
  expect_error(replace_line(5, "diameter = true"), 5, {"particles.diameter", "wrong type", "real"});
  expect_error(replace_line(8, "lo = [0, 0]"), 8, {"insert.lo", "wrong type", "3 real numbers"});
  expect_error(replace_line(14, "type = 3"), 14, {"walls[0].type", "wrong type", "string"});
}

TEST(CaseErrors, IntegerIsAcceptedWhereRealIsExpected) {
  TempDir tmp;
  const Case c = Case::load(tmp.write("ok.toml", replace_line(5, "diameter = 1")));
  EXPECT_EQ(c.real("particles.diameter"), 1.0);
  EXPECT_EQ(c.real("particles.density"), 945.0);
}

TEST(CaseErrors, MissingRequiredKey) {
  expect_error(replace_line(6, ""), 3, {"missing required key particles.density", "kg/m^3", "> 0"});
  expect_error(replace_line(2, ""), 1, {"missing required key run.duration"});
  expect_error(replace_line(16, ""), 13, {"missing required key walls[0].normal"});
}

TEST(CaseErrors, DiameterMustBePositive) {
  expect_error(replace_line(5, "diameter = 0"), 5,
               {"particles.diameter = 0", "out of range", "> 0"});
  expect_error(replace_line(5, "diameter = -0.003"), 5, {"particles.diameter = -0.003", "> 0"});
}

TEST(CaseErrors, RestitutionMustBeInZeroOne) {
  expect_error(replace_line(12, "restitution = 0"), 12,
               {"contact.restitution = 0", "out of range (0, 1]"});
  expect_error(replace_line(12, "restitution = 0.0"), 12, {"contact.restitution", "(0, 1]"});
  expect_error(replace_line(12, "restitution = 1.0001"), 12,
               {"contact.restitution = 1.0001", "(0, 1]"});
  expect_error(replace_line(12, "restitution = -0.5"), 12,
               {"contact.restitution = -0.5", "(0, 1]"});
  TempDir tmp;
  EXPECT_NO_THROW(Case::load(tmp.write("one.toml", replace_line(12, "restitution = 1.0"))));
}

TEST(CaseErrors, FrictionMustNotBeNegative) {
  expect_error(insert_after(12, "friction = -0.1"), 13, {"contact.friction = -0.1", "[0, 10]"});
  expect_error(insert_after(16, "friction = -1"), 17, {"walls[0].friction = -1", "[0, 10]"});
}

TEST(CaseErrors, TimeStepMustNotBeNegative) {
  expect_error(insert_after(2, "dt = -1e-6"), 3, {"run.dt = -1e-06", ">= 0"});
  expect_error(insert_after(2, "dt_fraction = 0"), 3, {"run.dt_fraction = 0", "(0, 0.5]"});
}

TEST(CaseErrors, DurationAndDensityMustBePositive) {
  expect_error(replace_line(2, "duration = 0"), 2, {"run.duration = 0", "> 0"});
  expect_error(replace_line(6, "density = 0"), 6, {"particles.density = 0", "> 0"});
  expect_error(replace_line(6, "density = -945"), 6, {"particles.density = -945", "> 0"});
}

TEST(CaseErrors, NonFiniteNumbers) {
  expect_error(replace_line(8, "lo = [0, nan, 0]"), 8, {"insert.lo[1]", "finite"});
}

TEST(CaseErrors, UnknownStringValueSuggests) {
  expect_error(insert_after(10, "law = \"walton-braun\""), 11,
               {"contact.law = \"walton-braun\"", "\"walton_braun\", \"linear\"",
                "did you mean \"walton_braun\"?"});
}

TEST(CaseErrors, KeyGivenWhereItDoesNotApply) {
  expect_error(insert_after(16, "radius = 0.1"), 17,
               {"walls[0].radius",
                "applies only when walls[0].type is \"cylinder_inside\" or \"cylinder_outside\"",
                "\"plane\""});
  expect_error(insert_after(9, "center = [0, 0, 0]"), 10,
               {"insert.center", "insert.shape is \"cylinder\""});
}

TEST(CaseErrors, ConditionalRequiredKeys) {
  // A cylinder wall needs axis and radius; a cylindrical insertion region needs centre, radius,
  // height.
  expect_error(replace_line(14, "type = \"cylinder_inside\""), 13,
               {"walls[0].normal", "missing required key walls[0].axis",
                "missing required key walls[0].radius"});
  expect_error(insert_after(7, "shape = \"cylinder\""), 7,
               {"insert.lo", "insert.hi", "missing required key insert.radius"});
}

TEST(CaseErrors, CrossKeyChecks) {
  expect_error(replace_line(16, "normal = [0, 0, 0]"), 16, {"walls[0].normal", "non-zero"});
  expect_error(replace_line(9, "hi = [0.1, -0.1, 0.1]"), 9, {"insert.hi", "insert.lo"});
}

TEST(CaseErrors, SectionOfTheWrongShape) {
  auto lines = test::lines_of(test::base_case());
  lines.resize(12);  // no [[walls]] tables
  expect_error("walls = 3\n" + test::join(lines), 1, {"walls must be an array of tables"});
  expect_error("output = true\n" + test::join(lines), 1, {"output must be a table"});
}

TEST(CaseErrors, SyntaxErrorNamesThePosition) {
  expect_error(replace_line(4, "count = = 3"), 4, {"TOML syntax error"});
  expect_error(insert_after(2, "duration = 1"), 3, {"TOML syntax error"});  // a redefined key
}

TEST(CaseErrors, AllErrorsAreReportedTogether) {
  TempDir tmp;
  auto text = replace_line(5, "diameter = 0");
  text += "bogus = 1\n";
  const auto file = tmp.write("bad.toml", text);
  try {
    Case::load(file);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.errors().size(), 2u) << e.what();
    EXPECT_NE(e.errors()[0].find(":5:"), std::string::npos);
    EXPECT_NE(e.errors()[1].find("walls[0].bogus"), std::string::npos);  // after [[walls]], line 17
  }
}

TEST(CaseErrors, MissingFile) {
  TempDir tmp;
  EXPECT_THROW(Case::load(tmp.path() / "nope.toml"), InputError);
}

TEST(CaseErrors, BadOverrides) {
  TempDir tmp;
  const std::string file = (tmp.path() / "bad.toml").string();
  const std::string text = test::base_case();
  auto check = [&](const std::vector<std::string>& sets,
                   const std::vector<std::string>& fragments) {
    const std::string msg = error_of(tmp, text, sets);
    EXPECT_NE(msg.find(file + ": --set " + sets.front()), std::string::npos) << msg;
    for (const auto& f : fragments)
      EXPECT_NE(msg.find(f), std::string::npos) << "expected '" << f << "' in\n" << msg;
  };
  check({"contact.restitution=1.5"}, {"contact.restitution = 1.5", "(0, 1]"});
  check({"contact.restitutoin=0.5"},
        {"unknown key contact.restitutoin", "did you mean contact.restitution?"});
  check({"cooling.rate=1"}, {"unknown section [cooling]"});
  check({"particles.count=ten"}, {"particles.count", "integer"});
  check({"particles.count=2.5"}, {"particles.count", "wrong type"});
  check({"walls[3].friction=0.1"}, {"walls[3]", "1 [[walls]] table"});
  check({"walls.friction=0.1"}, {"walls[0].friction"});
  check({"walls[0].radius=0.1"}, {"walls[0].radius", "applies only when"});
  check({"run.duration"}, {"section.key=value"});
}

TEST(CaseErrors, ClumpsFillAChannelOnTheLatticeOnly) {
  // The full channel of the seed's screw with clump pellets: the lattice fill places them; the
  // random fill places spheres, so that case is refused naming pellet.shape's line.
  const std::string seed = test::slurp(FZ_SOURCE_DIR "/cases/seed/periodic-section.toml");
  const std::string clump = "[pellet]\nshape = \"clump\"\npreset = \"lentil\"\n" + seed;
  TempDir tmp;
  EXPECT_NO_THROW((void)Case::load(tmp.write("ok.toml", clump)));
  std::string random = clump;
  auto swap = [&](const std::string& from, const std::string& to) {
    ASSERT_NE(random.find(from), std::string::npos) << from;
    random.replace(random.find(from), from.size(), to);
  };
  swap("method = \"lattice\"\ndegree_of_fill = 1.0\nsettle_time = 0.05", "method = \"random\"");
  swap("[particles]\n", "[particles]\ncount = 100\n");
  expect_error(random, 2, {"pellet.shape", "fill.method = \"lattice\" only"});
}

}  // namespace
}  // namespace fz::coupling
