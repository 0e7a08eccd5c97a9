// The DEM -> plug hand-off and the feed-section iteration (coupling/handoff/plug_handoff.*,
// coupling/feed_section.*), on typed inputs: interface values round-trip unchanged (SI) through
// their JSON; the hand-off solves the plug section from the transition with the DEM's G, P1 and
// rho_b; the end-pressure feedback is the exact exponential of eq (1.7); a synthetic DEM (G
// falling linearly with back pressure) converges to the analytic fixed point and refuses cleanly
// past the iteration limit. The case side (reading these inputs from [coupling] and [plug*]):
// tests/unit/app/test_coupling_case.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/feed_section.hpp"
#include "coupling/handoff/plug_handoff.hpp"
#include "plug/errors.hpp"
#include "tests/darnell_mol_reference.hpp"
#include "tests/unit/plug/seed_input.hpp"

namespace fz::coupling {
namespace {

// The seed extruder's plug (Table 2, f_b = 0.28, f_s = 0.25) over the channel's own flow area
// (eq (1.2)), as the case of the coupled runs gives it: the tables constant, so a shift of the
// origin leaves it as it is.
fz::plug::PlugInput seed_plug() {
  auto in = fz::plug::test::seed_input();
  in.geometry.flow_area = fz::plug::FlowArea::channel;
  in.geometry.length = 0.508;
  return in;
}

TEST(Handoff, InterfaceValuesRoundTripUnchangedThroughTheirJson) {
  const InterfaceState s = interface_from_dem(0.0301234567891, 0.5876543, 945.0, 1234.56789e0,
                                              0.1651);
  EXPECT_DOUBLE_EQ(s.bulk_density, 0.5876543 * 945.0);
  const nlohmann::ordered_json j = to_json(s);
  const auto back = interface_from_json(nlohmann::ordered_json::parse(j.dump()));
  EXPECT_EQ(back.mass_flow, s.mass_flow);  // exact: SI in, SI out, no unit conversion
  EXPECT_EQ(back.bulk_density, s.bulk_density);
  EXPECT_EQ(back.stress, s.stress);
  EXPECT_EQ(back.position, s.position);
  EXPECT_TRUE(j.contains("mass_flow_kg_per_s") && j.contains("stress_Pa"));
  EXPECT_THROW(interface_from_json(nlohmann::ordered_json::object()), std::exception);
}

TEST(Handoff, SolvesTheSectionFromTheTransitionWithTheDemValues) {
  const InterfaceState s = interface_from_dem(0.0125, 0.555, 945.0, 800.0, 0.1524);  // 3 turns
  const HandoffResult h = solve_handoff(seed_plug(), s, 0.508);
  EXPECT_DOUBLE_EQ(h.input.geometry.length, 0.508 - 0.1524);
  EXPECT_EQ(h.solution.pressure_in, 800.0);
  EXPECT_EQ(h.solution.mass_flow, 0.0125);
  EXPECT_DOUBLE_EQ(h.solution.profile.front().bulk_density, 0.555 * 945.0);
  // The expected values from the textbook formulas (tests/darnell_mol_reference.hpp): the
  // channel's flow area (eq (1.2)), rho_b = 0.555 x 945.
  const fz::test::DarnellMolReference ref;
  ASSERT_DOUBLE_EQ(ref.rho, 0.555 * 945.0);
  // Open-discharge comparison: theta0 of eq (1.6) in eq (1.3), 0.9704 kg/h/rpm (docs/coupling.md §3).
  ASSERT_TRUE(h.open_discharge.has_value());
  const double g0 = ref.specific_output(ref.theta0(), ref.channel_area());
  EXPECT_NEAR(h.open_discharge->specific_output, g0, 1e-9 * g0);
  EXPECT_NEAR(g0, 0.9704, 5e-5);
  // 45 kg/h is below G0 = 97 kg/h: the pressure rises, exponentially (eq 1.7), at the gradient
  // of the angle that carries G.
  const double a = ref.dlnP_dl(ref.theta_for_mass_flow(0.0125, ref.channel_area()));
  const double g = h.solution.profile.front().log_pressure_gradient;
  EXPECT_NEAR(g, a, 1e-9 * a);
  const double P_end = 800.0 * std::exp(a * (0.508 - 0.1524));
  EXPECT_NEAR(h.pressure_out() / P_end, 1.0, 1e-7);
  EXPECT_NEAR(P_end, 4.68e5, 0.005e5);  // docs/coupling.md §3

  // Without the DEM's bulk density the input's law holds (524.475 kg/m^3 here).
  const auto hc = solve_handoff(seed_plug(), interface_from_dem(0.0125, 0.60, 945.0, 800.0, 0.1524),
                                0.508, false);
  EXPECT_DOUBLE_EQ(hc.solution.profile.front().bulk_density, 524.475);
  // A zero interface stress is no plug inlet pressure the model accepts.
  EXPECT_THROW(solve_handoff(seed_plug(), interface_from_dem(0.0125, 0.555, 945.0, 0.0, 0.1524),
                             0.508),
               fz::plug::InputError);
}

TEST(Handoff, EndPressureFeedbackIsTheExactExponential) {
  PlugSection section;
  section.base_input = [](double) { return seed_plug(); };
  section.section_end = 0.508;
  section.pressure_out = 1.0e5;
  const BoundaryPressure at_dem_end = boundary_pressure(section, 0.254);
  const InterfaceState s = interface_from_dem(0.0125, 0.555, 945.0, 800.0, 0.1524);
  const HandoffResult h = solve_handoff(seed_plug(), s, 0.508);
  const double P_b = at_dem_end(s, h);
  const fz::test::DarnellMolReference ref;  // channel area, rho_b = 0.555 x 945
  const double a = ref.dlnP_dl(ref.theta_for_mass_flow(0.0125, ref.channel_area()));
  const double expected = 1.0e5 * std::exp(-a * (0.508 - 0.254));
  EXPECT_NEAR(P_b / expected, 1.0, 1e-7);
  EXPECT_NEAR(expected, 1056.0, 0.5);  // docs/coupling.md §3
  std::printf("end-pressure feedback: P(0.254 m) = %.6g Pa for 1e5 Pa at 0.508 m, G = 45 kg/h\n",
              P_b);
}

// Synthetic DEM: G = G0 (1 - P / Pm), interface stress = P, a plug at 3 turns. Synthetic plug:
// P_plug = a - b G. Fixed point P* = (a - b G0) / (1 - b G0 / Pm).
constexpr double G0 = 0.03, Pm = 2.0e4, a = 1.2e4, b = 2.0e5;

RunDem synthetic_dem(int* calls) {
  return [calls](double P) {
    ++*calls;
    DemOutcome d;
    d.mass_flow = G0 * (1 - P / Pm);
    d.bulk_density = 560;
    d.interface_stress = std::max(P, 1.0);
    d.transition.found = true;
    d.transition.x = 0.1524;
    return d;
  };
}

PlugSide synthetic_plug(int* calls) {
  PlugSide p;
  p.hand_off = [calls](const InterfaceState& s) {
    ++*calls;
    HandoffResult h;
    h.interface = s;
    return h;
  };
  p.boundary_pressure = [](const InterfaceState& s, const HandoffResult&) {
    return a - b * s.mass_flow;
  };
  return p;
}

TEST(FeedSection, TwoWayConvergesToTheAnalyticFixedPoint) {
  int dem_calls = 0, plug_calls = 0;
  FeedSectionSettings s;
  s.mode = FeedSectionSettings::Mode::two_way;
  s.relaxation = 0.5;
  s.pressure_tolerance = 1e-4;
  s.mass_flow_tolerance = 1e-4;
  s.max_iterations = 60;
  const auto r = run_feed_section(synthetic_dem(&dem_calls), synthetic_plug(&plug_calls), s);
  const double P_star = (a - b * G0) / (1 - b * G0 / Pm);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.history.back().back_pressure, P_star, 3e-4 * P_star);
  EXPECT_NEAR(r.dem.mass_flow, G0 * (1 - P_star / Pm), 3e-4 * G0);
  EXPECT_EQ(r.iterations, dem_calls);
  EXPECT_EQ(plug_calls, dem_calls);
  EXPECT_EQ(static_cast<int>(r.history.size()), r.iterations);
  EXPECT_EQ(r.history.front().back_pressure, 0.0);
  EXPECT_TRUE(std::isinf(r.history.front().mass_flow_residual));
  // Under-relaxed: P_1 = P_0 + omega (P_plug,0 - P_0) = 0.5 (a - b G0).
  EXPECT_NEAR(r.history[1].back_pressure, 0.5 * (a - b * G0), 1e-9);
  EXPECT_LE(r.history.back().pressure_residual, 1e-4);
  std::printf("two-way synthetic: P* = %.6g Pa, reached %.6g Pa in %d DEM runs\n", P_star,
              r.history.back().back_pressure, r.iterations);
}

TEST(FeedSection, RefusesCleanlyPastTheIterationLimit) {
  int dem_calls = 0, plug_calls = 0;
  FeedSectionSettings s;
  s.mode = FeedSectionSettings::Mode::two_way;
  s.pressure_tolerance = 1e-6;
  s.max_iterations = 3;
  try {
    run_feed_section(synthetic_dem(&dem_calls), synthetic_plug(&plug_calls), s);
    ADD_FAILURE() << "converged in 3";
  } catch (const IterationLimitError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("max_iterations = 3"), std::string::npos) << m;
    EXPECT_NE(m.find("pressure residual"), std::string::npos) << m;
    EXPECT_NE(m.find("mass-flow residual"), std::string::npos) << m;
    EXPECT_EQ(e.history().size(), 3u);
  }
  EXPECT_EQ(dem_calls, 3);
  // A run without a plug and no fallback position cannot hand over.
  RunDem no_plug = [](double) {
    DemOutcome d;
    d.mass_flow = 0.03;
    d.bulk_density = 500;
    return d;
  };
  EXPECT_THROW(run_feed_section(no_plug, synthetic_plug(&plug_calls), s), std::runtime_error);
  // ... with a fallback it hands over there.
  s.fallback_interface_position = 0.24;
  s.max_iterations = 1;
  EXPECT_THROW(run_feed_section(no_plug, synthetic_plug(&plug_calls), s), IterationLimitError);
  s.relaxation = 0;
  EXPECT_THROW(run_feed_section(no_plug, synthetic_plug(&plug_calls), s), std::invalid_argument);
}

TEST(FeedSection, OneWayIsOneDemRunThenThePlug) {
  int dem_calls = 0, plug_calls = 0;
  FeedSectionSettings s;  // one_way
  s.initial_back_pressure = 500;
  const auto r = run_feed_section(synthetic_dem(&dem_calls), synthetic_plug(&plug_calls), s);
  EXPECT_EQ(dem_calls, 1);
  EXPECT_EQ(plug_calls, 1);
  EXPECT_TRUE(r.converged);
  ASSERT_TRUE(r.plug.has_value());
  EXPECT_EQ(r.plug->interface.position, 0.1524);
  EXPECT_EQ(r.history.front().back_pressure, 500.0);
  // No plug in the DEM: reported, no hand-off, not an error.
  RunDem no_plug = [](double) { return DemOutcome{0.03, 500, 0, {}}; };
  const auto n = run_feed_section(no_plug, synthetic_plug(&plug_calls), s);
  EXPECT_FALSE(n.plug.has_value());
  EXPECT_FALSE(n.dem.transition.found);
}

}  // namespace
}  // namespace fz::coupling
