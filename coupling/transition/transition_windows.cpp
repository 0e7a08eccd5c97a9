// The transition windows (transition_windows.hpp): filling, keeping, reading them for the detector.
#include "coupling/transition/transition_windows.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace fz::coupling {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

std::vector<double> backbone_coordination_of(const dem::ProfileData& d) {
  const auto& b = d.column("backbone").values;
  const auto& bz = d.column("backbone_contacts").values;
  std::vector<double> z(b.size());
  for (std::size_t k = 0; k < b.size(); ++k) z[k] = b[k] > 0 ? bz[k] / b[k] : kNaN;
  return z;
}

std::vector<double> axial_stress_of(const dem::ProfileData& d) {
  const auto& st = d.column("stress").values;
  std::vector<double> sxx(d.bins);
  for (std::size_t k = 0; k < d.bins; ++k) sxx[k] = -st[9 * k];
  return sxx;
}

std::vector<double> mean_over_windows(const std::vector<dem::ProfileData>& ds,
                                      const std::string& name, int comps, int comp) {
  const std::size_t nb = ds.front().bins;
  std::vector<double> m(nb, 0.0);
  for (std::size_t k = 0; k < nb; ++k) {
    double sum = 0;
    std::size_t n = 0;
    for (const auto& d : ds) {
      const double v = d.column(name).values[k * static_cast<std::size_t>(comps) +
                                              static_cast<std::size_t>(comp)];
      if (std::isfinite(v)) {
        sum += v;
        ++n;
      }
    }
    m[k] = n ? sum / static_cast<double>(n) : kNaN;
  }
  return m;
}

TransitionWindows::TransitionWindows(const dem::ChannelProfile& bins,
                                     const TransitionWindowSettings& settings)
    : bins_(bins), settings_(settings) {
  if (settings_.observations_per_window < 1)
    throw std::invalid_argument("transition windows: observations_per_window must be >= 1");
  if (settings_.kept < 1) throw std::invalid_argument("transition windows: kept must be >= 1");
  bins_.reset();
}

TransitionWindow TransitionWindows::fresh(double t, double mass_beyond, double turns) const {
  return TransitionWindow{bins_, t, t, mass_beyond, mass_beyond, turns, turns};
}

void TransitionWindows::observe(const dem::ObservedParticles& obs, double t, double mass_beyond,
                                double turns) {
  if (!filling_) filling_.emplace(fresh(t, mass_beyond, turns));
  filling_->profile.observe(obs);
  filling_->time_last = t;
  filling_->mass_last = mass_beyond;
  filling_->turns_last = turns;
  if (filling_->profile.observations() >= settings_.observations_per_window) {
    complete_.push_back(std::move(*filling_));
    filling_.reset();
    if (complete_.size() > settings_.kept) complete_.erase(complete_.begin());
  }
}

void TransitionWindows::clear() {
  complete_.clear();
  filling_.reset();
}

std::vector<dem::ProfileData> TransitionWindows::results() const {
  std::vector<dem::ProfileData> ds;
  for (const auto& w : complete_) ds.push_back(w.profile.result());
  return ds;
}

std::vector<AxialProfile> TransitionWindows::axial_profiles() const {
  std::vector<AxialProfile> out;
  for (const auto& w : complete_) {
    const auto d = w.profile.result();
    AxialProfile a;
    a.label = fmt::format("turns {:.2f}-{:.2f} (t = {:.4g}-{:.4g} s)", w.turns_first,
                          w.turns_last, w.time_first, w.time_last);
    a.x = d.column("x_centre").values;
    a.width.assign(a.x.size(), settings_.bin_width);
    a.packing = d.column("packing_fraction").values;
    a.coordination = d.column("coordination").values;
    a.pressure = d.column("pressure").values;
    if (settings_.backbone) a.backbone_coordination = backbone_coordination_of(d);
    a.axial_stress = axial_stress_of(d);
    const auto& v = d.column("v_screw_down").values;
    const auto& rms = d.column("v_screw_down_rms").values;
    a.fluctuation.resize(v.size());
    for (std::size_t k = 0; k < v.size(); ++k)
      a.fluctuation[k] = std::abs(v[k]) > 0 ? rms[k] / std::abs(v[k]) : kNaN;
    out.push_back(std::move(a));
  }
  return out;
}

double TransitionWindows::mass_flow() const {
  if (complete_.empty()) return kNaN;
  const auto& a = complete_.front();
  const auto& b = complete_.back();
  const double span = b.time_last - a.time_first;
  return span > 0 ? (b.mass_last - a.mass_first) / span : kNaN;
}

double TransitionWindows::time_first() const {
  return complete_.empty() ? kNaN : complete_.front().time_first;
}

double TransitionWindows::time_last() const {
  return complete_.empty() ? kNaN : complete_.back().time_last;
}

TransitionWindows::BinValues TransitionWindows::mean_at(double x) const {
  BinValues b{0, kNaN, kNaN, kNaN, kNaN};
  if (complete_.empty()) return b;
  const auto ds = results();
  const auto& xc = ds.front().column("x_centre").values;
  if (xc.empty()) return b;
  std::size_t best = 0;
  for (std::size_t k = 1; k < xc.size(); ++k)
    if (std::abs(xc[k] - x) < std::abs(xc[best] - x)) best = k;
  b.bin = best;
  b.x_centre = xc[best];
  b.packing = mean_over_windows(ds, "packing_fraction")[best];
  b.coordination = mean_over_windows(ds, "coordination")[best];
  b.axial_stress = -mean_over_windows(ds, "stress", 9, 0)[best];  // -sigma_xx
  return b;
}

TransitionWindows::State TransitionWindows::save() const {
  auto put = [](const TransitionWindow& w) {
    return WindowState{w.time_first,  w.time_last,  w.mass_first,         w.mass_last,
                       w.turns_first, w.turns_last, w.profile.save_sums()};
  };
  State s;
  for (const auto& w : complete_) s.complete.push_back(put(w));
  if (filling_) s.filling = put(*filling_);
  return s;
}

void TransitionWindows::restore(const State& s) {
  auto take = [&](const WindowState& ws) {
    TransitionWindow w{bins_,         ws.time_first, ws.time_last, ws.mass_first, ws.mass_last,
                       ws.turns_first, ws.turns_last};
    w.profile.load_sums(ws.sums);
    return w;
  };
  std::vector<TransitionWindow> complete;
  for (const auto& ws : s.complete) complete.push_back(take(ws));
  std::optional<TransitionWindow> filling;
  if (s.filling) filling = take(*s.filling);
  complete_ = std::move(complete);
  filling_ = std::move(filling);
}

}  // namespace fz::coupling
