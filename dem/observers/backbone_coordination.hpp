// The coordination number of the load-bearing network, rattlers left out: a pellet with fewer
// than `min_contacts` load-bearing contacts (F_n > 0; pellets and walls counted alike) carries no
// load and is removed, together with its contacts, and the count is repeated until every pellet
// left has at least `min_contacts` contacts (removing a rattler can make its neighbour one).
// Walls are never removed. The mean over the pellets left is the backbone coordination z* of
// Agnolin & Roux, PRE 76 (2007) 061302 (z* ~ 4.5 for frictional spheres at mu ~ 0.3 under
// isotropic compression); the plug criterion (docs/coupling.md §1) compares a bin's mean with
// it. Walls count because a bed in a shallow screw channel carries its load through them.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/engine/contact_record.hpp"

namespace fz::dem {

struct BackboneCoordination {
  std::vector<std::uint8_t> in_backbone;  // per particle index: 1 if not a rattler
  std::vector<std::uint16_t> contacts;    // per particle: contacts with backbone pellets + walls
                                          // (0 for a rattler)
  std::size_t rattlers = 0;
  double mean = 0;  // mean of `contacts` over the backbone pellets (0 when none is left)
};

// n: the particles of the record's step. Contacts with F_n <= 0 do not count.
BackboneCoordination backbone_coordination(std::size_t n, const ContactRecord& record,
                                           int min_contacts = 2);

}  // namespace fz::dem
