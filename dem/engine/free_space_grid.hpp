// The overlap test of random sequential insertion: a hash grid of the spheres already placed that
// answers "is a sphere of radius r at p clear of all of them?", optionally periodic along x (cell
// x index wrapped, minimum-image distances). Shared by the region insertion and the channel fill.
#pragma once
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "dem/core/vec3.hpp"

namespace fz::dem {

class FreeSpaceGrid {
 public:
  // min_cell: at least the largest sphere diameter. period > 0: periodic along x with that length
  // (the cell edge is enlarged to fit a whole number of cells, at least 3, in the period).
  explicit FreeSpaceGrid(Real min_cell, Real period = 0) : h_(min_cell), period_(period) {
    if (period_ > 0) {
      nx_ = static_cast<std::int64_t>(std::floor(period_ / h_));
      if (nx_ < 3) throw std::invalid_argument("insertion: period below three cell edges");
      h_ = period_ / static_cast<Real>(nx_);
    }
  }

  void add(const Vec3& p, Real r) {
    cells_[key(wrap_x(index(p.x())), index(p.y()), index(p.z()))].push_back(
        static_cast<std::uint32_t>(x_.size()));
    x_.push_back(p);
    r_.push_back(r);
  }

  bool free(const Vec3& p, Real r) const {
    const std::int64_t ci = index(p.x()), cj = index(p.y()), ck = index(p.z());
    for (std::int64_t i = ci - 1; i <= ci + 1; ++i)
      for (std::int64_t j = cj - 1; j <= cj + 1; ++j)
        for (std::int64_t k = ck - 1; k <= ck + 1; ++k) {
          const auto it = cells_.find(key(wrap_x(i), j, k));
          if (it == cells_.end()) continue;
          for (auto q : it->second) {
            Vec3 d = x_[q] - p;
            if (period_ > 0) d.x() -= period_ * std::nearbyint(d.x() / period_);
            const Real c = r + r_[q];
            if (d.squaredNorm() < c * c) return false;
          }
        }
    return true;
  }

 private:
  static std::int64_t key(std::int64_t i, std::int64_t j, std::int64_t k) {
    return (i * 73856093) ^ (j * 19349663) ^ (k * 83492791);
  }
  std::int64_t index(Real v) const { return static_cast<std::int64_t>(std::floor(v / h_)); }
  std::int64_t wrap_x(std::int64_t i) const { return nx_ > 0 ? ((i % nx_) + nx_) % nx_ : i; }

  Real h_;
  Real period_;
  std::int64_t nx_ = 0;
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> cells_;
  std::vector<Vec3> x_;
  std::vector<Real> r_;
};

}  // namespace fz::dem
