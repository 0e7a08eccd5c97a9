// A run saved mid-way and restored into a fresh system continues bit for bit as the run that
// never stopped: particles, contact histories (pairs and walls), time, and the rebuild schedule.
#include <gtest/gtest.h>

#include <omp.h>

#include "collision_helpers.hpp"
#include "tests/physics/same_state.hpp"
#include "dem/core/random.hpp"

namespace fz::test {
namespace {

dem::System lattice_bed(const dem::ContactLaw& law) {
  dem::SystemSettings s;
  s.mu = 0.29;
  s.dt = 1e-5;
  s.skin = 0.3 * 2 * kRadius;
  dem::System sys(law, s);
  const Real half = 12e-3;
  sys.add_wall({"floor", dem::Plane{Vec3::Zero(), Vec3::UnitZ()}, 0.28, {}, {}, {}});
  sys.add_wall({"side", dem::CylinderInside{Vec3::Zero(), Vec3::UnitZ(), half + 3e-3}, 0.28,
                {}, {}, {}});
  dem::Random rng(3);
  const Real a = 0.999 * 2 * kRadius;
  for (int k = 0; k < 12; ++k)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i) {
        const Vec3 x(-half + i * a, -half + j * a, kRadius + k * a);
        const Vec3 v(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), 0.0);
        sys.add_particle(x, v, kRadius, kDensity);
      }
  return sys;
}


class Resume : public ::testing::TestWithParam<const char*> {};

TEST_P(Resume, RestoredRunEqualsUninterruptedRun) {
  omp_set_num_threads(1);
  const auto law = std::string(GetParam()) == "linear" ? linear_law(0.5) : wb_law(0.5);
  auto whole = lattice_bed(law);
  auto first = lattice_bed(law);
  first.run(1500);
  const dem::SystemState saved = first.save_state();
  ASSERT_GT(saved.contacts.pair_a.size(), 500u);
  ASSERT_GT(saved.contacts.wall_index.size(), 50u);

  auto resumed = lattice_bed(law);  // a fresh system with the same walls and law
  resumed.restore_state(saved);
  whole.run(1500);
  expect_same_state(whole, resumed);
  whole.run(2500);
  resumed.run(2500);
  expect_same_state(whole, resumed);
}

INSTANTIATE_TEST_SUITE_P(Laws, Resume, ::testing::Values("walton_braun", "linear"));

TEST(Resume, RefusesAStateOfAnotherLaw) {
  auto wb = lattice_bed(wb_law(0.5));
  wb.run(10);
  auto lin = lattice_bed(linear_law(0.5));
  EXPECT_THROW(lin.restore_state(wb.save_state()), std::invalid_argument);
}

}  // namespace
}  // namespace fz::test
