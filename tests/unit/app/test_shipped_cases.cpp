// Every shipped case file validates against the schema (a case that rots when a key is renamed
// fails here, not in a user's hands), and its hash is stable across two loads.
#include <gtest/gtest.h>

#include <filesystem>

#include "app/config/case.hpp"

namespace fz::coupling {
namespace {
TEST(ShippedCases, AllValidate) {
  int n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(FZ_SOURCE_DIR "/cases")) {
    if (e.path().extension() != ".toml") continue;
    ++n;
    EXPECT_NO_THROW({
      const Case a = Case::load(e.path());
      EXPECT_EQ(a.hash(), Case::load(e.path()).hash());
    }) << e.path();
  }
  EXPECT_GE(n, 5);
}
}  // namespace
}  // namespace fz::coupling
