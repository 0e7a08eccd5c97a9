// summary.json's `bed` block for a run without a screw whose pellets lie in a vertical cylinder on
// a floor (cases/pour.toml): the bed's bulk density, packing and surface slope, the figures a user
// compares with a bench pour to calibrate the rolling friction (docs/contact-laws.md); or the
// `heap` block of a heap poured onto a floor.
#pragma once
#include "app/output/summary.hpp"
#include "dem/engine/system.hpp"

namespace fz::coupling {

// Adds `bed` to s when the scene has such a bed (dem/observers/poured_bed.hpp); else `heap` when
// its pellets lie on a floor with no cylinder round them (dem/observers/heap_profile.hpp: the
// angle of repose, cases/repose.toml); else nothing.
void report_poured_bed(const dem::System& sys, Summary& s);

}  // namespace fz::coupling
