// summary.json: one flat, ordered JSON object of a run's headline figures (version, case hash,
// steps, timings, the particle ledger ...), nested objects only where a group belongs together.
// Written atomically: a temporary file in the same folder, then a rename.
#pragma once
#include <concepts>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fz::coupling {

class Summary {
 public:
  // Sets (or replaces, keeping its place) a key. Keys keep the order they were first set in.
  Summary& set(const std::string& key, double value);
  Summary& set(const std::string& key, bool value);
  Summary& set(const std::string& key, const std::string& value);
  Summary& set(const std::string& key, const char* value);
  Summary& set(const std::string& key, const Summary& nested);  // a nested object, copied
  Summary& set(const std::string& key, const std::vector<double>& values);  // an array (NaN: null)
  template <std::integral T>
  requires(!std::same_as<T, bool>) Summary& set(const std::string& key, T value) {
    j_[key] = static_cast<std::int64_t>(value);
    return *this;
  }
  bool contains(const std::string& key) const { return j_.contains(key); }
  const nlohmann::ordered_json& json() const { return j_; }
  std::string dump() const { return j_.dump(2) + "\n"; }

  // Writes dump() to path atomically (path.tmp-<pid>, then rename). Throws std::runtime_error.
  void write(const std::filesystem::path& path) const;

 private:
  nlohmann::ordered_json j_ = nlohmann::ordered_json::object();
};

}  // namespace fz::coupling
