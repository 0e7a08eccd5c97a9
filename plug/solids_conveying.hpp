// The plug section as a whole: inputs (geometry, speed, friction laws, bulk-density law, stress
// ratios, inlet pressure, tolerances), the pressure profile along the screw from CVODE with the
// mass flow G fixed (state ln P, independent variable the axial position l, docs/plug-model.md §4),
// the end-pressure mode (G by GSL root finding over CVODE solves), and the open-discharge output.
// Darnell–Mol and Tadmor–Klein (anisotropic stresses) share this interface.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "plug/channel_geometry.hpp"
#include "plug/compaction.hpp"
#include "plug/cvode_solver.hpp"
#include "plug/friction.hpp"
#include "plug/gsl_root.hpp"
#include "plug/tadmor_klein.hpp"

namespace fz::plug {

enum class PlugModel { darnell_mol, tadmor_klein };
const char* to_string(PlugModel model) noexcept;

struct PlugInput {
  PlugModel model = PlugModel::darnell_mol;
  ScrewGeometry geometry;
  double screw_speed = 0.0;       // N [rev/s]
  FrictionLaw barrel_friction;    // f_b(l) [-]
  FrictionLaw screw_friction;     // f_s(l) [-] (root and flight flanks)
  BulkDensityLaw bulk_density;    // rho_b(P) [kg/m^3]
  StressRatios stress_ratios;     // K_b, K_s, K_f: used by tadmor_klein, ignored by darnell_mol
  double pressure_in = 0.0;       // P1 at l = 0 [Pa], > 0
  double max_pressure = 1.0e9;    // profiles reaching this are refused [Pa]
  int profile_points = 101;       // output points along the section (>= 2)
  CvodeOptions ode;               // CVODE tolerances and method
  RootOptions angle_root;         // GSL tolerances for theta0
  double mass_flow_rel_tol = 1e-12;  // end-pressure mode: relative tolerance on G

  // Throws InputError naming the input and the violated limit.
  void validate() const;
  // The ratios the model uses (all 1 for Darnell–Mol).
  StressRatios effective_ratios() const noexcept;
};

struct ProfilePoint {
  double position;              // l [m]
  double pressure;              // P [Pa]
  double conveying_angle;       // theta [rad]
  double axial_velocity;        // plug axial velocity [m/s]
  double downchannel_velocity;  // plug down-channel velocity at the barrel [m/s]
  double bulk_density;          // rho_b [kg/m^3]
  double depth;                 // H [m]
  double barrel_friction;       // f_b [-]
  double screw_friction;        // f_s [-]
  double log_pressure_gradient; // d ln P / dl [1/m]
  double screw_torque;          // torque on the screw from the plug over [0, l] [N m]
};

struct OpenDischarge {
  double conveying_angle = 0.0;  // theta0 [rad]
  double mass_flow = 0.0;        // G0 [kg/s]
  double specific_output = 0.0;  // G0/N [kg/h per rpm]
  BalanceCoefficients coefficients;  // K, M0, B at the inlet
};

struct PlugSolution {
  PlugModel model = PlugModel::darnell_mol;
  double mass_flow = 0.0;          // G [kg/s]
  double specific_output = 0.0;    // G/N [kg/h per rpm]
  double conveying_angle_in = 0.0; // theta at l = 0 [rad]
  double pressure_in = 0.0;        // [Pa]
  double pressure_out = 0.0;       // [Pa]
  double screw_torque = 0.0;       // [N m]
  double positive_displacement_mass_flow = 0.0;  // rho_b(P1) N L area at l = 0 [kg/s]
  std::optional<OpenDischarge> open_discharge;   // absent when M0 >= 1 at the inlet
  std::vector<ProfilePoint> profile;
  std::vector<std::string> warnings;
  long ode_steps = 0;
  int mass_flow_evaluations = 0;   // CVODE solves used (end-pressure mode)
};

// Open-discharge angle (A(theta0) = 0, docs/plug-model.md §3) and output at the inlet
// cross-section. InputError if no theta0 exists in (0, 90 deg).
OpenDischarge open_discharge(const PlugInput& input);
// Pressure profile for a given mass flow G [kg/s] (0 < G < positive-displacement limit).
PlugSolution solve_given_mass_flow(const PlugInput& input, double mass_flow);
// Mass flow that gives the end pressure P(length) = pressure_out [Pa]; InputError if outside
// what the section can deliver (with the reachable limits in the message).
PlugSolution solve_given_end_pressure(const PlugInput& input, double pressure_out);

// kg/s -> kg/h per rpm for screw speed N [rev/s].
double specific_output_kg_per_h_per_rpm(double mass_flow, double screw_speed) noexcept;

}  // namespace fz::plug
