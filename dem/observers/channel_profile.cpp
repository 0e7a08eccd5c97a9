// Channel profiles: binning, exact and sub-sampled volume splits, accumulation (see the header).
//
// Exact split in layout (a): within one channel s = θ' + const, so the bin surface s = s_e is the
// meridian half-plane at angle Δ = s_e − s_i from the pellet's centre (s_i), whose unit normal
// n = −sin Δ e_r + cos Δ e_θ (pellet frame) puts the centre at n·c = −ρ sin Δ. A sphere of radius
// R < ρ meets only that half of the plane, so its volume beyond the surface (s > s_e) is the cap
// beyond signed distance ρ sin Δ, and the part in [s_e, s_e+1) is the difference of two caps. The
// sphere spans s_i ± asin(R/ρ).
#include "dem/observers/channel_profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace fz::dem {
namespace {
constexpr Real kPi = std::numbers::pi_v<Real>;
constexpr Real kNaN = std::numeric_limits<Real>::quiet_NaN();

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("ChannelProfile: ") + what);
}

// Volume of the sphere (centre at radius rho, down-channel angle 0) with s > delta.
Real beyond_meridian(Real radius, Real rho, Real half_width, Real delta) {
  if (delta >= half_width) return 0;
  if (delta <= -half_width) return sphere_volume(radius);
  return sphere_volume_beyond(radius, rho * std::sin(delta));
}
}  // namespace

const ProfileColumn& ProfileData::column(const std::string& name) const {
  for (const auto& c : columns)
    if (c.name == name) return c;
  throw std::out_of_range("ProfileData: no column '" + name + "'");
}

struct ChannelProfile::Kinematics {
  Real v[6];
};

ChannelProfile::ChannelProfile(const HelicalFrame& frame, const AlongChannelBins& bins,
                               ProfileFields fields)
    : frame_(frame), along_(true), fields_(std::move(fields)), ds_(bins.ds) {
  require(ds_ > 0 && std::isfinite(ds_), "ds must be > 0");
  require(fields_.scalar_names.size() == fields_.scalar_units.size(),
          "scalar_names and scalar_units must have the same length");
  // Every point with x ∈ [x0, x1] has its channel centre line within P/2 of it: s within π/n of
  // [0, s_end].
  const Real pad = kPi / frame_.starts();
  k_first_ = static_cast<long>(std::floor(-pad / ds_));
  const long k_last = static_cast<long>(std::ceil((frame_.s_end() + pad) / ds_));  // exclusive
  const Real W = frame_.channel_width(), b = frame_.helix_b();
  const Real area = 0.5 * (frame_.barrel_radius() * frame_.barrel_radius() -
                           frame_.root_radius() * frame_.root_radius());
  // Clipped axial length of a channel at s: |[b s − W/2, b s + W/2] ∩ [0, x1 − x0]|.
  const Real span = frame_.x1() - frame_.x0();
  auto len = [&](Real s) {
    return std::max<Real>(0, std::min(b * s + W / 2, span) - std::max(b * s - W / 2, Real{0}));
  };
  const Real kinks[4] = {-W / 2 / b, W / 2 / b, (span - W / 2) / b, (span + W / 2) / b};
  for (long k = k_first_; k < k_last; ++k) {
    const Real lo = k * ds_, hi = (k + 1) * ds_;
    std::vector<Real> pts = {lo, hi};
    for (Real t : kinks)
      if (t > lo && t < hi) pts.push_back(t);
    std::sort(pts.begin(), pts.end());
    Real integral = 0;  // of len(s) ds, exact: len is linear between kinks
    for (std::size_t q = 0; q + 1 < pts.size(); ++q)
      integral += 0.5 * (len(pts[q]) + len(pts[q + 1])) * (pts[q + 1] - pts[q]);
    volume_.push_back(frame_.starts() * area * integral);
  }
  // Drop end bins that hold no channel at all.
  while (!volume_.empty() && volume_.back() <= 0) volume_.pop_back();
  std::size_t lead = 0;
  while (lead < volume_.size() && volume_[lead] <= 0) ++lead;
  volume_.erase(volume_.begin(), volume_.begin() + static_cast<long>(lead));
  k_first_ += static_cast<long>(lead);
  allocate();
}

ChannelProfile::ChannelProfile(const HelicalFrame& frame, const AcrossChannelBins& bins,
                               ProfileFields fields)
    : frame_(frame), along_(false), fields_(std::move(fields)), across_(bins) {
  require(bins.ds > 0 && std::isfinite(bins.ds), "ds must be > 0");
  require(bins.n_w >= 1 && bins.n_h >= 1, "n_w and n_h must be >= 1");
  require(fields_.scalar_names.size() == fields_.scalar_units.size(),
          "scalar_names and scalar_units must have the same length");
  ds_ = bins.ds;
  x_window_ = std::isnan(bins.x_position) ? 5 * frame_.barrel_radius() : bins.x_position;
  s_window_ = frame_.s_at_axial(x_window_);
  // The window must lie inside the flighted length, with half a pitch to spare for a lab-fixed
  // window's recentring and the channel's own half-width.
  const Real margin =
      frame_.pitch() / 2 + frame_.helix_b() * ds_ / 2 + (bins.lab_angle ? frame_.pitch() / 2 : 0);
  require(x_window_ - margin >= frame_.x0() && x_window_ + margin <= frame_.x1(),
          "the across-channel window must lie within the flights' axial extent");
  sampling_.emplace(bins.sub_points);
  const Real Rr = frame_.root_radius(), dh = frame_.depth() / bins.n_h;
  const Real dw = frame_.channel_width() / bins.n_w;
  for (int j = 0; j < bins.n_h; ++j) {
    const Real r0 = Rr + j * dh, r1 = Rr + (j + 1) * dh;
    for (int i = 0; i < bins.n_w; ++i)
      volume_.push_back(frame_.starts() * dw * ds_ * 0.5 * (r1 * r1 - r0 * r0));
  }
  allocate();
}

void ChannelProfile::allocate() {
  const std::size_t nb = volume_.size();
  solid_.assign(nb, 0);
  centres_.assign(nb, 0);
  for (int c = 0; c < 6; ++c) {
    sum_v_[c].assign(nb, 0);
    sum_v2_[c].assign(nb, 0);
  }
  sum_scalar_.assign(fields_.scalar_names.size(), std::vector<Real>(nb, 0));
  sum_tensor_.assign(fields_.love_weber ? 9 * nb : 0, 0);
  observations_ = 0;
}

void ChannelProfile::reset() { allocate(); }

std::vector<double> ChannelProfile::save_sums() const {
  std::vector<double> out{static_cast<double>(observations_), s_window_,
                          static_cast<double>(volume_.size())};
  auto put = [&out](const std::vector<Real>& v) { out.insert(out.end(), v.begin(), v.end()); };
  put(solid_);
  put(centres_);
  for (int c = 0; c < 6; ++c) {
    put(sum_v_[c]);
    put(sum_v2_[c]);
  }
  for (const auto& v : sum_scalar_) put(v);
  put(sum_tensor_);
  return out;
}

void ChannelProfile::load_sums(const std::vector<double>& sums) {
  const std::size_t nb = volume_.size();
  const std::size_t want = 3 + nb * (2 + 12 + sum_scalar_.size()) + sum_tensor_.size();
  require(sums.size() == want && sums[2] == static_cast<double>(nb),
          "saved profile sums do not fit this profile's layout");
  observations_ = static_cast<std::size_t>(sums[0]);
  s_window_ = sums[1];
  std::size_t at = 3;
  auto take = [&](std::vector<Real>& v) {
    std::copy(sums.begin() + static_cast<std::ptrdiff_t>(at),
              sums.begin() + static_cast<std::ptrdiff_t>(at + v.size()), v.begin());
    at += v.size();
  };
  take(solid_);
  take(centres_);
  for (int c = 0; c < 6; ++c) {
    take(sum_v_[c]);
    take(sum_v2_[c]);
  }
  for (auto& v : sum_scalar_) take(v);
  take(sum_tensor_);
}

void ChannelProfile::check(const ObservedParticles& p) const {
  const std::size_t n = p.x.size();
  require(p.v.size() == n && p.radius.size() == n, "x, v and radius must have the same size");
  require(p.scalars.size() == fields_.scalar_names.size(),
          "one scalar span per declared scalar field is required");
  for (const auto& s : p.scalars) require(s.size() == n, "a scalar span has the wrong size");
  if (fields_.love_weber)
    require(p.love_weber.size() == n, "love_weber must have one tensor per particle");
}

void ChannelProfile::deposit(std::size_t bin, Real vol, Real frac, const Kinematics& k,
                             const ObservedParticles& p, std::size_t i) {
  solid_[bin] += vol;
  for (int c = 0; c < 6; ++c) {
    sum_v_[c][bin] += vol * k.v[c];
    sum_v2_[c][bin] += vol * k.v[c] * k.v[c];
  }
  for (std::size_t f = 0; f < sum_scalar_.size(); ++f) sum_scalar_[f][bin] += vol * p.scalars[f][i];
  if (fields_.love_weber) {
    const Eigen::Matrix3d& t = p.love_weber[i];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) sum_tensor_[9 * bin + 3 * a + b] += frac * t(a, b);
  }
}

void ChannelProfile::observe(const ObservedParticles& p) {
  check(p);
  if (along_) {
    observe_along(p);
  } else {
    observe_across(p);
  }
  ++observations_;
}

void ChannelProfile::observe_along(const ObservedParticles& p) {
  const long nb = static_cast<long>(volume_.size());
  const Real Rr = frame_.root_radius(), Rb = frame_.barrel_radius();
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const Vec3& c = p.x[i];
    if (c.x() < frame_.x0() || c.x() > frame_.x1()) continue;
    const HelicalPoint h = frame_.locate(c, p.screw_angle);
    if (h.r < Rr || h.r > Rb) continue;
    const Real R = p.radius[i];
    const Real half = std::asin(std::min<Real>(1, R / h.r));  // angular half-width
    const ChannelVelocity cv = frame_.velocity(c, p.v[i], p.omega);
    const Kinematics kin{
        {cv.lab.radial, cv.lab.down, cv.lab.cross, cv.screw.radial, cv.screw.down, cv.screw.cross}};
    const Real vol = sphere_volume(R);
    const long kc = static_cast<long>(std::floor(h.s / ds_)) - k_first_;
    if (kc >= 0 && kc < nb) centres_[kc] += 1;
    const long klo =
        std::max<long>(0, static_cast<long>(std::floor((h.s - half) / ds_)) - k_first_);
    const long khi =
        std::min<long>(nb - 1, static_cast<long>(std::floor((h.s + half) / ds_)) - k_first_);
    for (long k = klo; k <= khi; ++k) {
      const Real lo = (k + k_first_) * ds_ - h.s, hi = lo + ds_;
      const Real part = beyond_meridian(R, h.r, half, lo) - beyond_meridian(R, h.r, half, hi);
      if (part > 0) deposit(static_cast<std::size_t>(k), part, part / vol, kin, p, i);
    }
  }
}

void ChannelProfile::observe_across(const ObservedParticles& p) {
  const int nw = across_.n_w, nh = across_.n_h;
  const Real Rr = frame_.root_radius(), Rb = frame_.barrel_radius(), H = frame_.depth();
  const Real W = frame_.channel_width(), b = frame_.helix_b();
  if (across_.lab_angle) {
    const Real th = *across_.lab_angle, rm = 0.5 * (Rr + Rb);
    s_window_ =
        frame_.locate(Vec3(x_window_, rm * std::cos(th), rm * std::sin(th)), p.screw_angle).s;
  }
  const Real s_lo = s_window_ - ds_ / 2, s_hi = s_window_ + ds_ / 2;
  // Bin of helical coordinates, or −1 outside the window / channel.
  auto bin_of = [&](const HelicalPoint& h) -> long {
    if (h.s < s_lo || h.s >= s_hi || h.xi < 0 || h.xi >= 1 || h.depth < 0 || h.depth >= H)
      return -1;
    const int iw = std::min(nw - 1, static_cast<int>(h.xi * nw));
    const int ih = std::min(nh - 1, static_cast<int>(h.depth / H * nh));
    return static_cast<long>(ih) * nw + iw;
  };
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const Vec3& c = p.x[i];
    const Real R = p.radius[i];
    const HelicalPoint h = frame_.locate(c, p.screw_angle);
    if (h.r - R > Rb || h.r + R < Rr || h.r <= R) continue;
    const Real half = std::asin(R / h.r);
    if (h.s + half < s_lo || h.s - half >= s_hi) continue;
    const ChannelVelocity cv = frame_.velocity(c, p.v[i], p.omega);
    const Kinematics kin{
        {cv.lab.radial, cv.lab.down, cv.lab.cross, cv.screw.radial, cv.screw.down, cv.screw.cross}};
    const Real vol = sphere_volume(R);
    const long bc = bin_of(h);
    if (bc >= 0) centres_[bc] += 1;
    // Whole sphere in the centre's bin? ξ changes by at most R |∇ξ| ≤ R √(1 + b²/(ρ−R)²)/W.
    const Real dxi = R * std::sqrt(1 + b * b / ((h.r - R) * (h.r - R))) / W;
    if (bc >= 0) {
      const Real xi_lo = std::floor(h.xi * nw) / nw, xi_hi = xi_lo + 1.0 / nw;
      const Real d_lo = std::floor(h.depth / H * nh) * H / nh, d_hi = d_lo + H / nh;
      if (h.s - half >= s_lo && h.s + half < s_hi && h.xi - dxi >= xi_lo && h.xi + dxi < xi_hi &&
          h.depth - R >= d_lo && h.depth + R < d_hi) {
        deposit(static_cast<std::size_t>(bc), vol, 1, kin, p, i);
        continue;
      }
    }
    const HelicalBasis e = frame_.basis(c);
    Eigen::Matrix3d axes;
    axes.col(0) = Vec3::UnitX();
    axes.col(1) = e.e_r;
    axes.col(2) = e.e_theta;
    sampling_->for_each(c, R, axes, [&](const Vec3& q, Real w) {
      const long bq = bin_of(frame_.locate(q, p.screw_angle));
      if (bq >= 0) deposit(static_cast<std::size_t>(bq), w, w / vol, kin, p, i);
    });
  }
}

ProfileData ChannelProfile::result() const {
  ProfileData d;
  const std::size_t nb = volume_.size();
  d.layout = along_ ? "along_channel" : "across_channel";
  d.bins = nb;
  d.observations = observations_;
  auto col = [&](std::string name, std::string unit, int comps = 1) -> std::vector<double>& {
    d.columns.push_back(
        {std::move(name), std::move(unit), std::vector<double>(nb * comps, 0), comps});
    return d.columns.back().values;
  };
  const Real nobs = static_cast<Real>(observations_);
  if (along_) {
    std::vector<double> lo(nb), hi(nb), xc(nb), xd(nb), turn(nb), lroot(nb);
    for (std::size_t k = 0; k < nb; ++k) {
      lo[k] = (static_cast<long>(k) + k_first_) * ds_;
      hi[k] = lo[k] + ds_;
      const Real mid = 0.5 * (lo[k] + hi[k]);
      xc[k] = frame_.axial_at_s(mid);
      xd[k] = xc[k] / (2 * frame_.barrel_radius());
      turn[k] = std::floor(mid / (2 * kPi));
      lroot[k] = frame_.down_channel_length(mid, frame_.root_radius());
    }
    col("s_lo", "rad") = lo;
    col("s_hi", "rad") = hi;
    col("x_centre", "m") = xc;
    col("x_over_D", "1") = xd;
    col("turn", "1") = turn;
    col("down_channel_length_root", "m") = lroot;
  } else {
    const int nw = across_.n_w, nh = across_.n_h;
    std::vector<double> xlo(nb), xhi(nb), dlo(nb), dhi(nb);
    for (int j = 0; j < nh; ++j)
      for (int i = 0; i < nw; ++i) {
        const std::size_t k = static_cast<std::size_t>(j) * nw + i;
        xlo[k] = static_cast<double>(i) / nw;
        xhi[k] = static_cast<double>(i + 1) / nw;
        dlo[k] = frame_.depth() * j / nh;
        dhi[k] = frame_.depth() * (j + 1) / nh;
      }
    col("xi_lo", "1") = xlo;
    col("xi_hi", "1") = xhi;
    col("depth_lo", "m") = dlo;
    col("depth_hi", "m") = dhi;
    col("window_s_centre", "rad") = std::vector<double>(nb, s_window_);
    col("window_x_centre", "m") = std::vector<double>(nb, frame_.axial_at_s(s_window_));
  }
  col("volume", "m^3") = volume_;
  {
    std::vector<double>& pf = col("packing_fraction", "1");
    for (std::size_t k = 0; k < nb; ++k) pf[k] = nobs > 0 ? solid_[k] / (volume_[k] * nobs) : kNaN;
  }
  col("solid_volume_sum", "m^3") = solid_;
  col("centre_count_sum", "1") = centres_;
  {
    std::vector<double>& m = col("centres_per_observation", "1");
    for (std::size_t k = 0; k < nb; ++k) m[k] = nobs > 0 ? centres_[k] / nobs : kNaN;
  }
  static const char* const kNames[6] = {"v_lab_radial",   "v_lab_down",   "v_lab_cross",
                                        "v_screw_radial", "v_screw_down", "v_screw_cross"};
  for (int c = 0; c < 6; ++c) {
    std::vector<double> mean(nb), rms(nb);
    for (std::size_t k = 0; k < nb; ++k) {
      if (solid_[k] > 0) {
        mean[k] = sum_v_[c][k] / solid_[k];
        rms[k] = std::sqrt(std::max<Real>(0, sum_v2_[c][k] / solid_[k] - mean[k] * mean[k]));
      } else {
        mean[k] = rms[k] = kNaN;
      }
    }
    col(kNames[c], "m/s") = mean;
    col(std::string(kNames[c]) + "_rms", "m/s") = rms;
  }
  for (std::size_t f = 0; f < sum_scalar_.size(); ++f) {
    std::vector<double>& m = col(fields_.scalar_names[f], fields_.scalar_units[f]);
    for (std::size_t k = 0; k < nb; ++k)
      m[k] = solid_[k] > 0 ? sum_scalar_[f][k] / solid_[k] : kNaN;
  }
  if (fields_.love_weber) {
    col("love_weber_sum", "N m", 9) = sum_tensor_;
    std::vector<double> sig(9 * nb), pr(nb);
    for (std::size_t k = 0; k < nb; ++k) {
      const Real den = volume_[k] * nobs;
      for (int q = 0; q < 9; ++q) sig[9 * k + q] = nobs > 0 ? sum_tensor_[9 * k + q] / den : kNaN;
      pr[k] = -(sig[9 * k] + sig[9 * k + 4] + sig[9 * k + 8]) / 3;
    }
    col("stress", "Pa", 9) = sig;
    col("pressure", "Pa") = pr;
  }
  return d;
}

}  // namespace fz::dem
