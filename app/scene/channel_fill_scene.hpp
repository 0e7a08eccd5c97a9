// The initial pellets of a screw channel without a hopper (a periodic section, a closed screw),
// as [fill] states: random placement of particles.count pellets, or the lattice fill to a degree
// of fill, a packing fraction or a count, settled under gravity with the screw at rest, after
// which the clock starts again at t = 0. Returns what the summary reports under "initial_fill".
#pragma once
#include "app/config/case.hpp"
#include "app/output/summary.hpp"
#include "dem/engine/system.hpp"
#include "dem/sources/channel_packing.hpp"

namespace fz::coupling {

struct ExtruderScene;

// Fills the channel of the case's screw (walls already in sys, at rest during the settle).
// Throws InputError when the target does not fit.
Summary fill_screw_channel(const Case& c, dem::System& sys, ExtruderScene& ex,
                           const dem::ChannelRegion& channel);

}  // namespace fz::coupling
