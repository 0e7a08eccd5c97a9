// `feedzone plug`: reads the [plug*] sections of a case through the declared schema (Case::load;
// app/config/sections/plug*.cpp), solves the plug section with fz::plug, prints the figures
// and writes summary.json, profile.csv, profile.h5 and a pressure plot.
#include "app/run/plug_alone.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <numbers>
#include <optional>

#include "app/config/case.hpp"
#include "app/output/output_dir.hpp"
#include "app/output/summary.hpp"
#include "app/version.hpp"
#include "plug/errors.hpp"

namespace fz::coupling {

namespace {

using fz::plug::PlugInput;
using fz::plug::Table1D;

// The sections a plug case cannot do without (the others have defaults throughout).
constexpr const char* required_sections[] = {"plug", "plug_geometry", "plug_operation",
                                             "plug_friction", "plug_bulk_density"};

// K as a constant, or the table K_value against K_<abscissa> (the section's CrossCheck has made
// sure exactly one form is given, with matching lengths). The case key names the table in
// fz::plug's messages. A position abscissa is shifted so that the plug's l = 0 is at
// `position_origin` of the case's positions.
Table1D constant_or_table(const Case& c, const std::string& key, const std::string& abscissa,
                          double position_origin) {
  if (c.has(key)) return Table1D::constant(c.real(key), key);
  std::vector<double> x = c.reals(key + "_" + abscissa);
  if (abscissa == "position")
    for (double& xi : x) xi -= position_origin;
  return Table1D(std::move(x), c.reals(key + "_value"), key);
}

fz::plug::FrictionLaw friction(const Case& c, const std::string& key, double position_origin) {
  if (c.has(key + "_temperature"))
    return fz::plug::FrictionLaw::of_temperature(
        Table1D(c.reals(key + "_temperature"), c.reals(key + "_value"), key),
        constant_or_table(c, "plug_friction.temperature_profile", "position", position_origin));
  return fz::plug::FrictionLaw::of_position(constant_or_table(c, key, "position", position_origin));
}

fz::plug::BulkDensityLaw bulk_density(const Case& c) {
  const std::string& law = c.text("plug_bulk_density.law");
  if (law == "exponential")
    return fz::plug::BulkDensityLaw::exponential(c.real("plug_bulk_density.rho_0"),
                                                 c.real("plug_bulk_density.rho_inf"),
                                                 c.real("plug_bulk_density.p_ref"));
  if (law == "table")
    return fz::plug::BulkDensityLaw::table(Table1D(c.reals("plug_bulk_density.pressure"),
                                                   c.reals("plug_bulk_density.density"),
                                                   "plug_bulk_density.density"));
  return fz::plug::BulkDensityLaw::constant(c.real("plug_bulk_density.value"));
}

// fz::plug names its inputs by their PlugInput names; the case key each one comes from.
constexpr std::pair<const char*, const char*> plug_input_keys[] = {
    {"mass_flow_rel_tol", "plug_solver.mass_flow_rel_tol"},
    {"mass_flow", "plug.mass_flow"},
    {"pressure_out", "plug.pressure_out"},
    {"pressure_in", "plug.pressure_in"},
    {"max_pressure", "plug.max_pressure"},
    {"profile_points", "plug.profile_points"},
    {"screw_speed", "plug_operation.screw_speed_rpm"},
    {"barrel_friction", "plug_friction.barrel"},
    {"screw_friction", "plug_friction.screw"},
    {"barrel_diameter", "plug_geometry.barrel_diameter"},
    {"flight_width", "plug_geometry.flight_width"},
    {"flights", "plug_geometry.flights"},
    {"lead", "plug_geometry.lead"},
    {"length", "plug_geometry.length"},
    {"bulk_density.rho_inf", "plug_bulk_density.rho_inf"},
    {"bulk_density.p_ref", "plug_bulk_density.p_ref"},
    {"stress_ratio_barrel", "plug_stress_ratios.barrel"},
    {"stress_ratio_root", "plug_stress_ratios.root"},
    {"stress_ratio_flight", "plug_stress_ratios.flight"},
    {"solver.rel_tol", "plug_solver.rel_tol"},
    {"solver.abs_tol", "plug_solver.abs_tol"},
    {"solver.max_steps", "plug_solver.max_steps"},
    {"solver.max_step", "plug_solver.max_step"},
};

bool word_char(char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; }

}  // namespace

// A refusal from fz::plug as an InputError of the case: prefixed with the file, line and key of
// the input it names (its first word, or the first "name =" / "name f_" in it), else the file.
InputError plug_case_error(const Case& c, const std::string& message) {
  std::string key;
  std::size_t best = std::string::npos;
  auto consider = [&](const std::string& token, const std::string& case_key) {
    for (std::size_t at = message.find(token); at != std::string::npos;
         at = message.find(token, at + 1)) {
      const std::size_t end = at + token.size();
      if ((at > 0 && word_char(message[at - 1])) ||
          (end < message.size() && word_char(message[end])))
        continue;
      const std::string rest = message.substr(end, 3);
      if (at != 0 && rest != " = " && rest != " f_" && rest.substr(0, 1) != ":") continue;
      if (at < best) best = at, key = case_key;
      return;
    }
  };
  for (const auto& [name, case_key] : plug_input_keys) consider(name, case_key);
  for (const char* k :
       {"plug_geometry.channel_depth", "plug_friction.barrel", "plug_friction.screw",
        "plug_friction.temperature_profile", "plug_bulk_density.density"})
    consider(k, k);
  if (key.empty()) return InputError({fmt::format("{}: {}", c.file().string(), message)});
  if (!c.has(key) && c.has(key + "_value")) key += "_value";
  const std::string w = c.where(key);
  if (w == "--set")
    return InputError({fmt::format("{}: --set {}: {}", c.file().string(), key, message)});
  if (w == "default")
    return InputError({fmt::format("{}: {} (default): {}", c.file().string(), key, message)});
  return InputError({fmt::format("{}: {}: {}", w, key, message)});
}

PlugCase plug_case_from(const Case& c, double position_origin) {
  std::string missing;
  for (const char* s : required_sections)
    if (!c.declared(s)) missing += fmt::format("{}[{}]", missing.empty() ? "" : ", ", s);
  if (!missing.empty())
    throw InputError({fmt::format(
        "{}: missing {}: feedzone plug needs [plug], [plug_geometry], [plug_operation], "
        "[plug_friction] and [plug_bulk_density] (docs/parameters.md)",
        c.file().string(), missing)});

  PlugCase pc;
  pc.case_hash = c.hash();
  PlugInput& in = pc.input;
  in.model = c.text("plug.model") == "tadmor_klein" ? fz::plug::PlugModel::tadmor_klein
                                                    : fz::plug::PlugModel::darnell_mol;
  in.pressure_in = c.real("plug.pressure_in");
  in.max_pressure = c.real("plug.max_pressure");
  in.profile_points = static_cast<int>(c.integer("plug.profile_points"));
  if (c.has("plug.mass_flow")) {
    pc.mode = PlugCase::Mode::mass_flow;
    pc.mass_flow = c.real("plug.mass_flow");
  } else if (c.real("plug.pressure_out") == in.pressure_in) {
    pc.mode = PlugCase::Mode::open_discharge;  // no pressure rise asked: G = G0
  } else {
    pc.mode = PlugCase::Mode::pressure_out;
    pc.pressure_out = c.real("plug.pressure_out");
  }

  auto& g = in.geometry;
  g.flow_area = c.text("plug.flow_area") == "annulus" ? fz::plug::FlowArea::annulus
                                                      : fz::plug::FlowArea::channel;
  g.barrel_diameter = c.real("plug_geometry.barrel_diameter");
  g.lead = c.real("plug_geometry.lead");
  g.flight_width = c.real("plug_geometry.flight_width");
  g.flights = static_cast<int>(c.integer("plug_geometry.flights"));
  g.length = c.real("plug_geometry.length");

  in.screw_speed = c.real("plug_operation.screw_speed_rpm") / 60.0;  // rev/s

  if (c.declared("plug_stress_ratios")) {
    in.stress_ratios.barrel = c.real("plug_stress_ratios.barrel");
    in.stress_ratios.root = c.real("plug_stress_ratios.root");
    in.stress_ratios.flight = c.real("plug_stress_ratios.flight");
  }

  if (c.declared("plug_solver")) {
    in.ode.method = c.text("plug_solver.method") == "bdf" ? fz::plug::CvodeOptions::Method::bdf
                                                          : fz::plug::CvodeOptions::Method::adams;
    in.ode.rel_tol = c.real("plug_solver.rel_tol");
    in.ode.abs_tol = c.real("plug_solver.abs_tol");
    in.ode.max_steps = static_cast<long>(c.integer("plug_solver.max_steps"));
    in.ode.max_step = c.real("plug_solver.max_step");
    in.mass_flow_rel_tol = c.real("plug_solver.mass_flow_rel_tol");
  }

  try {
    g.depth = constant_or_table(c, "plug_geometry.channel_depth", "position", position_origin);
    in.barrel_friction = friction(c, "plug_friction.barrel", position_origin);
    in.screw_friction = friction(c, "plug_friction.screw", position_origin);
    in.bulk_density = bulk_density(c);
    in.validate();  // the physics' own limits (names the input and the limit)
  } catch (const fz::plug::InputError& e) {
    throw plug_case_error(c, e.what());
  }
  return pc;
}

PlugCase load_plug_case(const std::filesystem::path& case_file,
                        const std::vector<std::string>& overrides) {
  return plug_case_from(Case::load(case_file, overrides));
}

namespace {

// ----------------------------------------------------------------------------------------------
// HDF5 output with RAII handles.
class H5Handle {
 public:
  H5Handle(hid_t id, herr_t (*close)(hid_t), const char* what) : id_(id), close_(close) {
    if (id_ < 0) throw std::runtime_error(std::string("HDF5: ") + what + " failed");
  }
  ~H5Handle() {
    if (id_ >= 0) close_(id_);
  }
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  hid_t get() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void h5_string_attribute(hid_t obj, const char* name, const std::string& value) {
  H5Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "H5Tcopy");
  H5Tset_size(type.get(), value.size() + 1);
  H5Handle space(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate");
  H5Handle attr(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                "H5Acreate2");
  if (H5Awrite(attr.get(), type.get(), value.c_str()) < 0)
    throw std::runtime_error("HDF5: H5Awrite failed");
}

void h5_double_attribute(hid_t obj, const char* name, double value) {
  H5Handle space(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate");
  H5Handle attr(H5Acreate2(obj, name, H5T_NATIVE_DOUBLE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose, "H5Acreate2");
  if (H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0)
    throw std::runtime_error("HDF5: H5Awrite failed");
}

struct Column {
  const char* name;
  const char* unit;
  const char* doc;
  double (*get)(const fz::plug::ProfilePoint&);
};

const std::vector<Column>& columns() {
  static const std::vector<Column> c = {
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

void write_hdf5(const std::filesystem::path& file, const fz::plug::PlugSolution& s) {
  H5Handle f(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
             "H5Fcreate");
  h5_string_attribute(f.get(), "feedzone_version", fz::version);
  h5_string_attribute(f.get(), "model", fz::plug::to_string(s.model));
  h5_double_attribute(f.get(), "mass_flow_kg_per_s", s.mass_flow);
  H5Handle grp(H5Gcreate2(f.get(), "profile", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
               "H5Gcreate2");
  const hsize_t n = s.profile.size();
  std::vector<double> buf(n);
  for (const Column& c : columns()) {
    for (hsize_t i = 0; i < n; ++i) buf[i] = c.get(s.profile[i]);
    H5Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "H5Screate_simple");
    H5Handle ds(H5Dcreate2(grp.get(), c.name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                           H5P_DEFAULT),
                H5Dclose, "H5Dcreate2");
    if (H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0) {
      throw std::runtime_error("HDF5: H5Dwrite failed");
    }
    h5_string_attribute(ds.get(), "units", c.unit);
    h5_string_attribute(ds.get(), "description", c.doc);
  }
}

void write_csv(const std::filesystem::path& file, const fz::plug::PlugSolution& s) {
  std::ofstream out(file);
  bool first = true;
  for (const Column& c : columns()) {
    out << (first ? "" : ",") << c.name << "[" << c.unit << "]";
    first = false;
  }
  out << "\n";
  out.precision(12);
  for (const auto& p : s.profile) {
    first = true;
    for (const Column& c : columns()) {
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
  const std::string cmd = "/usr/bin/python3 '" + script.string() + "' '" + h5.string() + "' '" +
                          png.string() + "' > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::cerr << "warning: plotting failed (" << cmd << " returned " << rc
              << "); needs /usr/bin/python3 with python3-matplotlib and python3-h5py\n";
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
  const PlugInput& in = pc.input;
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
  } catch (const fz::coupling::InputError& e) {
    for (const std::string& line : e.errors()) std::cerr << "feedzone: error: " << line << "\n";
    return 2;
  } catch (const fz::plug::InputError& e) {  // not expected: plug_case_from and run convert them
    std::cerr << "feedzone: error: " << case_file.string() << ": " << e.what() << "\n";
    return 2;
  } catch (const fz::plug::SolverError& e) {
    std::cerr << "feedzone: error: " << e.what() << " (flag " << e.flag()
              << ", l = " << e.position() << " m)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "feedzone: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace fz::coupling
