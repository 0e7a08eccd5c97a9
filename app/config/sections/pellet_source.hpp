// Where the pellets at the start come from: particles.count (random insertion, the random or
// lattice channel fill, a hopper's feed), a degree of fill or packing fraction of the channel
// ([fill]), or a file ([initial]). Exactly one source may state the initial count; the check is
// run by the sections read last ([insert] for a plain scene, [screw] for the extruder).
#pragma once
#include <string>
#include <vector>

#include "app/config/case.hpp"

namespace fz::coupling {

// Appends "file:line:col: ..." messages to errors.
void check_pellet_source(const Case& c, std::vector<std::string>& errors);
// Clump pellets ([pellet] shape = "clump") come from [insert], [feed] or the lattice [fill]; the
// random fill and [initial] place spheres (pellet.cpp).
void check_clump_placement(const Case& c, std::vector<std::string>& errors);

}  // namespace fz::coupling
