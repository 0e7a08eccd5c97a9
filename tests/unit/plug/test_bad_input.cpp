// Bad inputs and the edges of the theory: each is refused with an InputError whose message names
// the input (or the condition) and the limit; no NaN ever reaches a result.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "plug/errors.hpp"
#include "seed_input.hpp"

namespace fz::plug {
namespace {

void expect_input_error(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "expected InputError mentioning '" << needle << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

double G0() { return open_discharge(test::seed_input()).mass_flow; }

TEST(BadInput, ZeroSpeed) {
  PlugInput in = test::seed_input();
  in.screw_speed = 0.0;
  expect_input_error([&] { open_discharge(in); }, "screw_speed");
}

TEST(BadInput, ZeroBarrelFriction) {
  PlugInput in = test::seed_input();
  in.barrel_friction = FrictionLaw::constant(0.0, "barrel_friction");
  expect_input_error([&] { open_discharge(in); }, "barrel_friction");
}

TEST(BadInput, NegativeScrewFriction) {
  PlugInput in = test::seed_input();
  in.screw_friction = FrictionLaw::constant(-0.1, "screw_friction");
  expect_input_error([&] { open_discharge(in); }, "screw_friction");
}

TEST(BadInput, FlightsLock) {
  PlugInput in = test::seed_input();
  in.screw_friction = FrictionLaw::constant(3.0, "screw_friction");
  expect_input_error([&] { open_discharge(in); }, "cot(thetabar)");
}

TEST(BadInput, Geometry) {
  PlugInput in = test::seed_input();
  in.geometry.depth = Table1D::constant(0.03, "channel_depth");
  expect_input_error([&] { open_discharge(in); }, "channel_depth");
  in = test::seed_input();
  in.geometry.depth = Table1D::constant(-0.01, "channel_depth");
  expect_input_error([&] { open_discharge(in); }, "channel_depth");
  in = test::seed_input();
  in.geometry.flight_width = 0.05;
  expect_input_error([&] { open_discharge(in); }, "flight_width");
  in = test::seed_input();
  in.geometry.barrel_diameter = -1.0;
  expect_input_error([&] { open_discharge(in); }, "barrel_diameter");
  in = test::seed_input();
  in.geometry.lead = 0.0;
  expect_input_error([&] { open_discharge(in); }, "lead");
  expect_input_error([] { Table1D({0.0, 0.0}, {1.0, 2.0}, "channel_depth"); }, "channel_depth");
}

TEST(BadInput, PressureIn) {
  PlugInput in = test::seed_input();
  in.pressure_in = 0.0;
  expect_input_error([&] { open_discharge(in); }, "pressure_in");
}

TEST(BadInput, MassFlow) {
  const PlugInput in = test::seed_input();
  expect_input_error([&] { solve_given_mass_flow(in, 0.0); }, "mass_flow");
  expect_input_error([&] { solve_given_mass_flow(in, -1.0); }, "mass_flow");
  // Above N L area rho_b: no conveying angle in (0, 90 deg).
  expect_input_error([&] { solve_given_mass_flow(in, 10.0 * G0()); }, "positive-displacement");
}

TEST(BadInput, ScrewFrictionAboveBarrelWithPressureRise) {
  PlugInput in = test::seed_input();
  in.screw_friction = FrictionLaw::constant(0.42, "screw_friction");
  expect_input_error([&] { solve_given_end_pressure(in, 2.0 * in.pressure_in); }, "barrel_friction");
}

TEST(BadInput, PressureOverflow) {
  PlugInput in = test::seed_input();
  in.geometry.length = 5.0;
  expect_input_error([&] { solve_given_mass_flow(in, 0.1 * G0()); }, "max_pressure");
}

TEST(BadInput, EndPressureOutOfReach) {
  const PlugInput in = test::seed_input();
  expect_input_error([&] { solve_given_end_pressure(in, 1e8); }, "pressure_out");
  expect_input_error([&] { solve_given_end_pressure(in, 1e-20); }, "pressure_out");
  expect_input_error([&] { solve_given_end_pressure(in, 2e9); }, "pressure_out");
}

TEST(BadInput, TolerancesAndRatios) {
  PlugInput in = test::seed_input();
  in.ode.rel_tol = 0.0;
  expect_input_error([&] { open_discharge(in); }, "solver.rel_tol");
  in = test::seed_input();
  in.model = PlugModel::tadmor_klein;
  in.stress_ratios.barrel = 0.0;
  expect_input_error([&] { open_discharge(in); }, "stress_ratio_barrel");
}

TEST(BadInput, DensityLaws) {
  expect_input_error([] { BulkDensityLaw::constant(0.0); }, "bulk_density");
  expect_input_error([] { BulkDensityLaw::exponential(600.0, 500.0, 1e4); }, "rho_inf");
  expect_input_error([] { BulkDensityLaw::table(Table1D({0.0, 1.0}, {600.0, 500.0}, "bulk_density")); },
                     "non-decreasing");
}

}  // namespace
}  // namespace fz::plug
