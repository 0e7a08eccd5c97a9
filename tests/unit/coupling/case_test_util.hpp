// Helpers for the coupling unit tests: a fresh temporary folder per test, and a small valid case
// file whose line numbers the tests rely on.
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fz::coupling::test {

// A unique, empty folder under the system's temp directory, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("fz_coupling_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" +
             (info ? info->name() : "x"));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

// A minimal valid case. Line numbers (1-based) are used by the tests: 2 duration, 4 count,
// 5 diameter, 6 density, 8 lo, 9 hi, 11 stiffness, 12 restitution, 13 [[walls]], 16 normal.
inline const char* base_case() {
  return "[run]\n"
         "duration = 0.5\n"
         "[particles]\n"
         "count = 10\n"
         "diameter = 0.003\n"
         "density = 945\n"
         "[insert]\n"
         "lo = [0, 0, 0]\n"
         "hi = [0.1, 0.1, 0.1]\n"
         "[contact]\n"
         "stiffness = 375\n"
         "restitution = 0.5\n"
         "[[walls]]\n"
         "type = \"plane\"\n"
         "point = [0, 0, 0]\n"
         "normal = [0, 0, 1]\n";
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

inline std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// base_case() with line n (1-based) replaced; an empty replacement deletes the line.
inline std::string replace_line(int n, const std::string& text) {
  auto lines = lines_of(base_case());
  if (text.empty())
    lines.erase(lines.begin() + (n - 1));
  else
    lines[n - 1] = text;
  return join(lines);
}

// base_case() with a line inserted after line n, so that it becomes line n + 1.
inline std::string insert_after(int n, const std::string& text) {
  auto lines = lines_of(base_case());
  lines.insert(lines.begin() + n, text);
  return join(lines);
}

}  // namespace fz::coupling::test
