// Piecewise-linear tabulated function y(x) of one variable, used for every "constant or table"
// input of the plug model (friction against position or temperature, channel depth H(l), bulk
// density against pressure, temperature along the barrel). A one-point table is a constant.
// Outside the table the end values are held (stated, not extrapolated). Evaluation is noexcept
// and allocation-free so that it can run inside the ODE right-hand side.
#pragma once

#include <string>
#include <vector>

namespace fz::plug {

class Table1D {
 public:
  Table1D() = default;
  // A constant function y = value. `name` is used in error messages.
  static Table1D constant(double value, std::string name);
  // x strictly increasing, both finite, same length >= 1; throws InputError naming `name`.
  Table1D(std::vector<double> x, std::vector<double> y, std::string name);

  double operator()(double x) const noexcept;
  double min_value() const noexcept;
  double max_value() const noexcept;
  bool is_constant() const noexcept;
  // Throws InputError unless every tabulated y lies in [lo, hi] (`what` names the limit).
  void require_range(double lo, double hi, const std::string& what) const;
  // Throws InputError unless y is non-decreasing in x.
  void require_non_decreasing() const;

  const std::vector<double>& x() const noexcept { return x_; }
  const std::vector<double>& y() const noexcept { return y_; }
  const std::string& name() const noexcept { return name_; }

 private:
  std::vector<double> x_{0.0};
  std::vector<double> y_{0.0};
  std::string name_;
};

}  // namespace fz::plug
