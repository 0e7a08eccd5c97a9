// Plug section solver: the ODE system d(ln P)/dl = A(theta(l, P))/sin(thetabar) plus the screw
// torque quadrature, integrated by CVODE; the end-pressure mode by GSL Brent over G.
#include "plug/solids_conveying.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "plug/conveying_angle.hpp"
#include "plug/darnell_mol.hpp"
#include "plug/errors.hpp"
#include "plug/ode_system.hpp"

namespace fz::plug {

namespace {
constexpr double pi = std::numbers::pi;
constexpr double ln_clamp = 700.0;  // |ln P| bound inside the RHS (exp stays finite)

std::string fmt_num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// Axial flow area and density at the inlet give the positive-displacement limit G_pd = rho N L A.
double pd_mass_flow_at(const PlugInput& in, double l, double P) {
  const CrossSection c = in.geometry.at(l);
  // docs/plug-model.md §2: theta = 90 deg -> V_axial = N L
  return in.bulk_density.at(P) * in.screw_speed * c.lead * c.flow_area;
}

enum class LocalStatus { ok = 0, above_displacement_limit = 1, flights_lock = 2 };

struct LocalState {
  LocalStatus status = LocalStatus::ok;
  CrossSection c{};
  double f_b = 0.0, f_s = 0.0, rho = 0.0, P = 0.0;
  double theta = 0.0, A = 0.0, dlnP_dl = 0.0, torque_per_length = 0.0;
  double v_axial = 0.0, v_down = 0.0;
};

// Everything local at (l, ln P) for mass flow G; noexcept and allocation-free (RHS hot path).
LocalState local_state(const PlugInput& in, const StressRatios& k, double G, double l,
                       double lnP) noexcept {
  LocalState s;
  s.c = in.geometry.at(l);
  s.f_b = in.barrel_friction.at(l);
  s.f_s = in.screw_friction.at(l);
  s.P = std::exp(std::clamp(lnP, -ln_clamp, ln_clamp));
  s.rho = in.bulk_density.at(s.P);
  const double V_b = pi * in.screw_speed * s.c.barrel_diameter;  // barrel surface speed
  // docs/plug-model.md eq (1.1)/(1.3):
  // G = rho_b * V_b * F(theta) * area  ->  F = G / (rho_b V_b area)
  const double F = G / (s.rho * V_b * s.c.flow_area);
  if (!(F < std::tan(s.c.helix_barrel))) {
    s.status = LocalStatus::above_displacement_limit;
    return s;
  }
  s.theta = angle_from_fraction(F, s.c.helix_barrel);
  const BalanceCoefficients bc = balance_coefficients(s.c, s.f_b, s.f_s, k);
  if (!bc.valid) {
    s.status = LocalStatus::flights_lock;
    return s;
  }
  s.A = pressure_log_gradient(s.theta, bc);  // docs/plug-model.md eq (1.7), per unit zbar
  // docs/plug-model.md §4: d(ln P)/dl = A / sin(thetabar)  (dzbar = dl / sin(thetabar))
  s.dlnP_dl = s.A / std::sin(s.c.helix_mean);
  s.torque_per_length = screw_torque_per_length(s.c, s.f_b, k, s.theta, s.P, s.P * s.A);
  s.v_axial = V_b * F;
  s.v_down = downchannel_velocity_at_barrel(s.theta, s.c.helix_barrel, V_b);
  return s;
}

// y = (ln P, screw torque so far) against l.
class PlugOde final : public OdeSystem {
 public:
  PlugOde(const PlugInput& in, double G)
      : in_(in), k_(in.effective_ratios()), G_(G), ln_max_(std::log(in.max_pressure)) {}
  std::size_t size() const noexcept override { return 2; }
  void initial_state(double* y0) const noexcept override {
    y0[0] = std::log(in_.pressure_in);
    y0[1] = 0.0;
  }
  int rhs(double l, const double* y, double* ydot) noexcept override {
    const LocalState s = local_state(in_, k_, G_, l, y[0]);
    if (s.status != LocalStatus::ok) {
      if (failure_ == LocalStatus::ok) {
        failure_ = s.status;
        failure_position_ = l;
        failure_pressure_ = s.P;
      }
      return -1;
    }
    ydot[0] = s.dlnP_dl;
    ydot[1] = s.torque_per_length;
    return 0;
  }
  std::size_t num_events() const noexcept override { return 1; }
  int events(double, const double* y, double* g) noexcept override {
    g[0] = y[0] - ln_max_;  // stop where P reaches max_pressure
    return 0;
  }
  LocalStatus failure() const noexcept { return failure_; }
  double failure_position() const noexcept { return failure_position_; }
  double failure_pressure() const noexcept { return failure_pressure_; }

 private:
  const PlugInput& in_;
  StressRatios k_;
  double G_;
  double ln_max_;
  LocalStatus failure_ = LocalStatus::ok;
  double failure_position_ = 0.0, failure_pressure_ = 0.0;
};

struct Integration {
  bool hit_max_pressure = false;
  double position_reached = 0.0;
  double ln_pressure_end = 0.0;
  double torque = 0.0;
  long steps = 0;
  std::vector<ProfilePoint> profile;
};

Integration integrate(const PlugInput& in, double G, bool record) {
  PlugOde ode(in, G);
  const StressRatios k = in.effective_ratios();
  Integration out;
  auto push = [&](double l, const std::vector<double>& y) {
    const LocalState s = local_state(in, k, G, l, y[0]);
    out.profile.push_back({l, std::exp(y[0]), s.theta, s.v_axial, s.v_down, s.rho, s.c.depth,
                           s.f_b, s.f_s, s.dlnP_dl, y[1]});
  };
  try {
    CvodeSolver solver(ode, 0.0, in.ode);
    if (record) push(0.0, solver.state());
    const int n = in.profile_points;
    for (int i = 1; i < n; ++i) {
      const double l_out = in.geometry.length * static_cast<double>(i) / static_cast<double>(n - 1);
      const CvodeSolver::Advance a = solver.advance(l_out);
      out.position_reached = a.t;
      if (record) push(a.t, solver.state());
      if (a.event) {
        out.hit_max_pressure = true;
        break;
      }
    }
    out.ln_pressure_end = solver.state()[0];
    out.torque = solver.state()[1];
    out.steps = solver.steps();
  } catch (const SolverError& e) {
    if (ode.failure() == LocalStatus::above_displacement_limit) {
      std::ostringstream m;
      m << "mass_flow = " << fmt_num(G * 3600.0) << " kg/h exceeds the positive-displacement limit "
        << "rho_b N L area = " << fmt_num(pd_mass_flow_at(in, ode.failure_position(), ode.failure_pressure()) * 3600.0)
        << " kg/h at l = " << fmt_num(ode.failure_position()) << " m (P = "
        << fmt_num(ode.failure_pressure()) << " Pa): no conveying angle in (0, 90 deg)";
      throw InputError(m.str());
    }
    if (ode.failure() == LocalStatus::flights_lock) {
      std::ostringstream m;
      m << "screw_friction: flights lock at l = " << fmt_num(ode.failure_position())
        << " m (needs f_s < cot(thetabar)) or barrel_friction <= 0 there";
      throw InputError(m.str());
    }
    throw;
  }
  return out;
}

double ln_overflow_message_limit(const PlugInput& in) { return std::log(in.max_pressure / in.pressure_in); }

[[noreturn]] void throw_max_pressure(const PlugInput& in, const Integration& r, double G) {
  std::ostringstream m;
  m << "pressure reaches max_pressure = " << fmt_num(in.max_pressure) << " Pa at l = "
    << fmt_num(r.position_reached) << " m for mass_flow = " << fmt_num(G * 3600.0)
    << " kg/h (ln(P/P1) limit " << fmt_num(ln_overflow_message_limit(in))
    << "): the plug would lock; raise the mass flow, shorten the section or raise max_pressure";
  throw InputError(m.str());
}

PlugSolution make_solution(const PlugInput& in, double G, Integration&& r) {
  PlugSolution sol;
  sol.model = in.model;
  sol.mass_flow = G;
  sol.specific_output = specific_output_kg_per_h_per_rpm(G, in.screw_speed);
  sol.pressure_in = in.pressure_in;
  sol.pressure_out = std::exp(r.ln_pressure_end);
  sol.screw_torque = r.torque;
  sol.ode_steps = r.steps;
  sol.positive_displacement_mass_flow = pd_mass_flow_at(in, 0.0, in.pressure_in);
  sol.profile = std::move(r.profile);
  sol.conveying_angle_in = sol.profile.empty() ? 0.0 : sol.profile.front().conveying_angle;
  try {
    sol.open_discharge = open_discharge(in);
  } catch (const InputError& e) {
    sol.warnings.push_back(std::string("no open-discharge state: ") + e.what());
  }
  if (sol.open_discharge && G > sol.open_discharge->mass_flow) {
    sol.warnings.push_back(
        "mass flow above the open-discharge output at the inlet " +
        fmt_num(sol.open_discharge->mass_flow * 3600.0) +
        " kg/h: the pressure falls from the inlet (the plug theory cannot carry this throughput "
        "with a pressurised plug where the coefficients are those of the inlet)");
  }
  return sol;
}

void validate_mass_flow(const PlugInput& in, double G) {
  if (!(G > 0.0) || !std::isfinite(G)) {
    throw InputError("mass_flow = " + fmt_num(G) +
                     " kg/s must be finite and > 0 (G = 0 means theta = 0: no conveying)");
  }
  const double G_pd = pd_mass_flow_at(in, 0.0, in.pressure_in);
  if (!(G < G_pd)) {
    throw InputError("mass_flow = " + fmt_num(G * 3600.0) +
                     " kg/h is not below the positive-displacement limit rho_b N L area = " +
                     fmt_num(G_pd * 3600.0) + " kg/h at the inlet (theta would reach 90 deg)");
  }
}

}  // namespace

const char* to_string(PlugModel model) noexcept {
  return model == PlugModel::darnell_mol ? "darnell_mol" : "tadmor_klein";
}

double specific_output_kg_per_h_per_rpm(double mass_flow, double screw_speed) noexcept {
  return mass_flow * 3600.0 / (screw_speed * 60.0);
}

StressRatios PlugInput::effective_ratios() const noexcept {
  return model == PlugModel::tadmor_klein ? stress_ratios : StressRatios{};
}

void PlugInput::validate() const {
  geometry.validate();
  if (!(screw_speed > 0.0) || !std::isfinite(screw_speed)) {
    throw InputError("screw_speed = " + fmt_num(screw_speed * 60.0) +
                     " rpm must be > 0 (at zero speed nothing is conveyed and G/N is undefined)");
  }
  if (screw_speed > 100.0) throw InputError("screw_speed must be <= 6000 rpm");
  barrel_friction.validate();
  screw_friction.validate();
  if (!(barrel_friction.min_value() > 0.0)) {
    throw InputError("barrel_friction must be > 0 everywhere (f_b = 0: the barrel cannot drive "
                     "the plug, no conveying)");
  }
  if (model == PlugModel::tadmor_klein) stress_ratios.validate();
  if (!(pressure_in > 0.0) || !std::isfinite(pressure_in)) {
    throw InputError("pressure_in = " + fmt_num(pressure_in) +
                     " Pa must be > 0 (the build-up is exponential: P1 = 0 stays 0)");
  }
  if (!(max_pressure > pressure_in) || !std::isfinite(max_pressure)) {
    throw InputError("max_pressure = " + fmt_num(max_pressure) + " Pa must be finite and > pressure_in");
  }
  if (profile_points < 2 || profile_points > 1000000) {
    throw InputError("profile_points must be in [2, 1000000]");
  }
  ode.validate();
  if (!(mass_flow_rel_tol > 0.0 && mass_flow_rel_tol < 1e-2)) {
    throw InputError("mass_flow_rel_tol must be in (0, 0.01)");
  }
  // Flights must not lock anywhere: cos(thetabar) - f_s sin(thetabar) > 0 (K finite, eq (1.6)).
  for (double H : geometry.depth.y()) {
    const CrossSection c = cross_section(geometry.barrel_diameter, H, geometry.lead,
                                         geometry.flight_width, geometry.flights, geometry.flow_area);
    const double limit = 1.0 / std::tan(c.helix_mean);
    if (!(screw_friction.max_value() < limit)) {
      throw InputError("screw_friction = " + fmt_num(screw_friction.max_value()) +
                       " locks the flights (limit f_s < cot(thetabar) = " + fmt_num(limit) +
                       " for depth " + fmt_num(H) + " m)");
    }
  }
}

OpenDischarge open_discharge(const PlugInput& in) {
  in.validate();
  const CrossSection c = in.geometry.at(0.0);
  const double f_b = in.barrel_friction.at(0.0);
  OpenDischarge od;
  od.coefficients = balance_coefficients(c, f_b, in.screw_friction.at(0.0), in.effective_ratios());
  od.conveying_angle = open_discharge_angle(od.coefficients, f_b, in.angle_root);
  const double V_b = pi * in.screw_speed * c.barrel_diameter;
  // docs/plug-model.md eq (1.3): G0 = rho_b V_b F(theta0) area
  od.mass_flow = in.bulk_density.at(in.pressure_in) * V_b *
                 displacement_fraction(od.conveying_angle, c.helix_barrel) * c.flow_area;
  od.specific_output = specific_output_kg_per_h_per_rpm(od.mass_flow, in.screw_speed);
  return od;
}

PlugSolution solve_given_mass_flow(const PlugInput& in, double G) {
  in.validate();
  validate_mass_flow(in, G);
  Integration r = integrate(in, G, true);
  if (r.hit_max_pressure) throw_max_pressure(in, r, G);
  return make_solution(in, G, std::move(r));
}

PlugSolution solve_given_end_pressure(const PlugInput& in, double P_end) {
  in.validate();
  if (!(P_end > 0.0) || !(P_end < in.max_pressure)) {
    throw InputError("pressure_out = " + fmt_num(P_end) + " Pa must be in (0, max_pressure = " +
                     fmt_num(in.max_pressure) + " Pa)");
  }
  if (P_end > in.pressure_in) open_discharge(in);  // throws when no pressure rise is possible
  // Bracket: G from almost 0 (theta -> 0, largest rise) to almost the positive-displacement limit
  // (theta -> 90 deg, steepest fall), the limit taken at the loosest density and narrowest area.
  double G_pd = std::numeric_limits<double>::max();
  const int samples = 256;
  for (int i = 0; i <= samples; ++i) {
    const double l = in.geometry.length * i / samples;
    const CrossSection c = in.geometry.at(l);
    G_pd = std::min(G_pd, in.bulk_density.min_value() * in.screw_speed * c.lead * c.flow_area);
  }
  for (double l : in.geometry.depth.x()) {
    if (l > 0.0 && l < in.geometry.length) {
      const CrossSection c = in.geometry.at(l);
      G_pd = std::min(G_pd, in.bulk_density.min_value() * in.screw_speed * c.lead * c.flow_area);
    }
  }
  const double G_lo = 1e-9 * G_pd, G_hi = (1.0 - 1e-9) * G_pd;
  const double ln_target = std::log(P_end);
  int evaluations = 0;
  auto h = [&](double G) {
    ++evaluations;
    const Integration r = integrate(in, G, false);
    if (r.hit_max_pressure) {
      // Above max_pressure the end pressure is certainly above the target: a positive value,
      // growing as the limit is hit earlier, keeps the sign right for Brent.
      return std::log(in.max_pressure) - ln_target +
             (in.geometry.length - r.position_reached) / in.geometry.length;
    }
    return r.ln_pressure_end - ln_target;
  };
  const double h_lo = h(G_lo);
  if (h_lo < 0.0) {
    throw InputError("pressure_out = " + fmt_num(P_end) +
                     " Pa is above the largest end pressure this section can build (about " +
                     fmt_num(std::exp(h_lo + ln_target)) + " Pa as G -> 0, theta -> 0)");
  }
  const double h_hi = h(G_hi);
  if (h_hi > 0.0) {
    throw InputError("pressure_out = " + fmt_num(P_end) +
                     " Pa is below the smallest end pressure of a conveying plug (about " +
                     fmt_num(std::exp(h_hi + ln_target)) +
                     " Pa at the positive-displacement limit, theta -> 90 deg)");
  }
  BrentRoot root;
  RootOptions opt;
  opt.abs_tol = 1e-15 * G_pd;
  opt.rel_tol = in.mass_flow_rel_tol;
  opt.max_iterations = 300;
  const double G = root.solve(h, G_lo, G_hi, opt, "mass flow for the given pressure_out");
  PlugSolution sol = solve_given_mass_flow(in, G);
  sol.mass_flow_evaluations = evaluations + 1;
  return sol;
}

}  // namespace fz::plug
