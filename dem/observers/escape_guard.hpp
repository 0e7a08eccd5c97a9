// The escape guard: counts pellets whose centre lies inside a wall (the barrel's metal, the screw
// root, a flight, behind a hopper wall) by more than a fraction of their radius, i.e. pellets that
// have leaked through a wall. It reads the state only, at the intervals its caller chooses. The
// test uses each shape's signed closest() gap: maybe_within() is an unsigned-distance reject and
// would pass over a centre deep inside.
#pragma once
#include <cstdint>
#include <string>
#include <unordered_set>
#include <vector>

#include "dem/engine/system.hpp"

namespace fz::dem {

struct Escape {
  std::string wall;      // name of the wall the pellet is inside
  ParticleId id = 0;
  Real time = 0;         // [s] when it was found
  std::uint64_t step = 0;
  Vec3 x = Vec3::Zero();  // its centre then [m]
  Real depth = 0;         // how far inside [m]
};

class EscapeGuard {
 public:
  // walls: indices into sys.walls() to guard; tolerance: fraction of the radius.
  EscapeGuard(std::vector<std::size_t> walls, Real tolerance);

  // Checks every pellet against every guarded wall; returns how many pellets were found escaped
  // for the first time.
  std::size_t check(const System& sys);

  std::size_t count() const { return ids_.size(); }  // distinct pellets ever found escaped
  const std::vector<Escape>& first_escapes() const { return first_; }  // up to 10, in order
  std::uint64_t checks() const { return checks_; }

 private:
  std::vector<std::size_t> walls_;
  Real tol_;
  std::unordered_set<ParticleId> ids_;
  std::vector<Escape> first_;
  std::uint64_t checks_ = 0;
};

}  // namespace fz::dem
