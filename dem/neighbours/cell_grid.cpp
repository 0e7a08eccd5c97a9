// Cell grid construction by counting sort.
#include "dem/neighbours/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fz::dem {

void CellGrid::build(const std::vector<Vec3>& x, Real min_cell) {
  const std::size_t n = x.size();
  Vec3 lo = Vec3::Constant(0), hi = Vec3::Constant(0);
  if (n > 0) {
    lo = hi = x[0];
    for (const auto& p : x) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  h_ = min_cell;
  const double max_cells = 8.0 * static_cast<double>(n) + 64.0;
  for (;;) {
    double total = 1;
    for (int d = 0; d < 3; ++d) {
      n_[d] = std::max(1, static_cast<int>(std::floor((hi[d] - lo[d]) / h_)) + 1);
      total *= n_[d];
    }
    if (total <= max_cells) break;
    h_ *= 1.5;
  }
  lo_ = lo;
  hx_ = h_;
  periodic_ = false;
  fill(x);
}

void CellGrid::build_periodic_x(const std::vector<Vec3>& x, Real min_cell, Real x0, Real length) {
  build(x, min_cell);  // y, z extent and cell size as usual
  n_[0] = static_cast<int>(std::floor(length / h_));
  if (n_[0] < 3)
    throw std::invalid_argument("periodic length must hold at least 3 neighbour cells");
  hx_ = length / n_[0];
  lo_.x() = x0;
  periodic_ = true;
  fill(x);
}

void CellGrid::fill(const std::vector<Vec3>& x) {
  const std::size_t n = x.size();
  const std::size_t nc = static_cast<std::size_t>(n_[0]) * n_[1] * n_[2];
  start_.assign(nc + 1, 0);
  cell_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    cell_[k] = static_cast<std::uint32_t>(cell_of(x[k]));
    ++start_[cell_[k] + 1];
  }
  for (std::size_t c = 0; c < nc; ++c) start_[c + 1] += start_[c];
  order_.resize(n);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t k = 0; k < n; ++k) order_[fill[cell_[k]]++] = static_cast<std::uint32_t>(k);
}

std::size_t CellGrid::cell_of(const Vec3& p) const {
  int c[3];
  c[0] = std::clamp(static_cast<int>(std::floor((p[0] - lo_[0]) / hx_)), 0, n_[0] - 1);
  for (int d = 1; d < 3; ++d)
    c[d] = std::clamp(static_cast<int>((p[d] - lo_[d]) / h_), 0, n_[d] - 1);
  return index(c[0], c[1], c[2]);
}

void CellGrid::coords(std::size_t c, int& i, int& j, int& k) const {
  i = static_cast<int>(c % n_[0]);
  j = static_cast<int>((c / n_[0]) % n_[1]);
  k = static_cast<int>(c / (static_cast<std::size_t>(n_[0]) * n_[1]));
}

}  // namespace fz::dem
