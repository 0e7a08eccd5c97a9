// Unit tests of the CVODE pressure profile: constant coefficients against the closed-form
// exponential (docs/plug-model.md eq (1.7)) over several decades, open discharge, scaling of the
// output with speed and density, the signs of the friction sensitivities, and the end-pressure mode.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "plug/conveying_angle.hpp"
#include "plug/darnell_mol.hpp"
#include "seed_input.hpp"

namespace fz::plug {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

double mass_flow_for_angle(const PlugInput& in, double theta) {
  const CrossSection c = in.geometry.at(0.0);
  return in.bulk_density.at(in.pressure_in) * std::numbers::pi * in.screw_speed *
         c.barrel_diameter * displacement_fraction(theta, c.helix_barrel) * c.flow_area;
}

TEST(PressureProfile, ConstantCoefficientsMatchClosedFormExponential) {
  PlugInput in = test::seed_input();
  in.geometry.length = 1.1;
  in.max_pressure = 1e13;
  in.profile_points = 101;
  in.ode.rel_tol = 1e-12;
  in.ode.abs_tol = 1e-12;
  const double theta = 10.0 * deg;
  const PlugSolution sol = solve_given_mass_flow(in, mass_flow_for_angle(in, theta));
  const CrossSection c = in.geometry.at(0.0);
  const BalanceCoefficients k = darnell_mol_coefficients(c, 0.28, 0.25);
  const double a = pressure_log_gradient(theta, k) / std::sin(c.helix_mean);  // d lnP / dl
  EXPECT_NEAR(sol.conveying_angle_in, theta, 1e-12);
  ASSERT_EQ(sol.profile.size(), 101u);
  EXPECT_GT(sol.pressure_out / sol.pressure_in, 1e6);  // six decades
  for (const ProfilePoint& p : sol.profile) {
    const double exact = in.pressure_in * std::exp(a * p.position);  // docs/plug-model.md eq (1.7)
    EXPECT_NEAR(p.pressure / exact, 1.0, 1e-8) << "l = " << p.position;
  }
  // Screw torque: p/2 [f_b W_b cos(theta) D_b / sin(theta_b) - H Wbar A cos(thetabar) Dbar / sin(thetabar)] * int P dl
  const double c1 = 0.5 * (0.28 * c.width_barrel * std::cos(theta) * c.barrel_diameter / std::sin(c.helix_barrel) -
                           c.depth * c.width_mean * pressure_log_gradient(theta, k) *
                               std::cos(c.helix_mean) * c.mean_diameter / std::sin(c.helix_mean));
  const double torque = c1 * in.pressure_in * std::expm1(a * in.geometry.length) / a;
  EXPECT_NEAR(sol.screw_torque / torque, 1.0, 1e-8);
}

TEST(PressureProfile, OpenDischargeHasNoPressureGradient) {
  const PlugInput in = test::seed_input();
  const OpenDischarge od = open_discharge(in);
  const PlugSolution sol = solve_given_mass_flow(in, od.mass_flow);
  for (const ProfilePoint& p : sol.profile) {
    EXPECT_NEAR(p.log_pressure_gradient, 0.0, 1e-9);
    EXPECT_NEAR(p.pressure / in.pressure_in, 1.0, 1e-9);
  }
  EXPECT_NEAR(sol.conveying_angle_in, od.conveying_angle, 1e-9);
}

TEST(PressureProfile, SpecificOutputScalesLinearlyWithSpeedAndDensity) {
  const OpenDischarge base = open_discharge(test::seed_input(500.0, 100.0));
  const OpenDischarge fast = open_discharge(test::seed_input(500.0, 250.0));
  const OpenDischarge dense = open_discharge(test::seed_input(650.0, 100.0));
  EXPECT_NEAR(fast.mass_flow / base.mass_flow, 2.5, 1e-12);
  EXPECT_NEAR(fast.specific_output / base.specific_output, 1.0, 1e-12);
  EXPECT_NEAR(dense.mass_flow / base.mass_flow, 650.0 / 500.0, 1e-12);
  // At a fixed conveying angle below theta0 the pressure gain does not depend on N (given-G mode).
  PlugInput a = test::seed_input(500.0, 100.0), b = test::seed_input(500.0, 250.0);
  const double ra = solve_given_mass_flow(a, 0.7 * base.mass_flow).pressure_out;
  const double rb = solve_given_mass_flow(b, 0.7 * fast.mass_flow).pressure_out;
  EXPECT_NEAR(ra / rb, 1.0, 1e-8);
}

TEST(PressureProfile, FrictionSensitivitiesHaveDocumentedSigns) {
  // docs/plug-model.md: output and pressure gain rise with f_b and fall with f_s.
  auto with = [](double fb, double fs) {
    PlugInput in = test::seed_input();
    in.barrel_friction = FrictionLaw::constant(fb, "barrel_friction");
    in.screw_friction = FrictionLaw::constant(fs, "screw_friction");
    return in;
  };
  const PlugInput base = with(0.28, 0.25);
  const double G0 = open_discharge(base).mass_flow;
  EXPECT_GT(open_discharge(with(0.30, 0.25)).mass_flow, G0);
  EXPECT_LT(open_discharge(with(0.28, 0.27)).mass_flow, G0);
  const double G = 0.8 * G0;
  const double P = solve_given_mass_flow(base, G).pressure_out;
  EXPECT_GT(solve_given_mass_flow(with(0.30, 0.25), G).pressure_out, P);
  EXPECT_LT(solve_given_mass_flow(with(0.28, 0.27), G).pressure_out, P);
}

TEST(PressureProfile, EndPressureModeRecoversMassFlow) {
  const PlugInput in = test::seed_input();
  const double G = 0.8 * open_discharge(in).mass_flow;
  const PlugSolution forward = solve_given_mass_flow(in, G);
  ASSERT_GT(forward.pressure_out, 2.0 * in.pressure_in);
  const PlugSolution back = solve_given_end_pressure(in, forward.pressure_out);
  EXPECT_NEAR(back.mass_flow / G, 1.0, 1e-9);
  EXPECT_NEAR(back.pressure_out / forward.pressure_out, 1.0, 1e-9);
}

TEST(PressureProfile, EndPressureModeWithCompactionAndTaper) {
  PlugInput in = test::seed_input();
  in.model = PlugModel::tadmor_klein;
  in.stress_ratios = {0.5, 0.6, 0.7};
  in.geometry.depth = Table1D({0.0, in.geometry.length}, {0.01016, 0.0095}, "channel_depth");
  in.bulk_density = BulkDensityLaw::exponential(520.0, 700.0, 2.0e4);
  in.ode.method = CvodeOptions::Method::bdf;
  const double G = 0.3 * open_discharge(in).mass_flow;
  const PlugSolution forward = solve_given_mass_flow(in, G);
  EXPECT_GT(forward.profile.back().bulk_density, forward.profile.front().bulk_density);
  const PlugSolution back = solve_given_end_pressure(in, forward.pressure_out);
  EXPECT_NEAR(back.mass_flow / G, 1.0, 1e-8);
}

TEST(PressureProfile, TabulatedConstantsEqualConstants) {
  PlugInput a = test::seed_input();
  PlugInput b = a;
  b.geometry.depth = Table1D({0.0, 0.1, 0.3}, {0.01016, 0.01016, 0.01016}, "channel_depth");
  b.barrel_friction = FrictionLaw::of_temperature(Table1D({300.0, 400.0}, {0.28, 0.28}, "barrel_friction"),
                                                  Table1D({0.0, 1.0}, {300.0, 380.0}, "barrel_temperature"));
  b.bulk_density = BulkDensityLaw::table(Table1D({0.0, 1e6}, {524.475, 524.475}, "bulk_density"));
  const double G = 0.7 * open_discharge(a).mass_flow;
  EXPECT_NEAR(solve_given_mass_flow(a, G).pressure_out / solve_given_mass_flow(b, G).pressure_out,
              1.0, 1e-9);
}

TEST(PressureProfile, ThroughputAboveOpenDischargeGivesFallingPressureAndWarning) {
  const PlugInput in = test::seed_input();
  const double G = 1.1 * open_discharge(in).mass_flow;
  const PlugSolution sol = solve_given_mass_flow(in, G);
  EXPECT_LT(sol.pressure_out, sol.pressure_in);
  EXPECT_FALSE(sol.warnings.empty());
}

}  // namespace
}  // namespace fz::plug
