// Checkpoint files (see checkpoint.hpp and docs/checkpoint.md): HDF5 through the C API, every id
// in an h5::Handle. Datasets are chunked with the Fletcher-32 checksum filter and the file uses
// the 1.8+ object format (checksummed metadata), so a damaged file is refused, not misread.
#include "app/output/checkpoint.hpp"
#include "app/output/results_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <vector>

#include "app/output/hdf5_handle.hpp"

namespace fz::coupling {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "feedzone-checkpoint";

static_assert(sizeof(dem::Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");

using h5::file_type;
using h5::native_type;
using h5::string_type;

// ---------------------------------------------------------------------------------------------
// Writing. Every failure throws CheckpointError naming what could not be written.

class Writer {
 public:
  explicit Writer(fs::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw CheckpointError(fmt::format("{}: cannot write the checkpoint: {}", file_.string(), what));
  }

  h5::Group group(hid_t loc, const char* name) const {
    h5::Group g(H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!g) fail(fmt::format("cannot create group {}", name));
    return g;
  }

  template <class T>
  void attr(hid_t loc, const char* name, const T& value) const {
    if (!h5::write_attr(loc, name, value)) fail(fmt::format("attribute {}", name));
  }

  // A rows x cols dataset (cols == 0: one-dimensional) of T, with a "units" attribute.
  template <class T>
  void dataset(hid_t loc, const char* name, const T* data, std::size_t rows, std::size_t cols,
               const char* units) const {
    const int rank = cols == 0 ? 1 : 2;
    const hsize_t dims[2] = {rows, cols};
    h5::Space space(H5Screate_simple(rank, dims, nullptr));
    h5::Plist dcpl(H5Pcreate(H5P_DATASET_CREATE));
    const std::size_t row_bytes = sizeof(T) * (cols == 0 ? 1 : cols);
    if (rows > 0 && (cols > 0 || rank == 1)) {
      // About 1 MiB chunks, each with its Fletcher-32 checksum.
      const hsize_t chunk[2] = {std::min<hsize_t>(rows, std::max<hsize_t>(1, (1u << 20) / row_bytes)),
                                cols};
      if (H5Pset_chunk(dcpl.get(), rank, chunk) < 0 || H5Pset_fletcher32(dcpl.get()) < 0)
        fail(fmt::format("chunking of {}", name));
    }
    h5::Dataset d(H5Dcreate2(loc, name, file_type<T>(), space.get(), H5P_DEFAULT, dcpl.get(),
                             H5P_DEFAULT));
    if (!d) fail(fmt::format("cannot create dataset {}", name));
    if (rows * (cols == 0 ? 1 : cols) > 0 &&
        H5Dwrite(d.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
      fail(fmt::format("dataset {}", name));
    attr(d.get(), "units", std::string(units));
  }

  template <class T>
  void vector(hid_t loc, const char* name, const std::vector<T>& v, const char* units) const {
    dataset(loc, name, v.data(), v.size(), 0, units);
  }
  void vec3s(hid_t loc, const char* name, const std::vector<dem::Vec3>& v,
             const char* units) const {
    dataset(loc, name, v.empty() ? nullptr : v.front().data(), v.size(), 3, units);
  }

  // A one-dimensional dataset of fixed-length strings (length of the longest).
  void strings(hid_t loc, const char* name, const std::vector<std::string>& v) const {
    std::size_t len = 1;
    for (const auto& s : v) len = std::max(len, s.size());
    std::vector<char> buf(len * v.size(), '\0');
    for (std::size_t k = 0; k < v.size(); ++k) std::memcpy(&buf[k * len], v[k].data(), v[k].size());
    write_strings(loc, name, len, v.size(), buf.data());
  }

  // A dataset of one (long) string: the resolved case text.
  void text(hid_t loc, const char* name, const std::string& s) const {
    write_strings(loc, name, std::max<std::size_t>(1, s.size()), 1, s.empty() ? "" : s.data());
  }

 private:
  // n fixed-length strings of len bytes each, chunked with the Fletcher-32 checksum.
  void write_strings(hid_t loc, const char* name, std::size_t len, std::size_t n,
                     const char* data) const {
    h5::Type t(string_type(len));
    const hsize_t dims[1] = {n};
    h5::Space space(H5Screate_simple(1, dims, nullptr));
    h5::Plist dcpl(H5Pcreate(H5P_DATASET_CREATE));
    if (n > 0) {
      const hsize_t chunk[1] = {n};
      if (H5Pset_chunk(dcpl.get(), 1, chunk) < 0 || H5Pset_fletcher32(dcpl.get()) < 0)
        fail(fmt::format("chunking of {}", name));
    }
    h5::Dataset d(H5Dcreate2(loc, name, t.get(), space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
    if (!d || (n > 0 && H5Dwrite(d.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
      fail(fmt::format("dataset {}", name));
  }

  fs::path file_;
};

void write_file(const fs::path& tmp, const dem::SystemState& st, const CheckpointMeta& meta) {
  const Writer w(tmp);
  h5::Plist fapl(H5Pcreate(H5P_FILE_ACCESS));
  // 1.10 format: checksummed metadata, including the chunk indexes.
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_LATEST);
  h5::File f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()));
  if (!f) w.fail("cannot create the file");
  const hid_t root = f.get();

  w.attr(root, "format", std::string(kFormat));
  w.attr(root, "format_version", std::int64_t{kCheckpointFormatVersion});
  w.attr(root, "feedzone_version", meta.feedzone_version);
  w.attr(root, "case_path", meta.case_path);
  w.attr(root, "case_hash", meta.case_hash);
  w.attr(root, "law", meta.law);
  w.attr(root, "time_s", st.time);
  w.attr(root, "steps", std::uint64_t{st.steps});
  w.attr(root, "next_id", std::uint64_t{st.next_id});
  w.attr(root, "inserted", std::uint64_t{st.inserted});
  w.attr(root, "discharged", std::uint64_t{st.discharged});
  w.attr(root, "period_crossings", std::int64_t{st.period_crossings});
  w.attr(root, "discharged_mass", st.discharged_mass);
  w.attr(root, "period_crossing_mass", st.period_crossing_mass);
  w.text(root, "case", meta.case_text);

  {
    const h5::Group g = w.group(root, "particles");
    w.vector(g.get(), "id", st.id, "");
    w.vec3s(g.get(), "x", st.x, "m");
    w.vec3s(g.get(), "v", st.v, "m/s");
    w.vec3s(g.get(), "w", st.w, "rad/s");
    w.vec3s(g.get(), "f", st.f, "N");
    w.vec3s(g.get(), "tq", st.tq, "N m");
    w.vector(g.get(), "radius", st.radius, "m");
    w.vector(g.get(), "mass", st.mass, "kg");
    w.vec3s(g.get(), "x_build", st.x_build, "m");
  }
  {
    const h5::Group g = w.group(root, "walls");
    w.vector(g.get(), "angle", st.wall_angle, "rad");
    w.vector(g.get(), "angle_build", st.wall_angle_build, "rad");
  }
  {
    const auto& c = st.contacts;
    const std::size_t nf = c.fields.size();
    const h5::Group g = w.group(root, "contacts");
    w.attr(g.get(), "law", c.law);
    w.strings(g.get(), "fields", c.fields);
    const h5::Group pairs = w.group(g.get(), "pairs");
    w.vector(pairs.get(), "a", c.pair_a, "");
    w.vector(pairs.get(), "b", c.pair_b, "");
    w.dataset(pairs.get(), "values", c.pair_values.data(), c.pair_a.size(), nf, "see fields");
    w.vector(pairs.get(), "touching", c.pair_touching, "");
    const h5::Group walls = w.group(g.get(), "walls");
    w.vector(walls.get(), "wall", c.wall_index, "");
    w.vector(walls.get(), "particle", c.wall_particle, "");
    w.vector(walls.get(), "patch", c.wall_patch, "");
    w.dataset(walls.get(), "values", c.wall_values.data(), c.wall_index.size(), nf, "see fields");
  }
  if (const auto& c = st.clumps; c.size() > 0) {  // rigid clumps (dem/bodies/rigid_clumps.hpp)
    const h5::Group g = w.group(root, "clumps");
    w.vec3s(g.get(), "x", c.x, "m");
    w.vec3s(g.get(), "v", c.v, "m/s");
    w.vec3s(g.get(), "L", c.L, "kg m^2/s");
    w.vec3s(g.get(), "f", c.f, "N");
    w.vec3s(g.get(), "tq", c.tq, "N m");
    std::vector<double> q;
    for (const auto& r : c.q) q.insert(q.end(), {r.w(), r.x(), r.y(), r.z()});
    w.dataset(g.get(), "q", q.data(), c.size(), 4, "w x y z");
    w.vector(g.get(), "mass", c.mass, "kg");
    w.vec3s(g.get(), "inertia", c.inertia, "kg m^2");
    w.vector(g.get(), "first", c.first, "");
    w.vector(g.get(), "member_id", c.member_id, "");
    w.vec3s(g.get(), "member_offset", c.member_offset, "m");
    w.vector(g.get(), "member_shift", c.member_shift, "m");
  }
  {
    const h5::Group g = w.group(root, "generator");
    w.attr(g.get(), "in_use", std::int64_t{meta.rng_in_use ? 1 : 0});
    w.attr(g.get(), "algorithm", std::string("xoshiro256**"));
    w.dataset(g.get(), "state", meta.rng_state.data(), meta.rng_state.size(), 0, "");
  }
  {
    const h5::Group g = w.group(root, "driver");
    for (const auto& [k, v] : meta.reals) w.attr(g.get(), k.c_str(), v);
    for (const auto& [k, v] : meta.integers) w.attr(g.get(), k.c_str(), v);
    for (const auto& [k, v] : meta.strings) w.attr(g.get(), k.c_str(), v);
    const h5::Group arrays = w.group(g.get(), "arrays");
    for (const auto& [k, v] : meta.arrays) w.vector(arrays.get(), k.c_str(), v, "");
  }
  if (H5Fflush(root, H5F_SCOPE_GLOBAL) < 0) w.fail("flush failed");
  if (!f.reset()) w.fail("close failed");
}

// ---------------------------------------------------------------------------------------------
// Reading. Every problem throws CheckpointError "FILE: not a usable checkpoint: WHAT".

class Reader {
 public:
  explicit Reader(fs::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw CheckpointError(
        fmt::format("{}: not a usable feedzone checkpoint: {}", file_.string(), what));
  }

  void exists(hid_t loc, const char* name, const std::string& path, const char* kind) const {
    const htri_t there = H5Lexists(loc, name, H5P_DEFAULT);
    if (there < 0) fail(fmt::format("{} {} cannot be read (damaged metadata)", kind, path));
    if (there == 0) fail(fmt::format("{} {} is missing", kind, path));
  }

  h5::Group group(hid_t loc, const char* name, const std::string& path) const {
    exists(loc, name, path, "group");
    h5::Group g(H5Gopen2(loc, name, H5P_DEFAULT));
    if (!g) fail(fmt::format("group {} cannot be opened (damaged metadata)", path));
    return g;
  }

  h5::Attr open_attr(hid_t loc, const char* name, const std::string& where) const {
    const htri_t there = H5Aexists(loc, name);
    if (there < 0)
      fail(fmt::format("attribute {} of {} cannot be read (damaged metadata)", name, where));
    if (there == 0) fail(fmt::format("attribute {} of {} is missing", name, where));
    h5::Attr a(H5Aopen(loc, name, H5P_DEFAULT));
    if (!a) fail(fmt::format("attribute {} of {} cannot be opened", name, where));
    h5::Space s(H5Aget_space(a.get()));
    if (H5Sget_simple_extent_type(s.get()) != H5S_SCALAR)
      fail(fmt::format("attribute {} of {} is not a scalar", name, where));
    return a;
  }

  template <class T>
  T attr(hid_t loc, const char* name, const std::string& where) const {
    const h5::Attr a = open_attr(loc, name, where);
    h5::Type t(H5Aget_type(a.get()));
    const H5T_class_t cls = H5Tget_class(t.get());
    const bool want_float = std::is_floating_point_v<T>;
    if (cls != (want_float ? H5T_FLOAT : H5T_INTEGER))
      fail(fmt::format("attribute {} of {} is not {}", name, where,
                       want_float ? "a real number" : "an integer"));
    T value{};
    if (H5Aread(a.get(), native_type<T>(), &value) < 0)
      fail(fmt::format("attribute {} of {} cannot be read", name, where));
    return value;
  }

  std::string string_attr(hid_t loc, const char* name, const std::string& where) const {
    const h5::Attr a = open_attr(loc, name, where);
    h5::Type t(H5Aget_type(a.get()));
    if (H5Tget_class(t.get()) != H5T_STRING || H5Tis_variable_str(t.get()) > 0)
      fail(fmt::format("attribute {} of {} is not a fixed-length string", name, where));
    std::string s(H5Tget_size(t.get()), '\0');
    if (H5Aread(a.get(), t.get(), s.data()) < 0)
      fail(fmt::format("attribute {} of {} cannot be read", name, where));
    return s.substr(0, s.find('\0'));
  }

  // Reads a dataset of rank 1 (cols == 0) or rank 2 with the given column count. rows ==
  // kAny accepts any row count, otherwise it must match. Returns the row count.
  static constexpr std::size_t kAny = static_cast<std::size_t>(-1);
  template <class T>
  std::size_t dataset(hid_t loc, const char* name, const std::string& path, std::size_t rows,
                      std::size_t cols, std::vector<T>& out) const {
    exists(loc, name, path, "dataset");
    h5::Dataset d(H5Dopen2(loc, name, H5P_DEFAULT));
    if (!d) fail(fmt::format("dataset {} cannot be opened (damaged metadata)", path));
    h5::Type t(H5Dget_type(d.get()));
    const H5T_class_t want = std::is_floating_point_v<T> ? H5T_FLOAT : H5T_INTEGER;
    if (H5Tget_class(t.get()) != want || H5Tget_size(t.get()) != sizeof(T))
      fail(fmt::format("dataset {} has type class/size {}/{}, expected {}/{}", path,
                       static_cast<int>(H5Tget_class(t.get())), H5Tget_size(t.get()),
                       static_cast<int>(want), sizeof(T)));
    h5::Space s(H5Dget_space(d.get()));
    const int rank = H5Sget_simple_extent_ndims(s.get());
    const int want_rank = cols == 0 ? 1 : 2;
    hsize_t dims[2] = {0, 0};
    if (rank != want_rank || H5Sget_simple_extent_dims(s.get(), dims, nullptr) < 0)
      fail(fmt::format("dataset {} has rank {}, expected {}", path, rank, want_rank));
    if (rows != kAny && dims[0] != rows)
      fail(fmt::format("dataset {} has {} rows, expected {}", path, dims[0], rows));
    if (cols != 0 && dims[1] != cols)
      fail(fmt::format("dataset {} has {} columns, expected {}", path, dims[1], cols));
    const std::size_t n = dims[0] * (cols == 0 ? 1 : cols);
    out.assign(n, T{});
    if (n > 0 && H5Dread(d.get(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
      fail(fmt::format("dataset {} cannot be read (damaged data: checksum or read error)", path));
    return dims[0];
  }

  std::size_t vec3s(hid_t loc, const char* name, const std::string& path, std::size_t rows,
                    std::vector<dem::Vec3>& out) const {
    std::vector<double> flat;
    const std::size_t n = dataset(loc, name, path, rows, 3, flat);
    out.resize(n);
    for (std::size_t k = 0; k < n; ++k) out[k] = dem::Vec3(flat[3 * k], flat[3 * k + 1], flat[3 * k + 2]);
    return n;
  }

  std::vector<std::string> strings(hid_t loc, const char* name, const std::string& path) const {
    exists(loc, name, path, "dataset");
    h5::Dataset d(H5Dopen2(loc, name, H5P_DEFAULT));
    if (!d) fail(fmt::format("dataset {} cannot be opened (damaged metadata)", path));
    h5::Type t(H5Dget_type(d.get()));
    if (H5Tget_class(t.get()) != H5T_STRING || H5Tis_variable_str(t.get()) > 0)
      fail(fmt::format("dataset {} is not of fixed-length strings", path));
    h5::Space s(H5Dget_space(d.get()));
    hsize_t dims[1] = {0};
    if (H5Sget_simple_extent_ndims(s.get()) != 1 ||
        H5Sget_simple_extent_dims(s.get(), dims, nullptr) < 0)
      fail(fmt::format("dataset {} is not one-dimensional", path));
    const std::size_t len = H5Tget_size(t.get());
    std::vector<char> buf(len * dims[0]);
    if (dims[0] > 0 && H5Dread(d.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
      fail(fmt::format("dataset {} cannot be read", path));
    std::vector<std::string> out(dims[0]);
    for (std::size_t k = 0; k < dims[0]; ++k) {
      std::string v(&buf[k * len], len);
      out[k] = v.substr(0, v.find('\0'));
    }
    return out;
  }

  std::string text(hid_t loc, const char* name, const std::string& path) const {
    exists(loc, name, path, "dataset");
    h5::Dataset d(H5Dopen2(loc, name, H5P_DEFAULT));
    if (!d) fail(fmt::format("dataset {} cannot be opened (damaged metadata)", path));
    h5::Type t(H5Dget_type(d.get()));
    h5::Space s(H5Dget_space(d.get()));
    hsize_t dims[1] = {0};
    if (H5Tget_class(t.get()) != H5T_STRING || H5Tis_variable_str(t.get()) > 0 ||
        H5Sget_simple_extent_ndims(s.get()) != 1 ||
        H5Sget_simple_extent_dims(s.get(), dims, nullptr) < 0 || dims[0] != 1)
      fail(fmt::format("dataset {} is not one fixed-length string", path));
    std::string out(H5Tget_size(t.get()), '\0');
    if (H5Dread(d.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
      fail(fmt::format("dataset {} cannot be read (damaged data: checksum or read error)", path));
    return out.substr(0, out.find('\0'));
  }

 private:
  fs::path file_;
};

struct DriverAttrs {
  CheckpointMeta* meta;
  std::string error;
};

herr_t read_driver_attr(hid_t loc, const char* name, const H5A_info_t*, void* op) {
  auto& d = *static_cast<DriverAttrs*>(op);
  h5::Attr a(H5Aopen(loc, name, H5P_DEFAULT));
  h5::Type t(a ? H5Aget_type(a.get()) : H5I_INVALID_HID);
  if (!t) {
    d.error = fmt::format("attribute {} of /driver cannot be opened", name);
    return -1;
  }
  const H5T_class_t cls = H5Tget_class(t.get());
  if (cls == H5T_FLOAT || cls == H5T_INTEGER) {
    double x = 0;
    std::int64_t i = 0;
    const bool real = cls == H5T_FLOAT;
    if (H5Aread(a.get(), real ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, real ? static_cast<void*>(&x)
                                                                          : static_cast<void*>(&i)) < 0) {
      d.error = fmt::format("attribute {} of /driver cannot be read", name);
      return -1;
    }
    if (real)
      d.meta->reals[name] = x;
    else
      d.meta->integers[name] = i;
  } else if (cls == H5T_STRING && H5Tis_variable_str(t.get()) == 0) {
    std::string v(H5Tget_size(t.get()), '\0');
    if (H5Aread(a.get(), t.get(), v.data()) < 0) {
      d.error = fmt::format("attribute {} of /driver cannot be read", name);
      return -1;
    }
    d.meta->strings[name] = v.substr(0, v.find('\0'));
  } else {
    d.error = fmt::format("attribute {} of /driver is not a real, an integer or a string", name);
    return -1;
  }
  return 0;
}

CheckpointData read_file(const fs::path& file) {
  const Reader r(file);
  std::error_code ec;
  if (!fs::exists(file, ec)) throw CheckpointError(fmt::format("{}: no such file", file.string()));
  if (H5Fis_hdf5(file.c_str()) <= 0)
    r.fail("not an HDF5 file (truncated at the start, damaged, or another kind of file)");
  // Strong close: whatever a damaged file left open is closed with it.
  h5::Plist fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  h5::File f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, fapl.get()));
  if (!f) r.fail("the HDF5 file cannot be opened (truncated or damaged)");
  const hid_t root = f.get();

  const std::string format = r.string_attr(root, "format", "/");
  if (format != kFormat) r.fail(fmt::format("/ has format '{}', expected '{}'", format, kFormat));
  const auto version = r.attr<std::int64_t>(root, "format_version", "/");
  if (version < kOldestCheckpointFormatVersion || version > kCheckpointFormatVersion)
    r.fail(fmt::format("format_version {} (this feedzone reads version {})", version,
                       kCheckpointFormatVersion));

  CheckpointData out;
  CheckpointMeta& m = out.meta;
  dem::SystemState& st = out.state;
  m.feedzone_version = r.string_attr(root, "feedzone_version", "/");
  m.case_path = r.string_attr(root, "case_path", "/");
  m.case_hash = r.string_attr(root, "case_hash", "/");
  m.law = r.string_attr(root, "law", "/");
  st.time = r.attr<double>(root, "time_s", "/");
  st.steps = r.attr<std::uint64_t>(root, "steps", "/");
  st.next_id = r.attr<std::uint64_t>(root, "next_id", "/");
  st.inserted = r.attr<std::uint64_t>(root, "inserted", "/");
  st.discharged = r.attr<std::uint64_t>(root, "discharged", "/");
  st.period_crossings = r.attr<std::int64_t>(root, "period_crossings", "/");
  st.discharged_mass = r.attr<double>(root, "discharged_mass", "/");
  st.period_crossing_mass = r.attr<double>(root, "period_crossing_mass", "/");
  m.case_text = r.text(root, "case", "/case");

  {
    const h5::Group g = r.group(root, "particles", "/particles");
    const hid_t p = g.get();
    const std::size_t n = r.dataset(p, "id", "/particles/id", Reader::kAny, 0, st.id);
    r.vec3s(p, "x", "/particles/x", n, st.x);
    r.vec3s(p, "v", "/particles/v", n, st.v);
    r.vec3s(p, "w", "/particles/w", n, st.w);
    r.vec3s(p, "f", "/particles/f", n, st.f);
    r.vec3s(p, "tq", "/particles/tq", n, st.tq);
    r.dataset(p, "radius", "/particles/radius", n, 0, st.radius);
    r.dataset(p, "mass", "/particles/mass", n, 0, st.mass);
    r.vec3s(p, "x_build", "/particles/x_build", n, st.x_build);
    for (std::size_t k = 0; k < n; ++k)
      if (!(st.radius[k] > 0) || !(st.mass[k] > 0) || !std::isfinite(st.mass[k]))
        r.fail(fmt::format("particle {} (row {}) has radius {} m and mass {} kg", st.id[k], k,
                           st.radius[k], st.mass[k]));
    if (st.inserted != n + st.discharged)
      r.fail(fmt::format("the ledger does not balance: {} inserted, {} in the file, {} discharged",
                         st.inserted, n, st.discharged));
    // Ids are unique and below next_id (the id the next pellet gets).
    std::vector<dem::ParticleId> ids(st.id.begin(), st.id.end());
    std::sort(ids.begin(), ids.end());
    if (const auto d = std::adjacent_find(ids.begin(), ids.end()); d != ids.end())
      r.fail(fmt::format("pellet id {} appears more than once in /particles/id", *d));
    if (!ids.empty() && ids.back() >= st.next_id)
      r.fail(fmt::format("pellet id {} is not below next_id = {}", ids.back(), st.next_id));
  }
  if (!(std::isfinite(st.time) && st.time >= 0))
    r.fail(fmt::format("time_s = {} is not a time >= 0", st.time));
  {
    const h5::Group g = r.group(root, "walls", "/walls");
    const std::size_t nw =
        r.dataset(g.get(), "angle", "/walls/angle", Reader::kAny, 0, st.wall_angle);
    r.dataset(g.get(), "angle_build", "/walls/angle_build", nw, 0, st.wall_angle_build);
  }
  {
    auto& c = st.contacts;
    const h5::Group g = r.group(root, "contacts", "/contacts");
    c.law = r.string_attr(g.get(), "law", "/contacts");
    c.fields = r.strings(g.get(), "fields", "/contacts/fields");
    const std::size_t nf = c.fields.size();
    if (nf == 0) r.fail("/contacts/fields is empty");
    const h5::Group pairs = r.group(g.get(), "pairs", "/contacts/pairs");
    const std::size_t np =
        r.dataset(pairs.get(), "a", "/contacts/pairs/a", Reader::kAny, 0, c.pair_a);
    r.dataset(pairs.get(), "b", "/contacts/pairs/b", np, 0, c.pair_b);
    r.dataset(pairs.get(), "values", "/contacts/pairs/values", np, nf, c.pair_values);
    r.dataset(pairs.get(), "touching", "/contacts/pairs/touching", np, 0, c.pair_touching);
    const h5::Group walls = r.group(g.get(), "walls", "/contacts/walls");
    const std::size_t nq =
        r.dataset(walls.get(), "wall", "/contacts/walls/wall", Reader::kAny, 0, c.wall_index);
    r.dataset(walls.get(), "particle", "/contacts/walls/particle", nq, 0, c.wall_particle);
    r.dataset(walls.get(), "patch", "/contacts/walls/patch", nq, 0, c.wall_patch);
    r.dataset(walls.get(), "values", "/contacts/walls/values", nq, nf, c.wall_values);
    for (std::size_t k = 0; k < nq; ++k)
      if (c.wall_index[k] >= st.wall_angle.size())
        r.fail(fmt::format("/contacts/walls/wall[{}] = {} but the file has {} walls", k,
                           c.wall_index[k], st.wall_angle.size()));
  }
  if (H5Lexists(root, "clumps", H5P_DEFAULT) > 0) {
    auto& c = st.clumps;
    const h5::Group g = r.group(root, "clumps", "/clumps");
    const hid_t p = g.get();
    const std::size_t n = r.dataset(p, "mass", "/clumps/mass", Reader::kAny, 0, c.mass);
    r.vec3s(p, "x", "/clumps/x", n, c.x);
    r.vec3s(p, "v", "/clumps/v", n, c.v);
    r.vec3s(p, "L", "/clumps/L", n, c.L);
    r.vec3s(p, "f", "/clumps/f", n, c.f);
    r.vec3s(p, "tq", "/clumps/tq", n, c.tq);
    r.vec3s(p, "inertia", "/clumps/inertia", n, c.inertia);
    std::vector<double> q;
    r.dataset(p, "q", "/clumps/q", n, 4, q);
    c.q.clear();
    for (std::size_t k = 0; k < n; ++k)
      c.q.emplace_back(q[4 * k], q[4 * k + 1], q[4 * k + 2], q[4 * k + 3]);
    r.dataset(p, "first", "/clumps/first", n + 1, 0, c.first);
    const std::size_t m =
        r.dataset(p, "member_id", "/clumps/member_id", Reader::kAny, 0, c.member_id);
    r.vec3s(p, "member_offset", "/clumps/member_offset", m, c.member_offset);
    r.dataset(p, "member_shift", "/clumps/member_shift", m, 0, c.member_shift);
    if (c.first.front() != 0 || c.first.back() != m ||
        !std::is_sorted(c.first.begin(), c.first.end()))
      r.fail("/clumps/first does not index /clumps/member_id");
    for (auto id : c.member_id)
      if (id >= st.next_id) r.fail(fmt::format("clump member id {} is not below next_id", id));
  }
  {
    const h5::Group g = r.group(root, "generator", "/generator");
    m.rng_in_use = r.attr<std::int64_t>(g.get(), "in_use", "/generator") != 0;
    std::vector<std::uint64_t> s;
    r.dataset(g.get(), "state", "/generator/state", 4, 0, s);
    std::copy(s.begin(), s.end(), m.rng_state.begin());
  }
  {
    const h5::Group g = r.group(root, "driver", "/driver");
    DriverAttrs d{&m, {}};
    hsize_t idx = 0;
    if (H5Aiterate2(g.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, read_driver_attr, &d) < 0)
      r.fail(d.error.empty() ? std::string("/driver attributes cannot be read") : d.error);
    if (H5Lexists(g.get(), "arrays", H5P_DEFAULT) > 0) {
      const h5::Group a = r.group(g.get(), "arrays", "/driver/arrays");
      std::vector<std::string> names;
      hsize_t at = 0;
      H5Literate(a.get(), H5_INDEX_NAME, H5_ITER_INC, &at,
                  [](hid_t, const char* name, const H5L_info_t*, void* op) -> herr_t {
                    static_cast<std::vector<std::string>*>(op)->emplace_back(name);
                    return 0;
                  },
                  &names);
      for (const auto& n : names)
        r.dataset(a.get(), n.c_str(), "/driver/arrays/" + n, Reader::kAny, 0, m.arrays[n]);
    }
  }
  return out;
}

}  // namespace

void write_checkpoint(const fs::path& file, const dem::SystemState& state,
                      const CheckpointMeta& meta) {
  const fs::path tmp = file.string() + fmt::format(".tmp-{}", static_cast<long>(::getpid()));
  // A write that fails (a full disk) can leave HDF5 unable to close the file; its clean-up at
  // exit would then retry and crash. Every file is closed here or abandoned with its error, so
  // that clean-up is not needed (effective when this is the first HDF5 call).
  H5dont_atexit();
  const h5::ErrorSilencer quiet;
  try {
    write_file(tmp, state, meta);
    try {
      commit_file(tmp, file);  // fsync, rename over FILE, fsync the folder
    } catch (const ResultsError& e) {
      throw CheckpointError(e.what());
    }
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

CheckpointData read_checkpoint(const fs::path& file) {
  // A damaged file can leave HDF5 unable to close it; then the library's own clean-up at exit
  // prints "infinite loop closing library". Every file feedzone writes is closed explicitly, so
  // that clean-up is not needed: turn it off (effective when this is the first HDF5 call).
  H5dont_atexit();
  const h5::ErrorSilencer quiet;
  return read_file(file);
}

std::string state_hash(const dem::Particles& p) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&h](const void* data, std::size_t bytes) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < bytes; ++k) {
      h ^= b[k];
      h *= 0x100000001b3ull;
    }
  };
  const std::size_t n = p.size();
  if (n > 0) {
    mix(p.id.data(), n * sizeof(dem::ParticleId));
    mix(p.x.data(), n * sizeof(dem::Vec3));
    mix(p.v.data(), n * sizeof(dem::Vec3));
    mix(p.w.data(), n * sizeof(dem::Vec3));
  }
  return fmt::format("{:016x}", h);
}

}  // namespace fz::coupling
