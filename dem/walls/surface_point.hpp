// What a wall answers for a query point: the closest point of its surface, as a signed gap, the
// outward normal there and which face (patch) it lies on. Walls are geometry only; the contact law
// turns the gap into a force.
//
// Walls that bound the region the pellets live in are one-sided: every point behind such a wall
// (on its closed side, at any depth) gets a negative gap and a normal pointing back into the
// region, so a pellet that got behind a wall is pushed back out the way it came, never on through.
// Where two bounding walls meet (the barrel and the hopper throat), a point behind both belongs
// to the nearer one; the other answers `none()`, no contact, so it does not drag the pellet
// towards its own, farther surface.
#pragma once
#include <limits>

#include "dem/core/vec3.hpp"

namespace fz::dem {

struct SurfacePoint {
  Real gap = 0;   // signed distance centre -> surface [m]; > 0 on the open (particle) side
  Vec3 normal{};  // unit normal at the closest point, pointing from the wall into the open side
  int patch = 0;  // face of the wall the point lies on: keys the contact history

  // No contact: the wall leaves this point to another wall (gap = +infinity).
  static SurfacePoint none() { return {std::numeric_limits<Real>::infinity(), Vec3::UnitZ(), 0}; }
  bool is_none() const { return gap == std::numeric_limits<Real>::infinity(); }
};

}  // namespace fz::dem
