// Unit tests of the plug kinematics and of the conveying angle: the eliminated closed form
// cos(theta) = K sin(theta) + M against a direct numerical solve of the axial-force and torque
// balances (1.4)/(1.5) for (theta, F*), the seed's open-discharge figures, and the kinematic limits.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "plug/conveying_angle.hpp"
#include "plug/darnell_mol.hpp"
#include "plug/errors.hpp"
#include "seed_input.hpp"

namespace fz::plug {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

struct BalanceCase {
  CrossSection c;
  double f_b, f_s;
  StressRatios k;
  double P, dP_dzbar;
};

int balance_f(const gsl_vector* x, void* params, gsl_vector* f) {
  const auto* bc = static_cast<const BalanceCase*>(params);
  const double scale = bc->P * bc->c.barrel_diameter;
  const ElementResidual r = element_balance(bc->c, bc->f_b, bc->f_s, bc->k, gsl_vector_get(x, 0),
                                            gsl_vector_get(x, 1) * scale, bc->P, bc->dP_dzbar);
  gsl_vector_set(f, 0, r.axial_force / scale);
  gsl_vector_set(f, 1, r.torque / (scale * bc->c.barrel_diameter));
  return GSL_SUCCESS;
}

// Solve (1.4) and (1.5) together for theta and F* (Powell hybrid), independent of the elimination.
double direct_balance_angle(const BalanceCase& bc) {
  gsl_set_error_handler_off();
  gsl_multiroot_function F{&balance_f, 2, const_cast<BalanceCase*>(&bc)};
  gsl_vector* x = gsl_vector_alloc(2);
  gsl_vector_set(x, 0, 20.0 * deg);
  gsl_vector_set(x, 1, 0.1);
  gsl_multiroot_fsolver* s = gsl_multiroot_fsolver_alloc(gsl_multiroot_fsolver_hybrids, 2);
  gsl_multiroot_fsolver_set(s, &F, x);
  int status = GSL_CONTINUE;
  for (int i = 0; i < 500 && status == GSL_CONTINUE; ++i) {
    if (gsl_multiroot_fsolver_iterate(s) != GSL_SUCCESS) break;
    status = gsl_multiroot_test_residual(s->f, 1e-15);
  }
  const double theta = gsl_vector_get(s->x, 0);
  gsl_multiroot_fsolver_free(s);
  gsl_vector_free(x);
  EXPECT_EQ(status, GSL_SUCCESS);
  return theta;
}

CrossSection seed_section() {
  return cross_section(0.0508, 0.01016, 0.0508, 0.00508, 1, FlowArea::annulus);
}

TEST(ConveyingAngle, SeedGeometryMatchesNotes) {
  const CrossSection c = seed_section();
  EXPECT_NEAR(c.helix_barrel / deg, 17.657, 1e-3);   // computed from Table 2
  EXPECT_NEAR(c.helix_mean / deg, 21.697, 1e-3);
  EXPECT_NEAR(c.helix_root / deg, 27.947, 1e-3);
  EXPECT_NEAR(c.width_barrel, 43.327e-3, 1e-6);
  EXPECT_NEAR(c.width_root, 39.796e-3, 1e-6);
  const BalanceCoefficients k = darnell_mol_coefficients(c, 0.28, 0.25);
  EXPECT_NEAR(k.K, 0.57556, 1e-5);
  EXPECT_NEAR(k.M0, 0.75297, 1e-5);
  EXPECT_NEAR(k.B, 2.767e-2, 1e-5);
  EXPECT_NEAR(open_discharge_angle(k, 0.28) / deg, 19.339, 1e-3);
}

TEST(ConveyingAngle, ClosedFormEqualsDirectForceAndTorqueBalance) {
  const CrossSection c = seed_section();
  const StressRatios iso{};
  const StressRatios aniso{0.874, 1.0, 1.0};
  const StressRatios aniso2{0.4, 0.6, 0.5};
  const double gradients[] = {0.0, 1.0, 2.0, 5.0, -3.0};  // (1/P) dP/dzbar [1/m]
  int checked = 0;
  for (const StressRatios& k : {iso, aniso, aniso2}) {
    for (double a : gradients) {
      for (double fs : {0.1, 0.25}) {
        const double fb = 0.28, P = 1.0e5;
        const BalanceCoefficients bc = balance_coefficients(c, fb, fs, k);
        const double M = bc.M0 + bc.B * a;  // docs/plug-model.md eq (1.6)
        if (!(M < 1.0 && M > -bc.K)) continue;  // no physical root: covered by NoRoot test
        ++checked;
        const double closed = conveying_angle_closed_form(bc.K, M);
        const double root = solve_conveying_angle(bc.K, M);
        const double direct = direct_balance_angle({c, fb, fs, k, P, a * P});
        EXPECT_NEAR(closed, direct, 1e-10 * direct) << "K_b " << k.barrel << " a " << a;
        EXPECT_NEAR(root, direct, 1e-10 * direct);
      }
    }
  }
  EXPECT_GE(checked, 20);
}

TEST(ConveyingAngle, NotesAnisotropicExampleLowersOutput) {
  // Schneider's ratios (docs/plug-model.md §3): K_f = K_s = 1, K_b = 0.874 lowers the seed output
  // to 0.928 kg/h/rpm at rho_b = 593 (annulus area).
  PlugInput in = test::seed_input(593.0);
  in.model = PlugModel::tadmor_klein;
  in.stress_ratios = {0.874, 1.0, 1.0};
  EXPECT_NEAR(open_discharge(in).specific_output, 0.928, 1e-3);
  in.stress_ratios = {0.4, 0.4, 0.4};  // one common ratio: M0, hence theta0, unchanged
  EXPECT_NEAR(open_discharge(in).conveying_angle, open_discharge(test::seed_input(593.0)).conveying_angle, 1e-12);
}

TEST(ConveyingAngle, KinematicLimits) {
  const CrossSection c = seed_section();
  const double tb = c.helix_barrel;
  EXPECT_EQ(displacement_fraction(0.0, tb), 0.0);  // theta -> 0: no flow
  EXPECT_LT(displacement_fraction(1e-9, tb), 1e-9);
  // theta -> 90 deg: V_axial = V_b tan(theta_b) = N L (positive displacement)
  const double N = 2.0, V_b = std::numbers::pi * N * c.barrel_diameter;
  EXPECT_NEAR(V_b * displacement_fraction(0.5 * std::numbers::pi, tb), N * c.lead, 1e-14);
  for (double th : {1.0, 10.0, 45.0, 89.0}) {
    EXPECT_NEAR(angle_from_fraction(displacement_fraction(th * deg, tb), tb), th * deg, 1e-13);
  }
  // Plug velocity triangle: V_pl sin(theta_b) = V_axial
  const double th = 19.0 * deg;
  EXPECT_NEAR(downchannel_velocity_at_barrel(th, tb, V_b) * std::sin(tb),
              V_b * displacement_fraction(th, tb), 1e-14);
}

TEST(ConveyingAngle, NoRootGivesMessageWithLimit) {
  try {
    solve_conveying_angle(0.5, 1.2);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("M < 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(solve_conveying_angle(0.5, -0.6), InputError);
}

}  // namespace
}  // namespace fz::plug
