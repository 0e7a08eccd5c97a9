// Escape guard: a signed-gap test of every pellet against every guarded wall.
#include "dem/observers/escape_guard.hpp"

#include "dem/walls/wall.hpp"

namespace fz::dem {

EscapeGuard::EscapeGuard(std::vector<std::size_t> walls, Real tolerance)
    : walls_(std::move(walls)), tol_(tolerance) {}

std::size_t EscapeGuard::check(const System& sys) {
  ++checks_;
  const auto& p = sys.particles();
  const auto& walls = sys.walls();
  std::size_t found = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    for (std::size_t w : walls_) {
      const Real gap = wall_gap(walls[w], p.x[k]);
      if (gap >= -tol_ * p.radius[k]) continue;
      if (ids_.insert(p.id[k]).second) {
        ++found;
        if (first_.size() < 10)
          first_.push_back({walls[w].name, p.id[k], sys.time(), sys.steps(), p.x[k], -gap});
      }
      break;
    }
  }
  return found;
}

}  // namespace fz::dem
