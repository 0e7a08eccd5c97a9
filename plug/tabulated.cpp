// Piecewise-linear tables: construction checks and the allocation-free evaluation.
#include "plug/tabulated.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "plug/errors.hpp"

namespace fz::plug {

Table1D Table1D::constant(double value, std::string name) {
  return Table1D({0.0}, {value}, std::move(name));
}

Table1D::Table1D(std::vector<double> x, std::vector<double> y, std::string name)
    : x_(std::move(x)), y_(std::move(y)), name_(std::move(name)) {
  if (x_.empty() || x_.size() != y_.size()) {
    std::ostringstream m;
    m << name_ << ": table needs the same number (>= 1) of abscissae and values (got " << x_.size()
      << " and " << y_.size() << ")";
    throw InputError(m.str());
  }
  for (std::size_t i = 0; i < x_.size(); ++i) {
    if (!std::isfinite(x_[i]) || !std::isfinite(y_[i])) {
      throw InputError(name_ + ": table entry " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && !(x_[i] > x_[i - 1])) {
      throw InputError(name_ + ": table abscissae must be strictly increasing (entry " +
                       std::to_string(i) + ")");
    }
  }
}

double Table1D::operator()(double x) const noexcept {
  if (x_.size() == 1 || !(x > x_.front())) return y_.front();  // also catches NaN x
  if (x >= x_.back()) return y_.back();
  const auto it = std::upper_bound(x_.begin(), x_.end(), x);
  const std::size_t i = static_cast<std::size_t>(it - x_.begin());
  const double w = (x - x_[i - 1]) / (x_[i] - x_[i - 1]);
  return y_[i - 1] + w * (y_[i] - y_[i - 1]);
}

double Table1D::min_value() const noexcept { return *std::min_element(y_.begin(), y_.end()); }
double Table1D::max_value() const noexcept { return *std::max_element(y_.begin(), y_.end()); }
bool Table1D::is_constant() const noexcept { return min_value() == max_value(); }

void Table1D::require_range(double lo, double hi, const std::string& what) const {
  for (double v : y_) {
    if (!(v >= lo && v <= hi)) {
      std::ostringstream m;
      m << name_ << " = " << v << " violates " << what;
      throw InputError(m.str());
    }
  }
}

void Table1D::require_non_decreasing() const {
  for (std::size_t i = 1; i < y_.size(); ++i) {
    if (y_[i] < y_[i - 1]) {
      throw InputError(name_ + ": values must be non-decreasing (entry " + std::to_string(i) + ")");
    }
  }
}

}  // namespace fz::plug
