// Reading and writing pellet state files (see pellet_files.hpp). Both readers go line by line and
// name the line of the first problem; nothing is added to a system here.
#include "app/scene/pellet_files.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include "app/config/case.hpp"

namespace fz::coupling {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void bad(const fs::path& file, std::size_t line, const std::string& what) {
  throw InputError({fmt::format("{}:{}: {}", file.string(), line, what)});
}

std::string trim(std::string_view s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string_view::npos) return {};
  const auto b = s.find_last_not_of(" \t\r");
  return std::string(s.substr(a, b - a + 1));
}

// Whitespace-separated words of a line, a trailing "# comment" removed.
std::vector<std::string> words(const std::string& line) {
  std::istringstream ss(line.substr(0, line.find('#')));
  std::vector<std::string> out;
  for (std::string w; ss >> w;) out.push_back(w);
  return out;
}

// A finite double, or an InputError naming the line and the column.
double number(const std::string& text, const fs::path& file, std::size_t line,
              std::string_view column) {
  const std::string t = trim(text);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size())
    bad(file, line, fmt::format("{} = '{}' is not a number", column, t));
  if (!std::isfinite(v) || errno == ERANGE)
    bad(file, line, fmt::format("{} = {} is not a finite number", column, t));
  return v;
}

std::uint64_t whole(const std::string& text, const fs::path& file, std::size_t line,
                    std::string_view column) {
  const std::string t = trim(text);
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(t.c_str(), &end, 10);
  if (t.empty() || t[0] == '-' || end != t.c_str() + t.size() || errno == ERANGE)
    bad(file, line, fmt::format("{} = '{}' is not a non-negative integer", column, t));
  return v;
}

void check_size(const PelletRecord& p, const fs::path& file) {
  if (!(p.diameter > 0)) bad(file, p.line, fmt::format("diameter {} is not positive", p.diameter));
  if (!(p.density > 0)) bad(file, p.line, fmt::format("density {} is not positive", p.density));
}

std::ifstream open(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError({fmt::format("{}: cannot open the pellet file", file.string())});
  return in;
}

// ---- LIGGGHTS / LAMMPS data file, atom_style granular ----

bool is_section(const std::vector<std::string>& w) {
  static const char* known[] = {"Atoms",     "Velocities", "Masses",     "Bonds", "Angles",
                                "Dihedrals", "Impropers",  "Ellipsoids", "Lines", "Triangles",
                                "Bodies",    "Pair",       "PairIJ",     "Bond",  "Angle"};
  if (w.empty()) return false;
  return std::any_of(std::begin(known), std::end(known), [&](const char* k) { return w[0] == k; });
}

PelletTable read_liggghts(const fs::path& file) {
  std::ifstream in = open(file);
  PelletTable t;
  t.file = file;
  std::string line;
  std::size_t n = 0;
  std::getline(in, line);  // the title line, always skipped by read_data
  n = 1;
  std::optional<std::uint64_t> atoms;
  std::size_t atoms_line = 0;
  PelletBox box;
  int box_axes = 0;
  std::vector<std::string> w;
  bool have_section = false;
  // The next non-blank line's words into w (false at the end of the file); have_section tells
  // whether it is a section keyword.
  auto next = [&]() {
    while (std::getline(in, line)) {
      ++n;
      w = words(line);
      if (w.empty()) continue;
      have_section = is_section(w);
      return true;
    }
    have_section = false;
    return false;
  };
  // Header: up to the first section keyword.
  while (next() && !have_section) {
    if (w.size() == 2 && w[1] == "atoms") {
      atoms = whole(w[0], file, n, "atoms");
      atoms_line = n;
    } else if (w.size() == 4 && (w[2] == "xlo" || w[2] == "ylo" || w[2] == "zlo")) {
      const int k = w[2][0] - 'x';
      box.lo[k] = number(w[0], file, n, w[2]);
      box.hi[k] = number(w[1], file, n, w[3]);
      ++box_axes;
    }
    // Other header lines (atom types, xy xz yz, extra keywords) do not concern pellets.
  }
  if (!atoms) bad(file, n, "no 'N atoms' line in the header of the data file");
  if (box_axes == 3) t.box = box;
  std::unordered_map<std::uint64_t, std::size_t> index;
  bool had_atoms = false;
  while (have_section) {
    const std::string name = w[0];
    const std::size_t header_line = n;
    std::size_t rows = 0;
    const bool atoms_section = name == "Atoms", velocities = name == "Velocities";
    if (!atoms_section && !velocities && name != "Masses")
      bad(file, n,
          fmt::format("section '{}' is not read (atom_style granular files have Atoms and "
                      "Velocities)",
                      name));
    if (atoms_section) had_atoms = true;
    while (next() && !have_section) {
      ++rows;
      if (atoms_section) {
        if (w.size() != 7 && w.size() != 10)
          bad(file, n,
              fmt::format("Atoms line has {} columns; atom_style granular has 7 "
                          "(atom-ID atom-type diameter density x y z) or 10 (and the "
                          "image flags ix iy iz)",
                          w.size()));
        PelletRecord p;
        p.line = n;
        p.id = whole(w[0], file, n, "atom-ID");
        whole(w[1], file, n, "atom-type");
        p.diameter = number(w[2], file, n, "diameter");
        p.density = number(w[3], file, n, "density");
        p.x = dem::Vec3(number(w[4], file, n, "x"), number(w[5], file, n, "y"),
                        number(w[6], file, n, "z"));
        if (w.size() == 10 && t.box) {  // unwrap by the image flags
          for (int k = 0; k < 3; ++k) {
            const double img = number(w[7 + k], file, n, "image flag");
            p.x[k] += img * (t.box->hi[k] - t.box->lo[k]);
          }
        }
        check_size(p, file);
        if (!index.emplace(p.id, t.pellets.size()).second)
          bad(file, n,
              fmt::format("atom-ID {} appears twice (first on line {})", p.id,
                          t.pellets[index[p.id]].line));
        t.pellets.push_back(p);
      } else if (velocities) {
        if (w.size() != 7)
          bad(file, n,
              fmt::format("Velocities line has {} columns; atom_style granular has 7 "
                          "(atom-ID vx vy vz wx wy wz)",
                          w.size()));
        const std::uint64_t id = whole(w[0], file, n, "atom-ID");
        auto it = index.find(id);
        if (it == index.end())
          bad(file, n,
              fmt::format("Velocities for atom-ID {}, which the Atoms section (before "
                          "it) does not have",
                          id));
        auto& p = t.pellets[it->second];
        p.v = dem::Vec3(number(w[1], file, n, "vx"), number(w[2], file, n, "vy"),
                        number(w[3], file, n, "vz"));
        p.w = dem::Vec3(number(w[4], file, n, "wx"), number(w[5], file, n, "wy"),
                        number(w[6], file, n, "wz"));
      }
    }
    if ((atoms_section || velocities) && rows != *atoms)
      bad(file, header_line,
          fmt::format("{} section has {} lines, the header (line {}) says {} atoms", name, rows,
                      atoms_line, *atoms));
  }
  if (!had_atoms) bad(file, n, "no Atoms section");
  return t;
}

// ---- CSV ----

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// Canonical column name of a header cell ("omega_x" and "ωx" are wx; "diameter" is d; ...).
std::string canonical(std::string h) {
  std::transform(h.begin(), h.end(), h.begin(), [](unsigned char c) { return std::tolower(c); });
  static const std::map<std::string, std::string> alias = {
      {"ωx", "wx"},      {"ωy", "wy"},      {"ωz", "wz"},       {"omegax", "wx"},
      {"omegay", "wy"},  {"omegaz", "wz"},  {"omega_x", "wx"},  {"omega_y", "wy"},
      {"omega_z", "wz"}, {"diameter", "d"}, {"density", "rho"}, {"ρ", "rho"}};
  // A unit in brackets or parentheses is allowed: "x [m]", "rho (kg/m^3)".
  const auto u = h.find_first_of("[(");
  if (u != std::string::npos) h = trim(h.substr(0, u));
  auto it = alias.find(h);
  return it == alias.end() ? h : it->second;
}

constexpr const char* kCsvColumns[] = {"id", "x",  "y",  "z",  "vx", "vy",
                                       "vz", "wx", "wy", "wz", "d",  "rho"};

PelletTable read_csv(const fs::path& file) {
  std::ifstream in = open(file);
  PelletTable t;
  t.file = file;
  std::string line;
  std::size_t n = 0;
  std::vector<int> col(12, -1);
  std::size_t ncols = 0;
  bool header = false;
  std::unordered_map<std::uint64_t, std::size_t> index;
  while (std::getline(in, line)) {
    ++n;
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    const auto cells = split_csv(s);
    if (!header) {
      header = true;
      ncols = cells.size();
      for (std::size_t k = 0; k < cells.size(); ++k) {
        const std::string c = canonical(cells[k]);
        for (int j = 0; j < 12; ++j)
          if (c == kCsvColumns[j]) {
            if (col[j] >= 0) bad(file, n, fmt::format("column '{}' appears twice", kCsvColumns[j]));
            col[j] = static_cast<int>(k);
          }
      }
      std::vector<std::string> missing;
      for (int j = 0; j < 12; ++j)
        if (col[j] < 0) missing.emplace_back(kCsvColumns[j]);
      if (!missing.empty())
        bad(file, n,
            fmt::format("the header lacks the column(s) {}; a pellet CSV has id, x, y, z, "
                        "vx, vy, vz, wx, wy, wz, d, rho (SI units)",
                        fmt::format("{}", fmt::join(missing, ", "))));
      continue;
    }
    if (cells.size() != ncols)
      bad(file, n,
          fmt::format("{} values, the header (columns id, x, ..., rho) has {}", cells.size(),
                      ncols));
    PelletRecord p;
    p.line = n;
    auto val = [&](int j) { return number(cells[col[j]], file, n, kCsvColumns[j]); };
    p.id = whole(cells[col[0]], file, n, "id");
    p.x = dem::Vec3(val(1), val(2), val(3));
    p.v = dem::Vec3(val(4), val(5), val(6));
    p.w = dem::Vec3(val(7), val(8), val(9));
    p.diameter = val(10);
    p.density = val(11);
    check_size(p, file);
    if (!index.emplace(p.id, t.pellets.size()).second)
      bad(file, n,
          fmt::format("id {} appears twice (first on line {})", p.id, t.pellets[index[p.id]].line));
    t.pellets.push_back(p);
  }
  if (!header) bad(file, std::max<std::size_t>(n, 1), "empty: no header line");
  if (t.pellets.empty()) bad(file, n, "no pellet rows after the header");
  return t;
}

std::string g17(double v) { return fmt::format("{:.17g}", v); }

}  // namespace

double PelletRecord::mass() const {
  return density * std::numbers::pi / 6 * diameter * diameter * diameter;
}

std::optional<PelletFormat> parse_pellet_format(std::string_view name) {
  if (name == "liggghts") return PelletFormat::Liggghts;
  if (name == "csv") return PelletFormat::Csv;
  return std::nullopt;
}

const char* format_name(PelletFormat f) { return f == PelletFormat::Csv ? "csv" : "liggghts"; }

PelletTable read_pellet_file(const fs::path& file, PelletFormat format) {
  return format == PelletFormat::Csv ? read_csv(file) : read_liggghts(file);
}

void write_pellet_file(const fs::path& file, PelletFormat format, const PelletTable& t) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", file.string()));
  if (format == PelletFormat::Csv) {
    out << "id,x,y,z,vx,vy,vz,wx,wy,wz,d,rho\n";
    for (const auto& p : t.pellets)
      out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", p.id, g17(p.x.x()), g17(p.x.y()),
                         g17(p.x.z()), g17(p.v.x()), g17(p.v.y()), g17(p.v.z()), g17(p.w.x()),
                         g17(p.w.y()), g17(p.w.z()), g17(p.diameter), g17(p.density));
  } else {
    PelletBox box;
    if (t.box) {
      box = *t.box;
    } else if (!t.pellets.empty()) {
      box.lo = box.hi = t.pellets.front().x;
      double dmax = 0;
      for (const auto& p : t.pellets) {
        box.lo = box.lo.cwiseMin(p.x);
        box.hi = box.hi.cwiseMax(p.x);
        dmax = std::max(dmax, p.diameter);
      }
      box.lo.array() -= dmax;
      box.hi.array() += dmax;
    }
    out << "LIGGGHTS data file (atom_style granular), written by feedzone export\n\n";
    out << t.pellets.size() << " atoms\n1 atom types\n\n";
    const char* ax[] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
      out << fmt::format("{} {} {}lo {}hi\n", g17(box.lo[k]), g17(box.hi[k]), ax[k], ax[k]);
    out << "\nAtoms # granular\n\n";
    for (const auto& p : t.pellets)
      out << fmt::format("{} 1 {} {} {} {} {}\n", p.id, g17(p.diameter), g17(p.density),
                         g17(p.x.x()), g17(p.x.y()), g17(p.x.z()));
    out << "\nVelocities\n\n";
    for (const auto& p : t.pellets)
      out << fmt::format("{} {} {} {} {} {} {}\n", p.id, g17(p.v.x()), g17(p.v.y()), g17(p.v.z()),
                         g17(p.w.x()), g17(p.w.y()), g17(p.w.z()));
  }
  out.flush();
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", file.string()));
}

}  // namespace fz::coupling
