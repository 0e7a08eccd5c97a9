// Cross-key checks shared by the plug sections (plug*.cpp): a quantity given either as a constant
// key K or as a table (K_value against exactly one abscissa key such as K_position).
#pragma once
#include <fmt/format.h>

#include <string>
#include <vector>

#include "app/config/case.hpp"

namespace fz::coupling::plug_checks {

// K alone, or K_value with exactly one of the abscissae (same length >= 1, abscissa strictly
// increasing). `section` is where a missing-key message points.
inline void check_constant_or_table(const Case& c, std::vector<std::string>& errors,
                                    const std::string& section, const std::string& key,
                                    const std::vector<std::string>& abscissae) {
  const std::string value_key = key + "_value";
  std::vector<std::string> given_x;
  for (const auto& a : abscissae)
    if (c.has(key + "_" + a)) given_x.push_back(key + "_" + a);
  std::string table_form;
  for (std::size_t i = 0; i < abscissae.size(); ++i)
    table_form += (i ? " or " : "") + key + "_" + abscissae[i];
  const bool constant = c.has(key), table = c.has(value_key);
  if (constant && (table || !given_x.empty())) {
    const std::string other = table ? value_key : given_x.front();
    errors.push_back(
        fmt::format("{}: {} is given together with {} (at {}): give the constant {} "
                    "or the table {} with {}, not both",
                    c.where(key), key, other, c.where(other), key, value_key, table_form));
    return;
  }
  if (!constant && !table && given_x.empty()) {
    errors.push_back(fmt::format("{}: missing {}: give the constant {} or the table {} with {}",
                                 c.where(section), key, key, value_key, table_form));
    return;
  }
  if (constant) return;
  if (!table) {
    errors.push_back(fmt::format("{}: {} is given without {} (the table's values)",
                                 c.where(given_x.front()), given_x.front(), value_key));
    return;
  }
  if (given_x.size() != 1) {
    errors.push_back(fmt::format(
        "{}: {} needs exactly one abscissa, {}{}", c.where(value_key), value_key, table_form,
        given_x.empty() ? "" : fmt::format(" (got {} and {})", given_x[0], given_x[1])));
    return;
  }
  const auto x = c.reals(given_x[0]), y = c.reals(value_key);
  if (x.empty() || x.size() != y.size()) {
    errors.push_back(
        fmt::format("{}: {} has {} entries and {} has {}: they must have the same, "
                    "non-zero length",
                    c.where(value_key), value_key, y.size(), given_x[0], x.size()));
    return;
  }
  for (std::size_t i = 1; i < x.size(); ++i)
    if (!(x[i] > x[i - 1])) {
      errors.push_back(fmt::format("{}: {} must be strictly increasing ({}[{}] = {} follows {})",
                                   c.where(given_x[0]), given_x[0], given_x[0], i, x[i], x[i - 1]));
      return;
    }
}

}  // namespace fz::coupling::plug_checks
