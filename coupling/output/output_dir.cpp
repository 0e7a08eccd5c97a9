// OutputDir: staging folder, commit by rename, nothing earlier lost (see output_dir.hpp).
#include "coupling/output/output_dir.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <stdexcept>

#include "coupling/case/case.hpp"

namespace fz::coupling {

namespace fs = std::filesystem;

static bool is_nonempty(const fs::path& p) {
  std::error_code ec;
  if (!fs::exists(p, ec)) return false;
  if (!fs::is_directory(p, ec)) return true;
  return !fs::is_empty(p, ec);
}

fs::path staging_path(const fs::path& dir) {
  fs::path d = dir;
  if (!d.has_filename()) d = d.parent_path();  // "results/x/" -> "results/x"
  return d.string() + ".partial";
}

void OutputDir::check(const fs::path& dir, bool force) {
  if (force) return;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError({fmt::format(
        "{}: the output path exists and is not a folder; choose another --out", dir.string())});
  if (is_nonempty(dir))
    throw InputError(
        {fmt::format("{}: the output folder exists and is not empty; use --force to replace it "
                     "or --out to choose another",
                     dir.string())});
  if (is_nonempty(staging_path(dir)))
    throw InputError(
        {fmt::format("{}: the partial results of an earlier run are there; move them away or use "
                     "--force to discard them",
                     staging_path(dir).string())});
}

OutputDir::OutputDir(fs::path dir, bool force) : dir_(std::move(dir)), force_(force) {
  if (!dir_.has_filename()) dir_ = dir_.parent_path();
  staging_ = staging_path(dir_);
  check(dir_, force_);
  std::error_code ec;
  if (force_ && fs::exists(staging_, ec)) fs::remove_all(staging_);
  if (!staging_.parent_path().empty()) fs::create_directories(staging_.parent_path());
  fs::create_directories(staging_);
}

OutputDir::OutputDir(fs::path dir, bool force, Resume) : dir_(std::move(dir)), force_(force) {
  if (!dir_.has_filename()) dir_ = dir_.parent_path();
  staging_ = staging_path(dir_);
  fs::create_directories(staging_);
}

void OutputDir::commit() {
  if (committed_) return;
  std::error_code ec;
  fs::path aside;
  if (fs::exists(dir_, ec)) {
    if (is_nonempty(dir_) && !force_)
      throw std::runtime_error(
          fmt::format("{} appeared during the run and is not empty; results kept in {}",
                      dir_.string(), staging_.string()));
    if (fs::is_directory(dir_, ec) && fs::is_empty(dir_, ec)) {
      fs::remove(dir_);
    } else {
      aside = dir_.string() + fmt::format(".old-{}", static_cast<long>(::getpid()));
      fs::remove_all(aside, ec);
      fs::rename(dir_, aside, ec);
      if (ec)
        throw std::runtime_error(
            fmt::format("cannot move the old {} aside ({}); results kept in {}", dir_.string(),
                        ec.message(), staging_.string()));
    }
  }
  fs::rename(staging_, dir_, ec);
  if (ec) {
    std::error_code ec2;
    if (!aside.empty()) fs::rename(aside, dir_, ec2);  // put the old results back
    throw std::runtime_error(fmt::format("cannot rename {} to {} ({}); results kept in {}",
                                         staging_.string(), dir_.string(), ec.message(),
                                         staging_.string()));
  }
  committed_ = true;
  if (!aside.empty()) fs::remove_all(aside, ec);  // only now is the old folder dispensable
}

void OutputDir::fail(const std::exception& e) const {
  std::error_code ec;
  if (!committed_ && fs::is_directory(staging_, ec) && fs::is_empty(staging_, ec)) {
    fs::remove(staging_, ec);
    throw;  // nothing written: the error as it was
  }
  const std::string note =
      fmt::format("{}; partial results kept in {}", e.what(), staging_.string());
  if (dynamic_cast<const InputError*>(&e)) throw InputError({note});
  throw std::runtime_error(note);
}

}  // namespace fz::coupling
