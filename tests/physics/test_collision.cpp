// Normal collisions: the measured coefficient of restitution against Walton–Braun's analytic
// e = sqrt(k1/k2) (seed eq 2), for pairs and walls over two decades of impact speed, and energy
// conservation of the elastic case with its second-order convergence in dt.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "collision_helpers.hpp"

namespace fz::test {
namespace {

// Head-on collision of two spheres at relative speed v; returns the post/pre speed ratio.
Real pair_restitution(const dem::ContactLaw& law, Real v, Real dt_fraction) {
  const Real m = sphere_mass();
  auto sys = make_system(law, 0.5 * m, dt_fraction);
  const Real gap = 0.2 * kRadius;
  sys.add_particle(Vec3(-kRadius - gap, 0, 0), Vec3(0.5 * v, 0, 0), kRadius, kDensity);
  sys.add_particle(Vec3(kRadius + gap, 0, 0), Vec3(-0.5 * v, 0, 0), kRadius, kDensity);
  // Run until well after separation: approach + contact time.
  const Real t_end = 2 * gap / v + 20 * dem::stiff_contact_time(law, 0.5 * m) +
                     4 * M_PI * std::sqrt(0.5 * m / kStiffness);
  while (sys.time() < t_end) sys.step();
  const auto& p = sys.particles();
  const Real v_after = (p.v[1] - p.v[0]).dot(Vec3::UnitX());
  return v_after / v;
}

Real wall_restitution(const dem::ContactLaw& law, Real v, Real dt_fraction) {
  const Real m = sphere_mass();
  auto sys = make_system(law, m, dt_fraction);
  sys.add_wall({"floor", dem::Plane{Vec3::Zero(), Vec3::UnitZ()}, 0.0, {}, {}, {}});
  const Real gap = 0.2 * kRadius;
  sys.add_particle(Vec3(0, 0, kRadius + gap), Vec3(0, 0, -v), kRadius, kDensity);
  const Real t_end = gap / v + 20 * dem::stiff_contact_time(law, m) +
                     4 * M_PI * std::sqrt(m / kStiffness);
  while (sys.time() < t_end) sys.step();
  return sys.particles().v[0].z() / v;
}

class Restitution : public ::testing::TestWithParam<std::tuple<Real, Real>> {};

TEST_P(Restitution, PairMatchesSqrtK1OverK2) {
  const auto [e, v] = GetParam();
  const Real measured = pair_restitution(wb_law(e), v, 1.0 / 50);
  EXPECT_NEAR(measured, e, 0.01 * e) << "e=" << e << " v=" << v;
}

TEST_P(Restitution, WallMatchesSqrtK1OverK2) {
  const auto [e, v] = GetParam();
  const Real measured = wall_restitution(wb_law(e), v, 1.0 / 50);
  EXPECT_NEAR(measured, e, 0.01 * e) << "e=" << e << " v=" << v;
}

TEST_P(Restitution, LinearDashpotMatchesInputWithoutForceLimit) {
  const auto [e, v] = GetParam();
  auto law = linear_law(e);
  std::get<dem::LinearSpringDashpot>(law).p.no_attraction = false;
  // The dashpot sees the half-step velocity: a first-order error in the damping, largest for
  // strong damping, so e = 0.1 needs a finer step for the same 1 %.
  const Real frac = e < 0.2 ? 1.0 / 1000 : 1.0 / 50;
  EXPECT_NEAR(pair_restitution(law, v, frac), e, 0.01 * e);
  EXPECT_NEAR(wall_restitution(law, v, frac), e, 0.01 * e);
}

// With the LIGGGHTS-style limit (no attractive dashpot force) the contact ends when the total
// normal force k d + c d' reaches zero, before the overlap d does, while the dashpot would still
// be dissipating: e is higher than the input. For the linear oscillator d = (v/w_d) e^{-s t}
// sin(w_d t) (s = zeta w0, w_d = w0 sqrt(1 - zeta^2)) the force is -m d'', zero at
// w_d t* = pi - 2 asin(zeta), where the separation speed is v e^{-s t*} (derived here):
// e_cut = e exp(2 zeta asin(zeta) / sqrt(1 - zeta^2)), with zeta = -ln e / sqrt(pi^2 + ln^2 e).
Real restitution_with_force_limit(Real e) {
  if (e >= 1) return 1;
  const Real ln_e = std::log(e);
  const Real zeta = -ln_e / std::sqrt(M_PI * M_PI + ln_e * ln_e);
  return e * std::exp(2 * zeta * std::asin(zeta) / std::sqrt(1 - zeta * zeta));
}

TEST_P(Restitution, LinearDashpotForceLimitRaisesRestitutionToTheCutOffValue) {
  const auto [e, v] = GetParam();
  const Real cut = restitution_with_force_limit(e);
  // The dashpot's half-step velocity costs first order in dt (as without the limit), and the
  // step that ends the contact (the force turning negative) is resolved to a step: 1/1000 of the
  // contact time for all e.
  const Real measured = pair_restitution(linear_law(e), v, 1.0 / 1000);
  EXPECT_NEAR(measured, cut, 0.01 * cut) << "input e = " << e;
  EXPECT_GE(measured, e * 0.999);
}

INSTANTIATE_TEST_SUITE_P(SpeedsOverTwoDecades, Restitution,
                         ::testing::Combine(::testing::Values(0.1, 0.5, 0.9, 1.0),
                                            ::testing::Values(0.01, 0.1, 1.0)));

// Energy errors of an elastic (e = 1) head-on pair collision: the largest relative deviation of
// kinetic + elastic energy during the contact, and the relative change of kinetic energy after
// it. `phase` in [0, 1) shifts the moment of first contact within a step.
struct EnergyError {
  Real during = 0;
  Real after = 0;
};
EnergyError elastic_energy_error(Real dt_fraction, Real phase) {
  const Real v = 0.3;
  const auto law = wb_law(1.0);
  const Real m = sphere_mass();
  auto sys = make_system(law, 0.5 * m, dt_fraction);
  const Real gap = 0.05 * kRadius + 0.5 * phase * v * sys.settings().dt;
  sys.add_particle(Vec3(-kRadius - gap, 0, 0), Vec3(0.5 * v, 0, 0), kRadius, kDensity);
  sys.add_particle(Vec3(kRadius + gap, 0, 0), Vec3(-0.5 * v, 0, 0), kRadius, kDensity);
  const Real e0 = sys.particles().kinetic_energy();
  const Real t_end = 2 * gap / v + 3 * dem::stiff_contact_time(law, 0.5 * m);
  EnergyError err;
  while (sys.time() < t_end) {
    sys.step();
    const auto& p = sys.particles();
    const Real overlap = std::max(0.0, 2 * kRadius - (p.x[1] - p.x[0]).norm());
    const Real e = p.kinetic_energy() + 0.5 * kStiffness * overlap * overlap;
    err.during = std::max(err.during, std::abs(e - e0) / e0);
  }
  err.after = std::abs(sys.particles().kinetic_energy() - e0) / e0;
  return err;
}

// Mean and worst over first-contact phases sampled uniformly.
struct PhaseStats {
  Real mean_during = 0, mean_after = 0, worst_after = 0;
};
PhaseStats energy_errors(Real dt_fraction) {
  const int k = 16;
  PhaseStats s;
  for (int q = 0; q < k; ++q) {
    const auto e = elastic_energy_error(dt_fraction, (q + 0.5) / k);
    s.mean_during += e.during / k;
    s.mean_after += e.after / k;
    s.worst_after = std::max(s.worst_after, e.after);
  }
  return s;
}

TEST(ElasticCollision, EnergyConservedOverCollisionAtFiftiethOfContactTime) {
  const auto s = energy_errors(1.0 / 50);
  EXPECT_LT(s.worst_after, 1e-4);
  EXPECT_LT(s.mean_after, 1e-4);
  // In contact velocity Verlet conserves a shadow energy that differs from the true one by
  // (omega dt)^2 / 4 of the energy at most (harmonic oscillator).
  const Real omega_dt = M_PI / 50;
  EXPECT_LT(s.mean_during, 0.25 * omega_dt * omega_dt);
}

TEST(ElasticCollision, EnergyErrorFallsAsDtSquared) {
  const auto a = energy_errors(1.0 / 25), b = energy_errors(1.0 / 200);
  const Real order = std::log2(a.mean_during / b.mean_during) / 3;  // over a factor 8 in dt
  EXPECT_NEAR(order, 2.0, 0.2) << a.mean_during << " " << b.mean_during;
  // After the collision the phase errors of entry and exit largely cancel: at least second order.
  EXPECT_GT(std::log2(a.mean_after / b.mean_after) / 3, 1.8) << a.mean_after << " " << b.mean_after;
}

}  // namespace
}  // namespace fz::test
