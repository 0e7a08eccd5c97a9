// The output folder of a run, under the rule "an existing output folder is never overwritten
// without --force, and earlier results are never lost". The run writes into DIR.partial/;
// commit() renames it to DIR. With force, an old DIR is moved aside and removed only after the
// rename succeeded. On failure the staging folder is kept and the error says where.
#pragma once
#include <exception>
#include <filesystem>
#include <string_view>

namespace fz::coupling {

class OutputDir {
 public:
  // Refuses (InputError) when dir exists and is not empty, or when a staging folder of an earlier
  // failed run exists, unless force. Call before any simulation; touches nothing.
  static void check(const std::filesystem::path& dir, bool force);

  // check(), then creates the empty staging folder dir.partial/ (with force, an old staging
  // folder is removed first).
  OutputDir(std::filesystem::path dir, bool force);

  // For `feedzone run --resume`: adopts the staging folder dir.partial/ of a stopped run with
  // everything in it (its checkpoint above all), creating it only when missing; nothing is
  // refused or removed. commit() and fail() as for a fresh folder.
  struct Resume {};
  OutputDir(std::filesystem::path dir, bool force, Resume);

  const std::filesystem::path& dir() const { return dir_; }          // the final folder
  const std::filesystem::path& staging() const { return staging_; }  // where the run writes now
  std::filesystem::path path(std::string_view name) const { return staging_ / name; }
  bool committed() const { return committed_; }

  // Renames the staging folder to dir(). Throws std::runtime_error (staging kept) on failure.
  void commit();

  // For a catch block around the run: rethrows the current exception, with "; partial results
  // kept in DIR.partial" added when the staging folder holds anything (an empty one is removed).
  [[noreturn]] void fail(const std::exception& e) const;

 private:
  std::filesystem::path dir_;
  std::filesystem::path staging_;
  bool force_ = false;
  bool committed_ = false;
};

std::filesystem::path staging_path(const std::filesystem::path& dir);  // dir + ".partial"

}  // namespace fz::coupling
