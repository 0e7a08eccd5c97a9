// A uniform cell grid over the particles' bounding box, filled by counting sort. It gives the
// neighbour search its candidates and the particle store a locality-friendly order.
#pragma once
#include <cstdint>
#include <vector>

#include "dem/core/vec3.hpp"

namespace fz::dem {

class CellGrid {
 public:
  // Bins the points into cubic cells of edge >= min_cell; the grid is coarsened if it would hold
  // far more cells than points (a sparse, spread-out cloud).
  void build(const std::vector<Vec3>& x, Real min_cell);
  // As above, periodic along x over [x0, x0 + length): the grid spans the period exactly (all x
  // must lie inside it) with at least 3 cells across, and neighbour cells wrap in x.
  void build_periodic_x(const std::vector<Vec3>& x, Real min_cell, Real x0, Real length);
  bool periodic_x() const { return periodic_; }
  // Neighbour cell index along x, wrapped when periodic; -1 when outside a non-periodic grid.
  int wrap_x(int i) const {
    if (periodic_) return (i + n_[0]) % n_[0];
    return (i < 0 || i >= n_[0]) ? -1 : i;
  }

  int nx() const { return n_[0]; }
  int ny() const { return n_[1]; }
  int nz() const { return n_[2]; }
  Real cell_size() const { return h_; }
  std::size_t cell_of(const Vec3& p) const;
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * n_[1] + j) * n_[0] + i;
  }
  void coords(std::size_t c, int& i, int& j, int& k) const;

  // Points of cell c: order()[start(c) .. start(c+1)).
  std::uint32_t start(std::size_t c) const { return start_[c]; }
  const std::vector<std::uint32_t>& order() const { return order_; }
  std::size_t cells() const { return start_.size() - 1; }

 private:
  void fill(const std::vector<Vec3>& x);

  Vec3 lo_ = Vec3::Zero();
  Real h_ = 1;
  Real hx_ = 1;  // cell edge along x (= h_ unless periodic)
  bool periodic_ = false;
  int n_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_{0, 0};
  std::vector<std::uint32_t> order_;
  std::vector<std::uint32_t> cell_;
};

}  // namespace fz::dem
