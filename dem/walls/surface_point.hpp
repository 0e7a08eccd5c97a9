// What a wall answers for a query point: the closest point of its surface, as a signed gap, the
// outward normal there and which face (patch) it lies on. Walls are geometry only; the contact law
// turns the gap into a force.
#pragma once
#include "dem/core/vec3.hpp"

namespace fz::dem {

struct SurfacePoint {
  Real gap = 0;   // signed distance centre -> surface [m]; > 0 on the open (particle) side
  Vec3 normal{};  // unit normal at the closest point, pointing from the wall into the open side
  int patch = 0;  // face of the wall the point lies on: keys the contact history
};

}  // namespace fz::dem
