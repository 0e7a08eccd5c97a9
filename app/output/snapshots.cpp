// Snapshot files (see snapshots.hpp): written as results tables through write_results (atomic),
// read back only as far as a resumed run needs to list them (attributes and dataset dimensions).
#include "app/output/snapshots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <regex>

#include "app/output/hdf5_handle.hpp"
#include "app/output/results_file.hpp"
#include "app/output/vtk_scene.hpp"

namespace fz::coupling {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFolder = "snapshots";

std::vector<double> flatten(const std::vector<dem::Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const auto& p : v) out.insert(out.end(), {p.x(), p.y(), p.z()});
  return out;
}

[[noreturn]] void unreadable(const fs::path& file, const std::string& what) {
  throw ResultsError(
      fmt::format("{}: not a readable feedzone snapshot ({}); remove it to continue the run",
                  file.string(), what));
}

double real_attr(hid_t loc, const char* name, const fs::path& file) {
  if (H5Aexists(loc, name) <= 0) unreadable(file, fmt::format("attribute {} missing", name));
  h5::Attr a(H5Aopen(loc, name, H5P_DEFAULT));
  double v = 0;
  if (!a || H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v) < 0)
    unreadable(file, fmt::format("attribute {} unreadable", name));
  return v;
}

// Rows of dataset path (its first dimension); -1 when it does not exist.
long long rows(hid_t f, const char* path, const fs::path& file) {
  if (H5Lexists(f, path, H5P_DEFAULT) <= 0) return -1;  // "pellets" missing: also not there
  h5::Dataset d(H5Dopen2(f, path, H5P_DEFAULT));
  if (!d) unreadable(file, fmt::format("dataset {} cannot be opened", path));
  h5::Space s(H5Dget_space(d.get()));
  hsize_t dims[2] = {0, 0};
  if (H5Sget_simple_extent_ndims(s.get()) < 1 ||
      H5Sget_simple_extent_dims(s.get(), dims, nullptr) < 0)
    unreadable(file, fmt::format("dataset {} has no dimensions", path));
  return static_cast<long long>(dims[0]);
}

bool has_link(hid_t f, const char* group, const char* path) {
  return H5Lexists(f, group, H5P_DEFAULT) > 0 && H5Lexists(f, path, H5P_DEFAULT) > 0;
}

SnapshotEntry read_entry(const fs::path& run_folder, std::size_t index) {
  SnapshotEntry e;
  e.file = snapshot_file_name(index);
  e.index = index;
  const fs::path file = run_folder / e.file;
  const h5::ErrorSilencer quiet;
  h5::File f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f) unreadable(file, "not an HDF5 file");
  e.time_s = real_attr(f.get(), "time_s", file);
  e.step = static_cast<std::uint64_t>(real_attr(f.get(), "step", file));
  const long long n = has_link(f.get(), "pellets", "pellets/position")
                          ? rows(f.get(), "pellets/position", file)
                          : -1;
  const long long np =
      has_link(f.get(), "walls", "walls/points") ? rows(f.get(), "walls/points", file) : -1;
  const long long nc =
      has_link(f.get(), "walls", "walls/cells") ? rows(f.get(), "walls/cells", file) : -1;
  if (n < 0 || np < 0 || nc < 0) unreadable(file, "pellets/position or walls/* missing");
  e.pellets = static_cast<std::size_t>(n);
  e.wall_points = static_cast<std::size_t>(np);
  e.wall_cells = static_cast<std::size_t>(nc);
  e.coordination = has_link(f.get(), "pellets", "pellets/coordination");
  return e;
}

}  // namespace

std::string snapshot_file_name(std::size_t index) {
  return fmt::format("{}/snapshot_{:06d}.h5", kFolder, index);
}

std::vector<SnapshotEntry> read_snapshot_entries(const fs::path& run_folder) {
  std::vector<SnapshotEntry> out;
  const fs::path folder = run_folder / kFolder;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return out;
  static const std::regex name(R"(snapshot_(\d{6,})\.h5)");
  std::vector<std::size_t> indices;
  for (const auto& de : fs::directory_iterator(folder)) {
    std::smatch m;
    const std::string fname = de.path().filename().string();
    if (de.is_regular_file() && std::regex_match(fname, m, name))
      indices.push_back(static_cast<std::size_t>(std::stoull(m[1].str())));
  }
  std::sort(indices.begin(), indices.end());
  for (std::size_t k : indices) out.push_back(read_entry(run_folder, k));
  return out;
}

SnapshotWriter::SnapshotWriter(fs::path run_folder) : run_folder_(std::move(run_folder)) {
  const fs::path folder = run_folder_ / kFolder;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec)
    throw ResultsError(
        fmt::format("{}: cannot create the snapshot folder: {}", folder.string(), ec.message()));
  for (const auto& de : fs::directory_iterator(folder))
    if (de.path().extension() == ".tmp") fs::remove(de.path(), ec);
  entries_ = read_snapshot_entries(run_folder_);
  next_index_ = entries_.empty() ? 0 : entries_.back().index + 1;
}

std::string SnapshotWriter::write(const dem::System& sys, std::span<const double> coordination) {
  const auto& p = sys.particles();
  const std::size_t n = p.size();
  if (!coordination.empty() && coordination.size() != n)
    throw ResultsError(fmt::format("snapshot at t = {} s: {} coordination values for {} pellets",
                                   sys.time(), coordination.size(), n));
  SnapshotEntry e;
  e.index = next_index_;
  e.file = snapshot_file_name(e.index);
  e.time_s = sys.time();
  e.step = sys.steps();
  e.pellets = n;
  e.coordination = !coordination.empty();

  Table root{"/",
             {},
             {{"kind", "feedzone snapshot"}},
             {{"time_s", e.time_s},
              {"step", static_cast<double>(e.step)},
              {"snapshot_index", static_cast<double>(e.index)}}};

  Table pellets{"pellets", {}, {}, {{"count", static_cast<double>(n)}}};
  pellets.columns.push_back(Column::real(
      "position", "m", "pellet centre, lab frame (x along the screw axis)", flatten(p.x), {n, 3}));
  pellets.columns.push_back(
      Column::real("velocity", "m/s", "pellet velocity, lab frame", flatten(p.v), {n, 3}));
  pellets.columns.push_back(Column::real(
      "angular_velocity", "rad/s", "pellet angular velocity, lab frame", flatten(p.w), {n, 3}));
  pellets.columns.push_back(Column::real("radius", "m", "pellet radius", p.radius));
  pellets.columns.push_back(Column::integer("id", "", "stable pellet id (not the array index)",
                                            std::vector<std::int64_t>(p.id.begin(), p.id.end())));
  if (e.coordination)
    pellets.columns.push_back(Column::real(
        "coordination", "", "contacts with a positive normal force (pellets and walls)",
        std::vector<double>(coordination.begin(), coordination.end())));

  const Triangles t = triangulate_walls(sys);
  e.wall_points = t.points.size();
  e.wall_cells = t.cells.size();
  std::vector<std::int64_t> cells;
  cells.reserve(3 * t.cells.size());
  for (const auto& c : t.cells) cells.insert(cells.end(), {c[0], c[1], c[2]});
  std::vector<std::string> names;
  for (const auto& w : sys.walls()) names.push_back(w.name);
  Table walls{"walls", {}, {}, {{"count", static_cast<double>(names.size())}}};
  walls.columns.push_back(Column::real(
      "points", "m", "triangle vertices of the walls at their current angles, lab frame",
      flatten(t.points), {t.points.size(), 3}));
  walls.columns.push_back(Column::integer("cells", "", "vertex indices (0-based) of each triangle",
                                          std::move(cells), {t.cells.size(), 3}));
  walls.columns.push_back(Column::integer("wall", "", "index of the wall of each triangle (names)",
                                          std::vector<std::int64_t>(t.wall.begin(), t.wall.end())));
  walls.columns.push_back(Column::text("names", "wall names, by wall index", std::move(names)));

  write_results(run_folder_ / e.file, {root, pellets, walls});
  entries_.push_back(e);
  ++next_index_;
  return e.file;
}

void SnapshotWriter::discard_after(std::uint64_t step) {
  std::error_code ec;
  while (!entries_.empty() && entries_.back().step > step) {
    fs::remove(run_folder_ / entries_.back().file, ec);
    entries_.pop_back();
  }
  // Entries are in index order and steps increase with the index, so the rest are all earlier.
  next_index_ = entries_.empty() ? 0 : entries_.back().index + 1;
}

}  // namespace fz::coupling
