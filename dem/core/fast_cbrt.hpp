// Cube root for the Walton–Braun stiffness degradation (gamma = 1/3), cheaper than libm's cbrt:
// an exponent-division first guess (within a few percent), then two Halley steps, each of which
// cubes the relative error (y <- y (y^3 + 2x) / (2 y^3 + x)). Accurate to 1e-14 relative for x in
// [1e-200, 1e200] (outside it y^3 could leave the double range: libm takes over); 0 for x <= 0.
#pragma once
#include <bit>
#include <cmath>
#include <cstdint>

namespace fz::dem {

inline double fast_cbrt(double x) {
  if (!(x > 0)) return 0.0;
  if (x < 1e-200 || x > 1e200) return std::cbrt(x);
  // Dividing the biased exponent (and mantissa bits) by 3 approximates x^(1/3) (Kahan's trick).
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  double y = std::bit_cast<double>(bits / 3 + 0x2A9F7893782DA1CEull);
  for (int k = 0; k < 2; ++k) {
    const double y3 = y * y * y;
    y = y * (y3 + 2 * x) / (2 * y3 + x);
  }
  return y;
}

}  // namespace fz::dem
