// The channel criteria's reference packing for a case (docs/coupling.md §1.2): the inputs of the
// confined compression (coupling/transition/reference_packing.hpp) read from the case's screw,
// barrel, pellets, contact law and [coupling] keys, and the choice of the value the detector
// uses: coupling.reference_packing when the case gives it, else the measured one (from the cache
// when an earlier run measured the same inputs). The default axial-stress threshold follows
// from it: ten times the gravity stress of the full channel, 10 phi_ref rho_s g H.
#pragma once
#include <optional>
#include <string>

#include "app/config/case.hpp"
#include "app/output/summary.hpp"
#include "coupling/transition/reference_packing.hpp"
#include "coupling/transition/transition_detector.hpp"

namespace fz::coupling {

// The compression's inputs. Its time step is its own, a twentieth of the stiffest contact's
// duration for the smallest pellet pair (whatever run.dt is); rolling resistance is not applied;
// the seed is 1 (the section's packing varies by less than 0.015 with the seed; tested).
ReferencePackingInputs reference_packing_inputs(const Case& c);

struct ReferenceChoice {
  double packing = 0;
  std::string source;  // "case" (coupling.reference_packing), "computed", "cache" or "run"
  std::string key;     // the compression's cache key (empty for "case")
  std::optional<ReferencePacking> measured;
};

// Fills criteria.reference_packing and, unless the case sets it, criteria.min_axial_stress for
// the channel criteria (coupling.criteria = "channel"; nothing for "bulk"). `stored`: the value
// and key a finished run reported (summary.json coupling.reference_packing), used when the
// inputs' key is the same, so that a re-detection reads the run's own reference.
std::optional<ReferenceChoice> resolve_reference_packing(
    const Case& c, TransitionCriteria& criteria,
    const std::optional<std::pair<double, std::string>>& stored = std::nullopt);

// summary.json coupling.reference_packing and coupling.criteria.
Summary reference_packing_summary(const ReferenceChoice& r, const Case& c);
Summary criteria_summary(const TransitionCriteria& t, const Case& c);

}  // namespace fz::coupling
