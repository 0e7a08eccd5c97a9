// The coupling's typed inputs read from a case: the feed-section settings and the plug-onset
// criteria of [coupling], the [back_pressure] zone of the extruder scene, and the plug side of the
// feed-section driver (the hand-off and the boundary pressure over the [plug*] sections). The
// coupling itself (coupling/) takes these values and knows nothing of the case.
#pragma once

#include "coupling/feed_section.hpp"
#include "coupling/handoff/plug_handoff.hpp"
#include "coupling/transition/transition_detector.hpp"
#include "dem/boundaries/back_pressure.hpp"

namespace fz::coupling {

class Case;

// The hand-off from a case: the [plug*] sections (app/config/plug_case.hpp, plug_case_from, with
// the position tables taken in the DEM frame, i.e. shifted to start at the transition),
// section_end = coupling.solids_conveying_length (default plug_geometry.length), bulk density from
// coupling.bulk_density ("dem" or "case"). Refusals are fz::coupling::InputError naming the
// file, line and key (or the interface value) at fault.
HandoffResult solve_handoff(const Case& c, const InterfaceState& s);

// The plug side from a case: hand_off = solve_handoff(case, interface); boundary pressure at the
// DEM's downstream boundary x = dem_boundary_x [m] (screw.length), coupling::boundary_pressure
// with plug.pressure_out as the end pressure when the case has one. The case must outlive the
// side.
PlugSide plug_side_from_case(const Case& c, double dem_boundary_x);

// The [coupling] section's settings (mode, relaxation, tolerances, max iterations).
FeedSectionSettings feed_section_settings(const Case& c);
// The [coupling] section's criteria (thresholds, sustain length, windows required).
TransitionCriteria transition_criteria(const Case& c);
// The [back_pressure] zone for the extruder scene: x_end = screw.length, A from [barrel] and
// [screw] (annulus minus the flights' axial share, axial thickness as the flight converts it),
// zone_length (default 4 particles.diameter), ramp_time, share. The scene adds it with
// sys.add_force_field(fz::dem::as_force_field(zone)), zone = make_shared<BackPressureZone>(
// back_pressure_params(c), sys.time()).
fz::dem::BackPressureParams back_pressure_params(const Case& c);

}  // namespace fz::coupling
