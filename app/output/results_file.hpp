// results.h5 and every other feedzone HDF5 results file: a generic writer of named tables. A Table
// is one HDF5 group (e.g. "time_series", "profiles/along_channel") holding one dataset per column;
// every dataset carries the attributes `unit` and `doc`, every group the table's own attributes,
// and the root the attributes format = "feedzone-results", format_version and feedzone_version.
// Writing is atomic: FILE.tmp is written, flushed, fsync'ed and closed, then renamed over FILE,
// so a run killed mid-write leaves the previous FILE (or none), never a torn one.
// The layout of results.h5 itself is documented in docs/results.md.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace fz::coupling {

inline constexpr int kResultsFormatVersion = 1;

struct Column {
  enum class Kind { real, integer, text };
  std::string name, unit, doc;
  std::vector<double> values;  // Kind::real
  std::vector<std::size_t>
      shape;  // empty = 1-D of the column's length; else the product must match
  Kind kind = Kind::real;
  std::vector<std::int64_t> integers;  // Kind::integer (ids, cell connectivity, counts)
  std::vector<std::string> strings;    // Kind::text: fixed-length UTF-8 strings (file names)

  std::size_t size() const;  // the number of elements of the column's kind

  static Column real(std::string name, std::string unit, std::string doc, std::vector<double> v,
                     std::vector<std::size_t> shape = {});
  static Column integer(std::string name, std::string unit, std::string doc,
                        std::vector<std::int64_t> v, std::vector<std::size_t> shape = {});
  static Column text(std::string name, std::string doc, std::vector<std::string> v);
};

struct Table {
  std::string group;  // "time_series", "profiles/along_channel"; "/" (or "") for the root
  std::vector<Column> columns;
  std::map<std::string, std::string> text;  // string attributes of the group
  std::map<std::string, double> reals;      // real attributes of the group (name ends in its unit)
};

// A results file that could not be written; what() names the file and what failed.
struct ResultsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Writes the tables into file atomically (see above). Intermediate groups are created as needed;
// two tables naming the same group, two columns with one name, or a shape whose product differs
// from the column's length is a ResultsError (and the previous file is left untouched).
void write_results(const std::filesystem::path& file, const std::vector<Table>& tables);

// Renames tmp over file after fsync'ing it, then fsyncs the folder (best effort). Shared by the
// writers in app/output/ that replace files atomically. Throws ResultsError.
void commit_file(const std::filesystem::path& tmp, const std::filesystem::path& file);

}  // namespace fz::coupling
