// The plug-onset detector (transition_detector.hpp): profile checks, the per-bin criteria, the
// sustained-run rule per window, and the combination of windows into one location and
// uncertainty (half a bin width and the window spread, in quadrature).
#include "coupling/transition/transition_detector.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace fz::coupling {

namespace {

[[noreturn]] void fail(const std::string& message) {
  throw std::invalid_argument("transition detector: " + message);
}

void check_window(const AxialProfile& w, const AxialProfile& first, std::size_t index,
                  const TransitionCriteria& c) {
  const std::string name = w.label.empty() ? fmt::format("window {}", index) : w.label;
  const std::size_t n = w.x.size();
  if (n == 0) fail(name + ": the profile has no bins");
  auto same = [&](const std::vector<double>& v, const char* field, bool optional) {
    if (optional && v.empty()) return;
    if (v.size() != n)
      fail(fmt::format("{}: {} has {} entries, x has {}", name, field, v.size(), n));
  };
  same(w.width, "width", false);
  same(w.packing, "packing", false);
  same(w.coordination, "coordination", false);
  same(w.pressure, "pressure", true);
  same(w.fluctuation, "fluctuation", true);
  same(w.backbone_coordination, "backbone_coordination", true);
  same(w.axial_stress, "axial_stress", true);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(w.x[i]) || (i > 0 && !(w.x[i] > w.x[i - 1])))
      fail(fmt::format("{}: bin centres must be finite and strictly increasing (x[{}] = {})", name,
                       i, w.x[i]));
    if (!(w.width[i] > 0) || !std::isfinite(w.width[i]))
      fail(fmt::format("{}: width[{}] = {} m must be > 0", name, i, w.width[i]));
  }
  if (c.min_pressure && w.pressure.empty())
    fail(name + ": the stress criterion (min_pressure) needs the pressure profile");
  if (c.max_fluctuation && w.fluctuation.empty())
    fail(name + ": the fluctuation criterion (max_fluctuation) needs the fluctuation profile");
  if (c.backbone && w.backbone_coordination.empty())
    fail(name + ": the backbone coordination criterion needs the backbone coordination profile");
  if ((c.min_axial_stress || c.stress_rises) && w.axial_stress.empty())
    fail(name + ": the axial stress criterion (min_axial_stress, stress_rises) needs the axial "
                "stress profile");
  if (&w != &first) {
    if (w.x.size() != first.x.size()) fail(name + ": windows must share the bins (bin count)");
    for (std::size_t i = 0; i < n; ++i)
      if (std::abs(w.x[i] - first.x[i]) > 1e-9 * std::max(1.0, std::abs(first.x[i])) ||
          std::abs(w.width[i] - first.width[i]) > 1e-9 * first.width[i])
        fail(fmt::format("{}: windows must share the bins (bin {} differs)", name, i));
  }
}

// Every comparison is written so that NaN fails.
const std::vector<double>& coordination_of(const AxialProfile& w, const TransitionCriteria& c) {
  return c.backbone ? w.backbone_coordination : w.coordination;
}

bool passes(const AxialProfile& w, std::size_t i, const TransitionCriteria& c) {
  if (!(w.packing[i] >= c.packing_threshold())) return false;
  if (!(coordination_of(w, c)[i] >= c.min_coordination)) return false;
  if (c.min_axial_stress && !(w.axial_stress[i] >= *c.min_axial_stress)) return false;
  if (c.min_pressure && !(w.pressure[i] >= *c.min_pressure)) return false;
  if (c.max_fluctuation && !(w.fluctuation[i] <= *c.max_fluctuation)) return false;
  return true;
}

// The least-squares slope of the axial stress against x over bins [a, b) (> 0: rises downstream).
// NaN-free by construction: every bin of a passing run has a finite stress when the stress is
// a criterion; otherwise a NaN bin makes the slope NaN, which does not count as rising.
double stress_slope(const AxialProfile& w, std::size_t a, std::size_t b) {
  if (b - a < 2) return 0;
  double mx = 0, my = 0;
  for (std::size_t i = a; i < b; ++i) mx += w.x[i], my += w.axial_stress[i];
  mx /= static_cast<double>(b - a), my /= static_cast<double>(b - a);
  double sxy = 0, sxx = 0;
  for (std::size_t i = a; i < b; ++i)
    sxy += (w.x[i] - mx) * (w.axial_stress[i] - my), sxx += (w.x[i] - mx) * (w.x[i] - mx);
  return sxy / sxx;
}

// The first bin of the onset's run (TransitionCriteria::Onset), if any: passing runs at least
// `sustain` long; persistent takes the last of them if it reaches within `sustain` of the end.
std::optional<std::size_t> onset_bin(const AxialProfile& w, const TransitionCriteria& c,
                                     double sustain) {
  const std::size_t n = w.x.size();
  const double enough = sustain * (1 - 1e-12);  // bins that add up to the length exactly count
  std::optional<std::size_t> last;
  double last_end = 0;
  for (std::size_t i = 0; i < n;) {
    if (!passes(w, i, c)) {
      ++i;
      continue;
    }
    const std::size_t start = i;
    double run = 0;
    while (i < n && passes(w, i, c)) run += w.width[i++];
    if (run < enough) continue;
    if (c.stress_rises && !(stress_slope(w, start, i) > 0)) continue;
    if (c.onset == TransitionCriteria::Onset::first) return start;
    last = start, last_end = w.x[i - 1] + 0.5 * w.width[i - 1];
  }
  if (!last) return std::nullopt;
  const double end = c.domain_end ? *c.domain_end : w.x[n - 1] + 0.5 * w.width[n - 1];
  return last_end >= end - enough ? last : std::nullopt;
}

}  // namespace

void TransitionCriteria::validate() const {
  if (!(min_packing > 0 && min_packing < 0.7405))
    fail(fmt::format("min_packing = {} must be in (0, 0.7405) (0.7405 = densest sphere packing)",
                     min_packing));
  if (!(min_coordination >= 0 && min_coordination <= 12))
    fail(fmt::format("min_coordination = {} must be in [0, 12] (12 = kissing number)",
                     min_coordination));
  if (min_pressure && !(*min_pressure >= 0 && std::isfinite(*min_pressure)))
    fail(fmt::format("min_pressure = {} Pa must be >= 0", *min_pressure));
  if (reference_packing && !(*reference_packing > 0 && *reference_packing < 0.7405))
    fail(fmt::format("reference_packing = {} must be in (0, 0.7405)", *reference_packing));
  if (!(min_fill_fraction > 0 && min_fill_fraction <= 1))
    fail(fmt::format("min_fill_fraction = {} must be in (0, 1]", min_fill_fraction));
  if (min_axial_stress && !(*min_axial_stress >= 0 && std::isfinite(*min_axial_stress)))
    fail(fmt::format("min_axial_stress = {} Pa must be >= 0", *min_axial_stress));
  if (max_fluctuation && !(*max_fluctuation > 0 && std::isfinite(*max_fluctuation)))
    fail(fmt::format("max_fluctuation = {} must be > 0", *max_fluctuation));
  if (!std::isfinite(sustain_length)) fail("sustain_length must be finite");
  if (domain_end && !std::isfinite(*domain_end)) fail("domain_end must be finite");
}

TransitionResult detect_transition(const std::vector<AxialProfile>& windows,
                                   const TransitionCriteria& criteria, const ChannelScale& scale) {
  criteria.validate();
  if (windows.empty()) fail("no averaging windows given");
  if (!(scale.barrel_diameter > 0)) fail("barrel diameter must be > 0");
  if (!(scale.lead > 0)) fail("lead must be > 0");
  if (criteria.windows_required > windows.size())
    fail(fmt::format("windows_required = {} exceeds the {} windows given",
                     criteria.windows_required, windows.size()));
  for (std::size_t k = 0; k < windows.size(); ++k)
    check_window(windows[k], windows.front(), k, criteria);

  TransitionResult r;
  r.windows = windows.size();
  r.sustain_length = criteria.sustain_length > 0 ? criteria.sustain_length : 0.5 * scale.lead;
  r.packing_threshold = criteria.packing_threshold();
  const AxialProfile& bins = windows.front();
  const std::size_t n = bins.x.size();

  // Maxima on the window-mean profile.
  r.max_packing = -std::numeric_limits<double>::infinity();
  r.max_coordination = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    double phi = 0, z = 0;
    int nphi = 0, nz = 0;
    for (const auto& w : windows) {
      if (std::isfinite(w.packing[i])) phi += w.packing[i], ++nphi;
      const double zi = coordination_of(w, criteria)[i];
      if (std::isfinite(zi)) z += zi, ++nz;
    }
    if (nphi && phi / nphi > r.max_packing) r.max_packing = phi / nphi, r.max_packing_x = bins.x[i];
    if (nz && z / nz > r.max_coordination)
      r.max_coordination = z / nz, r.max_coordination_x = bins.x[i];
  }
  if (!std::isfinite(r.max_packing)) r.max_packing = 0, r.max_packing_x = bins.x.front();
  if (!std::isfinite(r.max_coordination))
    r.max_coordination = 0, r.max_coordination_x = bins.x.front();

  // Per window.
  double sum = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo, half_bin = 0;
  for (const auto& w : windows) {
    const auto i = onset_bin(w, criteria, r.sustain_length);
    if (!i) {
      r.window_x.emplace_back(std::nullopt);
      continue;
    }
    const double x = w.x[*i];
    r.window_x.emplace_back(x);
    ++r.windows_found;
    sum += x;
    lo = std::min(lo, x), hi = std::max(hi, x);
    half_bin = std::max(half_bin, 0.5 * w.width[*i]);
  }
  const std::size_t required =
      criteria.windows_required == 0 ? windows.size() : criteria.windows_required;
  r.found = r.windows_found >= required && r.windows_found > 0;
  if (r.windows_found > 0) {  // also when not found: where the windows that showed one put it
    r.x = sum / static_cast<double>(r.windows_found);
    r.half_bin = half_bin;
    r.window_spread = 0.5 * (hi - lo);
    r.uncertainty_x = std::hypot(r.half_bin, r.window_spread);
    r.x_over_d = (r.x - scale.x_origin) / scale.barrel_diameter;
    r.turns = (r.x - scale.x_origin) / scale.lead;
    r.uncertainty_x_over_d = r.uncertainty_x / scale.barrel_diameter;
  }
  return r;
}

std::string TransitionResult::describe() const {
  if (found)
    return fmt::format(
        "plug onset at x = {:.4g} m (L/D = {:.3g} +- {:.2g}, {:.3g} turns; {} of {} windows; "
        "half bin {:.3g} m, window spread {:.3g} m)",
        x, x_over_d, uncertainty_x_over_d, turns, windows_found, windows, half_bin, window_spread);
  return fmt::format(
      "none inside the DEM domain ({} of {} windows met the criteria over {:.3g} m; largest "
      "packing {:.4g} at x = {:.4g} m, largest coordination {:.3g} at x = {:.4g} m)",
      windows_found, windows, sustain_length, max_packing, max_packing_x, max_coordination,
      max_coordination_x);
}

}  // namespace fz::coupling
