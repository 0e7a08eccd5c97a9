// The scene as ParaView opens it: the walls' surfaces, triangulated from their analytic shapes in
// the lab frame at their current angles (walls.vtk), and the pellets as points with radius,
// velocity and id (pellets.vtk). Legacy ASCII VTK, written at the end of a run next to summary.json.
#pragma once
#include <filesystem>

#include "dem/engine/system.hpp"

namespace fz::coupling {

struct Triangles {
  std::vector<dem::Vec3> points;
  std::vector<std::array<int, 3>> cells;
  std::vector<int> wall;  // index of the wall each triangle belongs to
};

// Triangulates every wall that has a bounded surface near the particles (flights, root, barrel,
// hopper walls); infinite planes and cylinders are cut to the particles' bounding box.
Triangles triangulate_walls(const dem::System& sys, int per_turn = 72);

void write_vtk_scene(const std::filesystem::path& folder, const dem::System& sys);

}  // namespace fz::coupling
