// Summary: the ordered key -> value object behind summary.json, and its atomic write.
#include "app/output/summary.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>
#include <stdexcept>

namespace fz::coupling {

Summary& Summary::set(const std::string& key, double value) {
  j_[key] = value;
  return *this;
}
Summary& Summary::set(const std::string& key, bool value) {
  j_[key] = value;
  return *this;
}
Summary& Summary::set(const std::string& key, const std::string& value) {
  j_[key] = value;
  return *this;
}
Summary& Summary::set(const std::string& key, const char* value) {
  return set(key, std::string(value));
}
Summary& Summary::set(const std::string& key, const Summary& nested) {
  j_[key] = nested.j_;
  return *this;
}

Summary& Summary::set(const std::string& key, const std::vector<double>& values) {
  j_[key] = values;
  return *this;
}

void Summary::write(const std::filesystem::path& path) const {
  const std::filesystem::path tmp =
      path.string() + fmt::format(".tmp-{}", static_cast<long>(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << dump();
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(fmt::format("cannot write {}", tmp.string()));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(
        fmt::format("cannot rename {} to {}: {}", tmp.string(), path.string(), why));
  }
}

}  // namespace fz::coupling
