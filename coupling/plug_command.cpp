// `feedzone plug`: reads the [plug] section of a case (load_plug_case, toml++ for now, isolated so
// that it can move onto the coupling/case schema), solves the plug section with fz::plug, prints
// the figures and writes summary.json, profile.csv, profile.h5 and a pressure plot.
#include "coupling/plug_command.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "coupling/case/case.hpp"
#include "coupling/output/output_dir.hpp"
#include "coupling/output/summary.hpp"
#include "coupling/version.hpp"
#include "plug/errors.hpp"

namespace fz::coupling {

namespace {

using fz::plug::PlugInput;

// ----------------------------------------------------------------------------------------------
// Case reading: one helper that knows file, line and key, and remembers which keys were read so
// that every other key is an error.
class TomlReader {
 public:
  TomlReader(std::string file, const toml::table& root) : file_(std::move(file)), root_(root) {}

  std::string where(const toml::node* n) const {
    if (n == nullptr) return file_;
    const toml::source_region& s = n->source();
    if (!s.path) return "--set";
    return file_ + ":" + std::to_string(s.begin.line) + ":" + std::to_string(s.begin.column);
  }
  void error(const toml::node* n, const std::string& key, const std::string& msg) {
    errors_.push_back(where(n) + ": " + key + ": " + msg);
  }
  const toml::node* get(const std::string& key) {
    used_.insert(key);
    return root_.at_path(key).node();
  }
  bool has(const std::string& key) const { return root_.at_path(key).node() != nullptr; }

  // A real number (integers accepted) in [lo, hi] (open ends when the flags say so).
  std::optional<double> real(const std::string& key, std::optional<double> def, double lo, double hi,
                             bool lo_open, const char* unit) {
    const toml::node* n = get(key);
    if (n == nullptr) {
      if (!def) error(nullptr, key, std::string("missing (a number in ") + unit + ")");
      return def;
    }
    if (!n->is_number()) {
      error(n, key, std::string("expected a number") + (*unit ? std::string(" [") + unit + "]" : "") +
                        ", got " + type_name(*n));
      return def;
    }
    const double v = n->value<double>().value_or(0.0);
    if (!std::isfinite(v) || (lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi)) {
      std::ostringstream m;
      m << "= " << v << " out of range " << (lo_open ? "(" : "[") << lo << ", " << hi << "] " << unit;
      error(n, key, m.str());
      return def;
    }
    return v;
  }
  std::optional<long> integer(const std::string& key, long def, long lo, long hi) {
    const toml::node* n = get(key);
    if (n == nullptr) return def;
    if (!n->is_integer()) {
      error(n, key, std::string("expected an integer, got ") + type_name(*n));
      return def;
    }
    const long v = static_cast<long>(n->value<int64_t>().value_or(0));
    if (v < lo || v > hi) {
      error(n, key, "= " + std::to_string(v) + " out of range [" + std::to_string(lo) + ", " +
                        std::to_string(hi) + "]");
      return def;
    }
    return v;
  }
  std::string choice(const std::string& key, const std::string& def, std::initializer_list<const char*> allowed) {
    const toml::node* n = get(key);
    if (n == nullptr) return def;
    std::string list;
    for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + "\"" + a + "\"";
    if (!n->is_string()) {
      error(n, key, "expected a string (one of " + list + "), got " + type_name(*n));
      return def;
    }
    const std::string v = n->value<std::string>().value_or("");
    for (const char* a : allowed) {
      if (v == a) return v;
    }
    error(n, key, "\"" + v + "\" is not one of " + list);
    return def;
  }
  // A list of numbers, each in [lo, hi].
  std::vector<double> reals(const std::string& key, double lo, double hi, const char* unit) {
    std::vector<double> out;
    const toml::node* n = get(key);
    if (n == nullptr) {
      error(nullptr, key, std::string("missing (a list of numbers in ") + unit + ")");
      return out;
    }
    const toml::array* a = n->as_array();
    if (a == nullptr || a->empty()) {
      error(n, key, std::string("expected a non-empty list of numbers [") + unit + "]");
      return out;
    }
    for (const toml::node& e : *a) {
      const double v = e.value<double>().value_or(std::nan(""));
      if (!e.is_number() || !(v >= lo && v <= hi)) {
        std::ostringstream m;
        m << "every entry must be a number in [" << lo << ", " << hi << "] " << unit;
        error(&e, key, m.str());
        return {};
      }
      out.push_back(v);
    }
    return out;
  }
  // Every key present under the tables we know but never read is an error.
  void check_unknown(const toml::table& t, const std::string& prefix) {
    for (auto&& [k, v] : t) {
      const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (v.is_table() && known_tables_.count(key) != 0) {
        check_unknown(*v.as_table(), key);
      } else if (used_.count(key) == 0) {
        error(&v, key, "unknown key");
      }
    }
  }
  void table_is_known(const std::string& key) { known_tables_.insert(key); }
  std::vector<std::string>& errors() { return errors_; }

 private:
  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a float";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::array: return "a list";
      case toml::node_type::table: return "a table";
      default: return "a date/time";
    }
  }
  std::string file_;
  const toml::table& root_;
  std::set<std::string> used_;
  std::set<std::string> known_tables_;
  std::vector<std::string> errors_;
};

// A quantity given as a number or as a table { <abscissa> = [...], value = [...] }.
fz::plug::Table1D read_profile(TomlReader& r, const std::string& key, const std::string& abscissa,
                               double lo, bool lo_open, double hi, const char* unit,
                               const char* abscissa_unit, double a_lo, double a_hi) {
  const std::string name = key.substr(key.rfind('.') + 1);
  if (r.has(key) && r.get(key)->is_table()) {
    r.table_is_known(key);
    const std::vector<double> x = r.reals(key + "." + abscissa, a_lo, a_hi, abscissa_unit);
    const std::vector<double> y = r.reals(key + ".value", lo, hi, unit);
    if (x.empty() || y.empty()) return fz::plug::Table1D::constant(lo, key);
    try {
      return fz::plug::Table1D(x, y, key);
    } catch (const fz::plug::InputError& e) {
      r.error(r.get(key), key, e.what());
      return fz::plug::Table1D::constant(lo, key);
    }
  }
  const std::optional<double> v = r.real(key, std::nullopt, lo, hi, lo_open, unit);
  return fz::plug::Table1D::constant(v.value_or(hi), key);
}

void apply_override(toml::table& root, const std::string& ov) {
  const auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw fz::plug::InputError("--set " + ov + ": expected key=value");
  }
  const std::string key = ov.substr(0, eq), text = ov.substr(eq + 1);
  toml::table* t = &root;
  std::size_t start = 0;
  for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', start)) {
    const std::string part = key.substr(start, dot - start);
    if (!t->contains(part)) t->insert(part, toml::table{});
    t = (*t)[part].as_table();
    if (t == nullptr) throw fz::plug::InputError("--set " + ov + ": " + part + " is not a table");
    start = dot + 1;
  }
  const std::string leaf = key.substr(start);
  try {
    toml::table parsed = toml::parse("v = " + text);
    t->insert_or_assign(leaf, *parsed.get("v"));
  } catch (const toml::parse_error&) {
    t->insert_or_assign(leaf, text);  // a bare word is a string
  }
}

}  // namespace

PlugCase load_plug_case(const std::filesystem::path& case_file, const std::vector<std::string>& overrides) {
  toml::table root;
  const std::string file = case_file.string();
  try {
    root = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << file << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
      << e.description();
    throw fz::plug::InputError(m.str());
  }
  for (const std::string& ov : overrides) apply_override(root, ov);

  TomlReader r(file, root);
  PlugCase pc;
  PlugInput& in = pc.input;
  if (!root.contains("plug") || !root["plug"].is_table()) {
    throw fz::plug::InputError(file + ": missing [plug] section");
  }
  for (const char* t : {"plug", "plug.geometry", "plug.operation", "plug.friction", "plug.bulk_density",
                        "plug.stress_ratios", "plug.solver"}) {
    r.table_is_known(t);
  }

  const std::string model = r.choice("plug.model", "darnell_mol", {"darnell_mol", "tadmor_klein"});
  in.model = model == "tadmor_klein" ? fz::plug::PlugModel::tadmor_klein : fz::plug::PlugModel::darnell_mol;
  in.geometry.flow_area = r.choice("plug.flow_area", "channel", {"channel", "annulus"}) == "annulus"
                              ? fz::plug::FlowArea::annulus
                              : fz::plug::FlowArea::channel;
  in.pressure_in = r.real("plug.pressure_in", std::nullopt, 0.0, 1e12, true, "Pa").value_or(1.0);
  in.max_pressure = r.real("plug.max_pressure", 1e9, 0.0, 1e15, true, "Pa").value_or(1e9);
  in.profile_points = static_cast<int>(r.integer("plug.profile_points", 101, 2, 100000).value_or(101));
  const bool has_G = r.has("plug.mass_flow"), has_P = r.has("plug.pressure_out");
  if (has_G && has_P) {
    r.error(r.get("plug.pressure_out"), "plug.pressure_out",
            "give either plug.mass_flow or plug.pressure_out, not both");
  }
  if (has_G) {
    pc.mode = PlugCase::Mode::mass_flow;
    pc.mass_flow = r.real("plug.mass_flow", std::nullopt, 0.0, 1e3, true, "kg/s").value_or(1.0);
  } else if (has_P) {
    pc.mode = PlugCase::Mode::pressure_out;
    pc.pressure_out = r.real("plug.pressure_out", std::nullopt, 0.0, 1e15, true, "Pa").value_or(1.0);
  }

  // [plug.geometry]
  auto& g = in.geometry;
  g.barrel_diameter = r.real("plug.geometry.barrel_diameter", std::nullopt, 0.0, 10.0, true, "m").value_or(1.0);
  g.lead = r.real("plug.geometry.lead", std::nullopt, 0.0, 10.0, true, "m").value_or(1.0);
  g.flight_width = r.real("plug.geometry.flight_width", std::nullopt, 0.0, 10.0, false, "m").value_or(0.0);
  g.flights = static_cast<int>(r.integer("plug.geometry.flights", 1, 1, 16).value_or(1));
  g.length = r.real("plug.geometry.length", std::nullopt, 0.0, 1e3, true, "m").value_or(1.0);
  g.depth = read_profile(r, "plug.geometry.channel_depth", "position", 0.0, true, 10.0, "m", "m", 0.0, 1e3);

  // [plug.operation]
  in.screw_speed = r.real("plug.operation.screw_speed_rpm", std::nullopt, 0.0, 6000.0, true, "rpm").value_or(60.0) / 60.0;

  // [plug.friction]: constant, table against position, or against temperature with a profile
  auto friction = [&](const std::string& key) {
    const std::string tkey = key + ".temperature";
    if (r.has(key) && r.get(key)->is_table() && r.has(tkey)) {
      r.table_is_known(key);
      const std::vector<double> T = r.reals(tkey, 0.0, 1e4, "K");
      const std::vector<double> f = r.reals(key + ".value", 0.0, 10.0, "");
      const fz::plug::Table1D T_of_l =
          read_profile(r, "plug.friction.temperature_profile", "position", 0.0, true, 1e4, "K", "m", 0.0, 1e3);
      if (T.empty() || f.empty()) return fz::plug::FrictionLaw::constant(0.1, key);
      try {
        return fz::plug::FrictionLaw::of_temperature(fz::plug::Table1D(T, f, key), T_of_l);
      } catch (const fz::plug::InputError& e) {
        r.error(r.get(key), key, e.what());
        return fz::plug::FrictionLaw::constant(0.1, key);
      }
    }
    return fz::plug::FrictionLaw::of_position(read_profile(r, key, "position", 0.0, false, 10.0, "", "m", 0.0, 1e3));
  };
  in.barrel_friction = friction("plug.friction.barrel");
  in.screw_friction = friction("plug.friction.screw");

  // [plug.bulk_density]
  const std::string law = r.choice("plug.bulk_density.law", "constant", {"constant", "exponential", "table"});
  try {
    if (law == "constant") {
      in.bulk_density = fz::plug::BulkDensityLaw::constant(
          r.real("plug.bulk_density.value", std::nullopt, 0.0, 2.5e4, true, "kg/m^3").value_or(500.0));
    } else if (law == "exponential") {
      const double rho0 = r.real("plug.bulk_density.rho_0", std::nullopt, 0.0, 2.5e4, true, "kg/m^3").value_or(500.0);
      const double rhoi = r.real("plug.bulk_density.rho_inf", std::nullopt, 0.0, 2.5e4, true, "kg/m^3").value_or(500.0);
      const double pref = r.real("plug.bulk_density.p_ref", std::nullopt, 0.0, 1e12, true, "Pa").value_or(1.0);
      in.bulk_density = fz::plug::BulkDensityLaw::exponential(rho0, rhoi, pref);
    } else {
      const std::vector<double> P = r.reals("plug.bulk_density.pressure", 0.0, 1e15, "Pa");
      const std::vector<double> rho = r.reals("plug.bulk_density.density", 0.0, 2.5e4, "kg/m^3");
      if (!P.empty() && !rho.empty()) {
        in.bulk_density = fz::plug::BulkDensityLaw::table(fz::plug::Table1D(P, rho, "plug.bulk_density"));
      }
    }
  } catch (const fz::plug::InputError& e) {
    r.error(r.get("plug.bulk_density.law"), "plug.bulk_density", e.what());
  }

  // [plug.stress_ratios] (Tadmor–Klein only)
  if (in.model == fz::plug::PlugModel::tadmor_klein) {
    in.stress_ratios.barrel = r.real("plug.stress_ratios.barrel", 1.0, 0.0, 10.0, true, "").value_or(1.0);
    in.stress_ratios.root = r.real("plug.stress_ratios.root", 1.0, 0.0, 10.0, true, "").value_or(1.0);
    in.stress_ratios.flight = r.real("plug.stress_ratios.flight", 1.0, 0.0, 10.0, true, "").value_or(1.0);
  } else if (r.has("plug.stress_ratios")) {
    r.get("plug.stress_ratios");
    r.error(root.at_path("plug.stress_ratios").node(), "plug.stress_ratios",
            "applies only to model = \"tadmor_klein\" (Darnell–Mol is isotropic)");
  }

  // [plug.solver]
  in.ode.method = r.choice("plug.solver.method", "adams", {"adams", "bdf"}) == "bdf"
                      ? fz::plug::CvodeOptions::Method::bdf
                      : fz::plug::CvodeOptions::Method::adams;
  in.ode.rel_tol = r.real("plug.solver.rel_tol", 1e-10, 0.0, 1e-2, true, "").value_or(1e-10);
  in.ode.abs_tol = r.real("plug.solver.abs_tol", 1e-12, 0.0, 1.0, true, "").value_or(1e-12);
  in.ode.max_steps = r.integer("plug.solver.max_steps", 100000, 1, 100000000).value_or(100000);
  in.ode.max_step = r.real("plug.solver.max_step", 0.0, 0.0, 1e3, false, "m").value_or(0.0);
  in.mass_flow_rel_tol = r.real("plug.solver.mass_flow_rel_tol", 1e-12, 0.0, 1e-2, true, "").value_or(1e-12);

  r.check_unknown(root, "");
  if (!r.errors().empty()) {
    std::string all;
    for (const std::string& e : r.errors()) all += (all.empty() ? "" : "\n") + e;
    throw fz::plug::InputError(all);
  }
  in.validate();  // cross-key physics checks (names the input and the limit)
  return pc;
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
  if (H5Awrite(attr.get(), type.get(), value.c_str()) < 0) throw std::runtime_error("HDF5: H5Awrite failed");
}

void h5_double_attribute(hid_t obj, const char* name, double value) {
  H5Handle space(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate");
  H5Handle attr(H5Acreate2(obj, name, H5T_NATIVE_DOUBLE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose, "H5Acreate2");
  if (H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0) throw std::runtime_error("HDF5: H5Awrite failed");
}

struct Column {
  const char* name;
  const char* unit;
  const char* doc;
  double (*get)(const fz::plug::ProfilePoint&);
};

const std::vector<Column>& columns() {
  static const std::vector<Column> c = {
      {"position", "m", "axial position from the plug inlet", [](const auto& p) { return p.position; }},
      {"pressure", "Pa", "plug pressure (down-channel stress)", [](const auto& p) { return p.pressure; }},
      {"conveying_angle", "deg", "solids conveying angle theta",
       [](const auto& p) { return p.conveying_angle * 180.0 / std::numbers::pi; }},
      {"axial_velocity", "m/s", "plug axial velocity", [](const auto& p) { return p.axial_velocity; }},
      {"downchannel_velocity", "m/s", "plug down-channel velocity at the barrel",
       [](const auto& p) { return p.downchannel_velocity; }},
      {"bulk_density", "kg/m^3", "plug bulk density", [](const auto& p) { return p.bulk_density; }},
      {"channel_depth", "m", "channel depth H", [](const auto& p) { return p.depth; }},
      {"barrel_friction", "1", "plug-barrel friction f_b", [](const auto& p) { return p.barrel_friction; }},
      {"screw_friction", "1", "plug-screw friction f_s", [](const auto& p) { return p.screw_friction; }},
      {"log_pressure_gradient", "1/m", "d ln P / d l", [](const auto& p) { return p.log_pressure_gradient; }},
      {"screw_torque", "N m", "torque of the plug on the screw over [0, l]",
       [](const auto& p) { return p.screw_torque; }},
  };
  return c;
}

void write_hdf5(const std::filesystem::path& file, const fz::plug::PlugSolution& s) {
  H5Handle f(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "H5Fcreate");
  h5_string_attribute(f.get(), "feedzone_version", fz::version);
  h5_string_attribute(f.get(), "model", fz::plug::to_string(s.model));
  h5_double_attribute(f.get(), "mass_flow_kg_per_s", s.mass_flow);
  H5Handle grp(H5Gcreate2(f.get(), "profile", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "H5Gcreate2");
  const hsize_t n = s.profile.size();
  std::vector<double> buf(n);
  for (const Column& c : columns()) {
    for (hsize_t i = 0; i < n; ++i) buf[i] = c.get(s.profile[i]);
    H5Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "H5Screate_simple");
    H5Handle ds(H5Dcreate2(grp.get(), c.name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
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
  if (const char* env = std::getenv("FEEDZONE_SCRIPT_DIR")) return std::filesystem::path(env) / "plot_plug.py";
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
    std::cerr << "warning: scripts/plot_plug.py not found (set FEEDZONE_SCRIPT_DIR); no plot written\n";
    return;
  }
  const std::string cmd = "/usr/bin/python3 '" + script.string() + "' '" + h5.string() + "' '" + png.string() +
                          "' > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::cerr << "warning: plotting failed (" << cmd << " returned " << rc
              << "); needs /usr/bin/python3 with python3-matplotlib and python3-h5py\n";
  }
}

std::string mode_name(PlugCase::Mode m) {
  switch (m) {
    case PlugCase::Mode::open_discharge: return "open_discharge";
    case PlugCase::Mode::mass_flow: return "mass_flow";
    case PlugCase::Mode::pressure_out: return "pressure_out";
  }
  return "?";
}

int run(const std::filesystem::path& case_file, const std::filesystem::path& out_dir, bool force,
        const std::vector<std::string>& overrides) {
  OutputDir::check(out_dir, force);  // refuse before solving
  const PlugCase pc = load_plug_case(case_file, overrides);
  const PlugInput& in = pc.input;
  constexpr double rad2deg = 180.0 / std::numbers::pi;

  fz::plug::PlugSolution s;
  switch (pc.mode) {
    case PlugCase::Mode::open_discharge:
      s = fz::plug::solve_given_mass_flow(in, fz::plug::open_discharge(in).mass_flow);
      break;
    case PlugCase::Mode::mass_flow: s = fz::plug::solve_given_mass_flow(in, pc.mass_flow); break;
    case PlugCase::Mode::pressure_out: s = fz::plug::solve_given_end_pressure(in, pc.pressure_out); break;
  }

  std::cout << "feedzone " << fz::version << " plug: " << fz::plug::to_string(in.model) << ", "
            << case_file.string() << "\n";
  if (s.open_discharge) {
    const fz::plug::OpenDischarge& od = *s.open_discharge;
    std::printf("  open discharge: theta0 = %.4f deg, G0 = %.4f kg/h, G0/N = %.4f kg/h/rpm (N = %.1f rpm, rho_b(P1) = %.2f kg/m^3)\n",
              od.conveying_angle * rad2deg, od.mass_flow * 3600.0, od.specific_output, in.screw_speed * 60.0,
              in.bulk_density.at(in.pressure_in));
    std::printf("  balance: K = %.5f, M0 = %.5f, B = %.5g m\n", od.coefficients.K, od.coefficients.M0,
                od.coefficients.B);
  }
  std::printf("  solved (%s): G = %.4f kg/h, G/N = %.4f kg/h/rpm, theta_in = %.4f deg, P_in = %.6g Pa, P_out = %.6g Pa, screw torque = %.5g N m\n",
              mode_name(pc.mode).c_str(), s.mass_flow * 3600.0, s.specific_output, s.conveying_angle_in * rad2deg,
              s.pressure_in, s.pressure_out, s.screw_torque);
  std::printf("  %10s %14s %10s %12s %10s\n", "l [m]", "P [Pa]", "theta[deg]", "v_ax [m/s]", "rho_b");
  const std::size_t n = s.profile.size(), stride = n > 11 ? (n - 1) / 10 : 1;
  for (std::size_t i = 0; i < n; i += stride) {
    const auto& p = s.profile[i];
    std::printf("  %10.4f %14.6g %10.4f %12.5g %10.3f\n", p.position, p.pressure, p.conveying_angle * rad2deg,
                p.axial_velocity, p.bulk_density);
  }
  for (const std::string& w : s.warnings) std::cerr << "warning: " << w << "\n";

  OutputDir out(out_dir, force);
  try {
    Summary sum;
    sum.set("feedzone_version", fz::version);
    sum.set("model", fz::plug::to_string(in.model));
    sum.set("mode", mode_name(pc.mode));
    sum.set("case_file", case_file.string());
    sum.set("mass_flow_kg_per_h", s.mass_flow * 3600.0);
    sum.set("specific_output_kg_per_h_per_rpm", s.specific_output);
    sum.set("conveying_angle_deg", s.conveying_angle_in * rad2deg);
    sum.set("pressure_in_Pa", s.pressure_in);
    sum.set("pressure_out_Pa", s.pressure_out);
    sum.set("screw_torque_N_m", s.screw_torque);
    sum.set("screw_speed_rpm", in.screw_speed * 60.0);
    sum.set("flow_area", in.geometry.flow_area == fz::plug::FlowArea::annulus ? "annulus" : "channel");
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
  std::cout << "  wrote " << out_dir.string() << "/{summary.json, profile.csv, profile.h5, pressure.png}\n";
  return 0;
}

}  // namespace

int run_plug_command(const std::filesystem::path& case_file, const std::filesystem::path& out_dir, bool force,
                     const std::vector<std::string>& overrides) {
  try {
    return run(case_file, out_dir, force, overrides);
  } catch (const fz::plug::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const fz::coupling::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const fz::plug::SolverError& e) {
    std::cerr << "error: " << e.what() << " (flag " << e.flag() << ", l = " << e.position() << " m)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace fz::coupling
