// Bit-for-bit comparison of two systems' states (ids, positions, velocities, spins, time and
// steps): what a restart or a switched-off model must reproduce exactly.
#pragma once
#include <gtest/gtest.h>

#include "dem/engine/system.hpp"
#include "dem/engine/system_state.hpp"

namespace fz::test {

inline void expect_same_state(const dem::System& a, const dem::System& b) {
  const auto& p = a.particles();
  const auto& q = b.particles();
  ASSERT_EQ(p.size(), q.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    ASSERT_EQ(p.id[k], q.id[k]);
    ASSERT_EQ(p.x[k], q.x[k]) << "particle " << p.id[k];
    ASSERT_EQ(p.v[k], q.v[k]);
    ASSERT_EQ(p.w[k], q.w[k]);
  }
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.steps(), b.steps());
}

// The same for two saved states (checkpoints).
inline void expect_same_state(const dem::SystemState& a, const dem::SystemState& b) {
  ASSERT_EQ(a.id, b.id);
  ASSERT_EQ(a.x, b.x);
  ASSERT_EQ(a.v, b.v);
  ASSERT_EQ(a.w, b.w);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.steps, b.steps);
}

}  // namespace fz::test
