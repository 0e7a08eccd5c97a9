// The Verlet neighbour list in CSR form: for each particle i (a row), the particles j within
// R_i + R_j + skin whose stable id is larger than i's (each pair once, owned by the smaller id, so
// that ownership does not depend on array order). The transposed index lets a second, race-free
// pass add each pair's reaction to j. Rebuilt when a particle has moved more than skin/2.
#pragma once
#include <cstdint>
#include <vector>

#include "dem/core/particles.hpp"
#include "dem/neighbours/cell_grid.hpp"

namespace fz::dem {

class VerletList {
 public:
  // Builds from the current positions; `grid` must have been built on p.x with a cell size of at
  // least 2 max(R) + skin. period > 0: periodic along x with that length (minimum image).
  void build(const Particles& p, const CellGrid& grid, Real skin, Real period = 0);

  // Removes the pairs q with drop[q] != 0 (pairs that may never interact: members of one rigid
  // clump), keeping the order of the rest.
  void drop_pairs(const std::vector<std::uint8_t>& drop);

  // True when some particle has moved more than skin/2 since the last build (or the number of
  // particles changed).
  bool stale(const Particles& p, Real extra_motion = 0) const;

  std::size_t pairs() const { return partner.size(); }
  Real skin() const { return skin_; }
  const std::vector<Vec3>& build_positions() const { return x_build_; }

  std::vector<std::uint32_t> row_start;  // size n + 1
  std::vector<std::uint32_t> partner;    // j for each pair
  std::vector<std::uint32_t> rev_start;  // size n + 1: pairs in which a particle is j
  std::vector<std::uint32_t> rev_pair;   // pair indices, ascending within each particle

 private:
  void build_reverse();
  std::vector<Vec3> x_build_;
  Real skin_ = 0;
};

}  // namespace fz::dem
