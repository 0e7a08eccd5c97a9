// The generic results writer (see results_file.hpp): HDF5 through the C API, every id in an
// h5::Handle, one dataset per column in the default (oldest compatible) object format so that any
// h5py, ParaView or HDF5 tool reads it.
#include "app/output/results_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <functional>
#include <numeric>
#include <set>

#include "app/output/hdf5_handle.hpp"
#include "app/version.hpp"

namespace fz::coupling {

namespace fs = std::filesystem;

std::size_t Column::size() const {
  switch (kind) {
    case Kind::real:
      return values.size();
    case Kind::integer:
      return integers.size();
    case Kind::text:
      return strings.size();
  }
  return 0;
}

Column Column::real(std::string name, std::string unit, std::string doc, std::vector<double> v,
                    std::vector<std::size_t> shape) {
  Column c;
  c.name = std::move(name);
  c.unit = std::move(unit);
  c.doc = std::move(doc);
  c.values = std::move(v);
  c.shape = std::move(shape);
  return c;
}

Column Column::integer(std::string name, std::string unit, std::string doc,
                       std::vector<std::int64_t> v, std::vector<std::size_t> shape) {
  Column c;
  c.kind = Kind::integer;
  c.name = std::move(name);
  c.unit = std::move(unit);
  c.doc = std::move(doc);
  c.integers = std::move(v);
  c.shape = std::move(shape);
  return c;
}

Column Column::text(std::string name, std::string doc, std::vector<std::string> v) {
  Column c;
  c.kind = Kind::text;
  c.name = std::move(name);
  c.doc = std::move(doc);
  c.strings = std::move(v);
  return c;
}

namespace {

class Writer {
 public:
  explicit Writer(fs::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw ResultsError(fmt::format("{}: cannot write the results: {}", file_.string(), what));
  }

  template <class T>
  void attr(hid_t loc, const std::string& name, const T& value) const {
    if (!h5::write_attr(loc, name.c_str(), value)) fail(fmt::format("attribute {}", name));
  }

  // The group of a table, created with its missing parents; the root for "/" or "".
  h5::Group group(hid_t root, const std::string& path) const {
    std::string p = path;
    while (!p.empty() && p.front() == '/') p.erase(p.begin());
    while (!p.empty() && p.back() == '/') p.pop_back();
    if (p.empty()) {
      h5::Group g(H5Gopen2(root, "/", H5P_DEFAULT));
      if (!g) fail("cannot open the root group");
      return g;
    }
    h5::Plist lcpl(H5Pcreate(H5P_LINK_CREATE));
    H5Pset_create_intermediate_group(lcpl.get(), 1);
    const htri_t there = H5Lexists(root, p.c_str(), H5P_DEFAULT);
    if (there > 0) {
      // A parent created for an earlier table ("profiles" for "profiles/x") may be reused.
      h5::Group g(H5Gopen2(root, p.c_str(), H5P_DEFAULT));
      if (!g) fail(fmt::format("cannot open group {}", p));
      return g;
    }
    h5::Group g(H5Gcreate2(root, p.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT));
    if (!g) fail(fmt::format("cannot create group {}", p));
    return g;
  }

  void column(hid_t loc, const std::string& group, const Column& c) const {
    const std::string where = group.empty() || group == "/" ? c.name : group + "/" + c.name;
    if (c.name.empty() || c.name.find('/') != std::string::npos)
      fail(fmt::format("column name '{}' in {} is empty or has a '/'", c.name, group));
    const std::size_t n = c.size();
    std::vector<hsize_t> dims;
    if (c.shape.empty()) {
      dims.push_back(n);
    } else {
      if (c.kind == Column::Kind::text)
        fail(fmt::format("dataset {}: a text column is one-dimensional", where));
      const std::size_t product =
          std::accumulate(c.shape.begin(), c.shape.end(), std::size_t{1}, std::multiplies<>());
      if (product != n)
        fail(fmt::format("dataset {}: shape {} holds {} values, the column has {}", where,
                         fmt::join(c.shape, "x"), product, n));
      dims.assign(c.shape.begin(), c.shape.end());
    }
    h5::Space space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
    if (!space) fail(fmt::format("dataspace of {}", where));

    if (c.kind == Column::Kind::text) {
      std::size_t len = 1;
      for (const auto& s : c.strings) len = std::max(len, s.size());
      std::vector<char> buf(len * n, '\0');
      for (std::size_t k = 0; k < n; ++k)
        std::memcpy(&buf[k * len], c.strings[k].data(), c.strings[k].size());
      h5::Type t(h5::string_type(len));
      h5::Dataset d(H5Dcreate2(loc, c.name.c_str(), t.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT,
                               H5P_DEFAULT));
      if (!d) fail(fmt::format("cannot create dataset {} (a second column of that name?)", where));
      if (n > 0 && H5Dwrite(d.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
        fail(fmt::format("dataset {}", where));
      attr(d.get(), "unit", c.unit);
      attr(d.get(), "doc", c.doc);
      return;
    }
    const bool real = c.kind == Column::Kind::real;
    h5::Dataset d(H5Dcreate2(loc, c.name.c_str(), real ? H5T_IEEE_F64LE : H5T_STD_I64LE,
                             space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!d) fail(fmt::format("cannot create dataset {} (a second column of that name?)", where));
    if (n > 0) {
      const herr_t rc = real ? H5Dwrite(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                        c.values.data())
                             : H5Dwrite(d.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                        c.integers.data());
      if (rc < 0) fail(fmt::format("dataset {}", where));
    }
    attr(d.get(), "unit", c.unit);
    attr(d.get(), "doc", c.doc);
  }

 private:
  fs::path file_;
};

void fsync_path(const fs::path& p, bool directory) {
  const int fd = ::open(p.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) {
    if (directory) return;  // best effort for the folder entry
    throw ResultsError(
        fmt::format("{}: cannot reopen to sync: {}", p.string(), std::strerror(errno)));
  }
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && !directory)
    throw ResultsError(fmt::format("{}: fsync failed: {}", p.string(), std::strerror(err)));
}

void write_file(const fs::path& tmp, const fs::path& file, const std::vector<Table>& tables) {
  const Writer w(file);
  {
    std::set<std::string> seen;
    for (const auto& t : tables) {
      std::string g = t.group;
      while (!g.empty() && g.front() == '/') g.erase(g.begin());
      while (!g.empty() && g.back() == '/') g.pop_back();
      if (!seen.insert(g).second)
        w.fail(fmt::format("two tables name the group '{}'", g.empty() ? "/" : g));
    }
  }
  const h5::ErrorSilencer quiet;
  h5::File f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!f) w.fail(fmt::format("cannot create {}", tmp.string()));
  const hid_t root = f.get();
  w.attr(root, "format", std::string("feedzone-results"));
  w.attr(root, "format_version", std::int64_t{kResultsFormatVersion});
  w.attr(root, "feedzone_version", std::string(fz::version));
  for (const auto& t : tables) {
    const h5::Group g = w.group(root, t.group);
    for (const auto& [k, v] : t.text) w.attr(g.get(), k, v);
    for (const auto& [k, v] : t.reals) w.attr(g.get(), k, v);
    for (const auto& c : t.columns) w.column(g.get(), t.group, c);
  }
  if (H5Fflush(root, H5F_SCOPE_GLOBAL) < 0) w.fail("flush failed");
  if (!f.reset()) w.fail("close failed");
}

}  // namespace

void commit_file(const fs::path& tmp, const fs::path& file) {
  fsync_path(tmp, false);
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec)
    throw ResultsError(fmt::format("{}: cannot rename {} over it: {}", file.string(),
                                   tmp.filename().string(), ec.message()));
  fsync_path(file.has_parent_path() ? file.parent_path() : fs::path("."), true);
}

void write_results(const fs::path& file, const std::vector<Table>& tables) {
  fs::path tmp = file;
  tmp += ".tmp";
  H5dont_atexit();  // as for checkpoints (checkpoint.cpp): no library clean-up at exit
  try {
    write_file(tmp, file, tables);
    commit_file(tmp, file);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

}  // namespace fz::coupling
