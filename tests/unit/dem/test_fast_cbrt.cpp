// fast_cbrt agrees with std::cbrt to 1e-14 relative over the range the stiffness degradation uses
// (a mobilised fraction in [0, 1]) and far beyond.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/core/fast_cbrt.hpp"
#include "dem/core/random.hpp"

namespace fz::dem {
namespace {
TEST(FastCbrt, MatchesLibmToFewUlp) {
  Random rng(5);
  double worst = 0;
  for (int k = 0; k < 200000; ++k) {
    const double x = std::pow(10.0, rng.uniform(-300, 300));
    const double ref = std::cbrt(x);
    worst = std::max(worst, std::abs(fast_cbrt(x) - ref) / ref);
  }
  for (int k = 0; k < 200000; ++k) {
    const double x = rng.uniform();
    if (x == 0) continue;
    const double ref = std::cbrt(x);
    worst = std::max(worst, std::abs(fast_cbrt(x) - ref) / ref);
  }
  EXPECT_LT(worst, 1e-14);
  EXPECT_EQ(fast_cbrt(0.0), 0.0);
  EXPECT_EQ(fast_cbrt(1.0), 1.0);
  EXPECT_EQ(fast_cbrt(-1.0), 0.0);
}
}  // namespace
}  // namespace fz::dem
