// `feedzone plug`: reads the [plug*] sections of a case through the declared schema (Case::load;
// app/config/sections/plug*.cpp), solves the plug section with fz::plug, prints the figures
// and writes summary.json, profile.csv, profile.h5 and a pressure plot.
#include "app/run/plug_alone.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <numbers>
#include <optional>

#include "app/config/case.hpp"
#include "app/output/figures.hpp"
#include "app/run/exit_codes.hpp"
#include "app/output/output_dir.hpp"
#include "app/output/results_file.hpp"
#include "app/output/summary.hpp"
#include "app/version.hpp"
#include "plug/errors.hpp"

namespace fz::coupling {

namespace {

// One column of the profile: its name, unit, meaning and how it is read off a profile point.
struct ProfileColumn {
  const char* name;
  const char* unit;
  const char* doc;
  double (*get)(const fz::plug::ProfilePoint&);
};

const std::vector<ProfileColumn>& columns() {
  static const std::vector<ProfileColumn> c = {
      {"position", "m", "axial position from the plug inlet",
       [](const auto& p) { return p.position; }},
      {"pressure", "Pa", "plug pressure (down-channel stress)",
       [](const auto& p) { return p.pressure; }},
      {"conveying_angle", "deg", "solids conveying angle theta",
       [](const auto& p) { return p.conveying_angle * 180.0 / std::numbers::pi; }},
      {"axial_velocity", "m/s", "plug axial velocity",
       [](const auto& p) { return p.axial_velocity; }},
      {"downchannel_velocity", "m/s", "plug down-channel velocity at the barrel",
       [](const auto& p) { return p.downchannel_velocity; }},
      {"bulk_density", "kg/m^3", "plug bulk density", [](const auto& p) { return p.bulk_density; }},
      {"channel_depth", "m", "channel depth H", [](const auto& p) { return p.depth; }},
      {"barrel_friction", "1", "plug-barrel friction f_b",
       [](const auto& p) { return p.barrel_friction; }},
      {"screw_friction", "1", "plug-screw friction f_s",
       [](const auto& p) { return p.screw_friction; }},
      {"log_pressure_gradient", "1/m", "d ln P / d l",
       [](const auto& p) { return p.log_pressure_gradient; }},
      {"screw_torque", "N m", "torque of the plug on the screw over [0, l]",
       [](const auto& p) { return p.screw_torque; }},
  };
  return c;
}

// profile.h5 through the results writer (app/output/results_file.hpp), like a run's results.h5:
// the root's attributes (format, feedzone_version, model, mass_flow_kg_per_s) and the group
// /profile, one dataset per column with its unit and doc.
void write_hdf5(const std::filesystem::path& file, const fz::plug::PlugSolution& s) {
  Table root;
  root.group = "/";
  root.text["model"] = fz::plug::to_string(s.model);
  root.reals["mass_flow_kg_per_s"] = s.mass_flow;
  Table profile;
  profile.group = "profile";
  profile.text["about"] = "the plug's profile along the section, one row per output point";
  for (const ProfileColumn& c : columns()) {
    std::vector<double> v(s.profile.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = c.get(s.profile[i]);
    profile.columns.push_back(Column::real(c.name, c.unit, c.doc, v));
  }
  write_results(file, {root, profile});
}

void write_csv(const std::filesystem::path& file, const fz::plug::PlugSolution& s) {
  std::ofstream out(file);
  bool first = true;
  for (const ProfileColumn& c : columns()) {
    out << (first ? "" : ",") << c.name << "[" << c.unit << "]";
    first = false;
  }
  out << "\n";
  out.precision(12);
  for (const auto& p : s.profile) {
    first = true;
    for (const ProfileColumn& c : columns()) {
      out << (first ? "" : ",") << c.get(p);
      first = false;
    }
    out << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

std::filesystem::path find_plot_script() {
  if (const char* env = std::getenv("FEEDZONE_SCRIPT_DIR"))
    return std::filesystem::path(env) / "plot_plug.py";
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  std::vector<std::filesystem::path> candidates;
  if (!ec) {
    candidates.push_back(exe.parent_path() / "../scripts/plot_plug.py");
    candidates.push_back(exe.parent_path() / "scripts/plot_plug.py");
  }
  candidates.emplace_back("scripts/plot_plug.py");
  for (const auto& c : candidates) {
    if (std::filesystem::exists(c, ec)) return std::filesystem::weakly_canonical(c, ec);
  }
  return {};
}

// Plotting must never fail the run: any problem is a warning.
void plot(const std::filesystem::path& h5, const std::filesystem::path& png) {
  const std::filesystem::path script = find_plot_script();
  if (script.empty()) {
    std::cerr
        << "warning: scripts/plot_plug.py not found (set FEEDZONE_SCRIPT_DIR); no plot written\n";
    return;
  }
  const std::string cmd = python_command(script, {h5.string(), png.string()}) + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::cerr << "warning: plotting failed (" << cmd << " returned " << rc
              << "); needs " << plot_python()
              << " with python3-matplotlib and python3-h5py (FEEDZONE_PYTHON names another)\n";
  }
}

std::string mode_name(PlugCase::Mode m) {
  switch (m) {
    case PlugCase::Mode::open_discharge:
      return "open_discharge";
    case PlugCase::Mode::mass_flow:
      return "mass_flow";
    case PlugCase::Mode::pressure_out:
      return "pressure_out";
  }
  return "?";
}

int run(const std::filesystem::path& case_file, const std::filesystem::path& out_dir, bool force,
        const std::vector<std::string>& overrides) {
  OutputDir::check(out_dir, force);  // refuse before solving
  const Case c = Case::load(case_file, overrides);
  const PlugCase pc = plug_case_from(c);
  const fz::plug::PlugInput& in = pc.input;
  constexpr double rad2deg = 180.0 / std::numbers::pi;

  fz::plug::PlugSolution s;
  try {
    switch (pc.mode) {
      case PlugCase::Mode::open_discharge:
        s = fz::plug::solve_given_mass_flow(in, fz::plug::open_discharge(in).mass_flow);
        break;
      case PlugCase::Mode::mass_flow:
        s = fz::plug::solve_given_mass_flow(in, pc.mass_flow);
        break;
      case PlugCase::Mode::pressure_out:
        s = fz::plug::solve_given_end_pressure(in, pc.pressure_out);
        break;
    }
  } catch (const fz::plug::InputError& e) {
    throw plug_case_error(c, e.what());  // nothing written yet
  }

  std::cout << "feedzone " << fz::version << " plug: " << fz::plug::to_string(in.model) << ", "
            << case_file.string() << "\n";
  if (s.open_discharge) {
    const fz::plug::OpenDischarge& od = *s.open_discharge;
    std::printf(
        "  open discharge: theta0 = %.4f deg, G0 = %.4f kg/h, G0/N = %.4f kg/h/rpm (N = %.1f rpm, "
        "rho_b(P1) = %.2f kg/m^3)\n",
        od.conveying_angle * rad2deg, od.mass_flow * 3600.0, od.specific_output,
        in.screw_speed * 60.0, in.bulk_density.at(in.pressure_in));
    std::printf("  balance: K = %.5f, M0 = %.5f, B = %.5g m\n", od.coefficients.K,
                od.coefficients.M0, od.coefficients.B);
  }
  std::printf(
      "  solved (%s): G = %.4f kg/h, G/N = %.4f kg/h/rpm, theta_in = %.4f deg, P_in = %.6g Pa, "
      "P_out = %.6g Pa, screw torque = %.5g N m\n",
      mode_name(pc.mode).c_str(), s.mass_flow * 3600.0, s.specific_output,
      s.conveying_angle_in * rad2deg, s.pressure_in, s.pressure_out, s.screw_torque);
  std::printf("  %10s %14s %10s %12s %10s\n", "l [m]", "P [Pa]", "theta[deg]", "v_ax [m/s]",
              "rho_b");
  const std::size_t n = s.profile.size(), stride = n > 11 ? (n - 1) / 10 : 1;
  for (std::size_t i = 0; i < n; i += stride) {
    const auto& p = s.profile[i];
    std::printf("  %10.4f %14.6g %10.4f %12.5g %10.3f\n", p.position, p.pressure,
                p.conveying_angle * rad2deg, p.axial_velocity, p.bulk_density);
  }
  for (const std::string& w : s.warnings) std::cerr << "warning: " << w << "\n";

  OutputDir out(out_dir, force);
  try {
    Summary sum;
    sum.set("feedzone_version", fz::version);
    sum.set("model", fz::plug::to_string(in.model));
    sum.set("mode", mode_name(pc.mode));
    Summary case_info;  // as feedzone run writes it
    case_info.set("path", case_file.string());
    case_info.set("hash", pc.case_hash);
    sum.set("case", case_info);
    sum.set("mass_flow_kg_per_h", s.mass_flow * 3600.0);
    sum.set("specific_output_kg_per_h_per_rpm", s.specific_output);
    sum.set("conveying_angle_deg", s.conveying_angle_in * rad2deg);
    sum.set("pressure_in_Pa", s.pressure_in);
    sum.set("pressure_out_Pa", s.pressure_out);
    sum.set("screw_torque_N_m", s.screw_torque);
    sum.set("screw_speed_rpm", in.screw_speed * 60.0);
    sum.set("flow_area",
            in.geometry.flow_area == fz::plug::FlowArea::annulus ? "annulus" : "channel");
    sum.set("positive_displacement_mass_flow_kg_per_h", s.positive_displacement_mass_flow * 3600.0);
    if (s.open_discharge) {
      const fz::plug::OpenDischarge& od = *s.open_discharge;
      Summary open;
      open.set("conveying_angle_deg", od.conveying_angle * rad2deg);
      open.set("mass_flow_kg_per_h", od.mass_flow * 3600.0);
      open.set("specific_output_kg_per_h_per_rpm", od.specific_output);
      open.set("K", od.coefficients.K);
      open.set("M0", od.coefficients.M0);
      open.set("B_m", od.coefficients.B);
      sum.set("open_discharge", open);
    }
    sum.set("ode_steps", s.ode_steps);
    sum.set("mass_flow_evaluations", s.mass_flow_evaluations);
    std::string warnings;
    for (const std::string& w : s.warnings) warnings += (warnings.empty() ? "" : "; ") + w;
    sum.set("warnings", warnings);
    sum.write(out.path("summary.json"));
    write_csv(out.path("profile.csv"), s);
    write_hdf5(out.path("profile.h5"), s);
    plot(out.path("profile.h5"), out.path("pressure.png"));
    out.commit();
  } catch (const std::exception& e) {
    out.fail(e);
  }
  std::cout << "  wrote " << out_dir.string()
            << "/{summary.json, profile.csv, profile.h5, pressure.png}\n";
  return 0;
}

}  // namespace

int run_plug_command(const std::filesystem::path& case_file, const std::filesystem::path& out_dir,
                     bool force, const std::vector<std::string>& overrides) {
  try {
    return run(case_file, out_dir, force, overrides);
  } catch (const fz::plug::InputError& e) {  // not expected: plug_case_from and run convert them
    return report_failure(std::make_exception_ptr(
        InputError({fmt::format("{}: {}", case_file.string(), e.what())})));
  } catch (...) {
    return report_failure(std::current_exception());
  }
}

}  // namespace fz::coupling
