// The channel's hold-up mass, residence time and fill per turn over the averaging window
// (definitions: hold_up.hpp).
#include "app/observe/hold_up.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fz::coupling {

double mean_residence_time(double hold_up_kg, double output_kg_per_h) noexcept {
  if (!(std::isfinite(hold_up_kg) && std::isfinite(output_kg_per_h) && hold_up_kg > 0 &&
        output_kg_per_h > 0))
    return std::numeric_limits<double>::quiet_NaN();
  return hold_up_kg / (output_kg_per_h / 3600.0);  // Little's law, M / G
}

HoldUpMeter::HoldUpMeter(double barrel_radius, double x0, double x1, std::size_t turns)
    : Rb_(barrel_radius), x0_(x0), x1_(x1), fill_(turns, 0.0) {}

void HoldUpMeter::observe(std::span<const fz::dem::Vec3> x, std::span<const double> mass,
                          std::span<const double> packing_by_turn) {
  double m = 0, all = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    all += mass[i];
    const double r2 = x[i].y() * x[i].y() + x[i].z() * x[i].z();
    if (x[i].x() >= x0_ && x[i].x() <= x1_ && r2 <= Rb_ * Rb_) m += mass[i];
  }
  mass_ += m;
  domain_mass_ += all;
  for (std::size_t k = 0; k < fill_.size() && k < packing_by_turn.size(); ++k)
    fill_[k] += packing_by_turn[k];
  ++n_;
}

void HoldUpMeter::reset() {
  n_ = 0;
  mass_ = domain_mass_ = 0;
  std::fill(fill_.begin(), fill_.end(), 0.0);
}

double HoldUpMeter::mean_mass() const {
  return n_ ? mass_ / static_cast<double>(n_) : std::numeric_limits<double>::quiet_NaN();
}

double HoldUpMeter::mean_domain_mass() const {
  return n_ ? domain_mass_ / static_cast<double>(n_) : std::numeric_limits<double>::quiet_NaN();
}

std::vector<double> HoldUpMeter::mean_fill_by_turn() const {
  std::vector<double> f(fill_.size(), std::numeric_limits<double>::quiet_NaN());
  if (n_)
    for (std::size_t k = 0; k < f.size(); ++k) f[k] = fill_[k] / static_cast<double>(n_);
  return f;
}

std::vector<double> HoldUpMeter::save_sums() const {
  std::vector<double> s = {static_cast<double>(n_), mass_, domain_mass_};
  s.insert(s.end(), fill_.begin(), fill_.end());
  return s;
}

bool HoldUpMeter::load_sums(const std::vector<double>& s) {
  if (s.size() != 3 + fill_.size()) return false;
  n_ = static_cast<std::size_t>(s[0]);
  mass_ = s[1];
  domain_mass_ = s[2];
  std::copy(s.begin() + 3, s.end(), fill_.begin());
  return true;
}

}  // namespace fz::coupling
