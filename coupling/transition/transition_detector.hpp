// Where the loose pellets of the DEM become a plug: the transition detector. It reads the DEM's
// axial profile along the channel (bins along the screw axis x, averaged over several windows,
// e.g. the last revolutions), applies the plug-onset criteria of docs/coupling.md §1 (the bulk
// ones: packing fraction and mechanical coordination number at the frictional jamming point; or
// the channel ones of §1.1: packing against the channel's own jammed packing, the coordination of
// the load-bearing network with wall contacts, an axial stress above a threshold that rises
// downstream; optionally a stress floor and a rigid-body test on the down-channel velocity),
// requires them to hold over a
// stated length downstream, and reports the location in m, L/D and turns with its uncertainty, or
// that no transition lies inside the DEM domain together with the largest packing and
// coordination reached and where. Pure functions of plain data: no DEM or plug types here.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace fz::coupling {

// One averaging window of the axial profile. All vectors have one entry per bin, bins ordered
// along +x (the conveying direction, docs/extruder-scene.md). An empty bin may hold NaN: it never
// passes. `pressure` and `fluctuation` may be left empty when not measured.
struct AxialProfile {
  std::string label;                // e.g. "revolutions 4-5" (for messages)
  std::vector<double> x;            // bin centres [m], strictly increasing
  std::vector<double> width;        // bin widths along x [m], > 0
  std::vector<double> packing;      // solid (packing) fraction [-]
  std::vector<double> coordination; // mean MECHANICAL coordination number (F_n > 0) [-]
  std::vector<double> pressure;     // mean pressure (or barrel normal stress) [Pa], optional
  std::vector<double> fluctuation;  // std(v_down) / |mean(v_down)| [-], optional
  // Mean coordination of the load-bearing network: contacts with pellets and walls, rattlers
  // (fewer than two contacts, removed repeatedly) left out (dem/observers/backbone_coordination.hpp)
  // [-], optional; the channel criteria read it instead of `coordination`.
  std::vector<double> backbone_coordination;
  std::vector<double> axial_stress;  // -sigma_xx, compression positive [Pa], optional
};

// Plug-onset criteria (docs/coupling.md §1). Defaults:
// - min_packing 0.58: the lower end of Silbert's friction-dependent jamming packing
//   phi_c(mu) ~ 0.58-0.60 at mu ~ 0.3 (Silbert, Soft Matter 6 (2010) 2918), i.e. above random
//   loose packing 0.555 (Onoda & Liniger, PRL 64 (1990) 2727) and below RCP 0.64.
// - min_coordination 4.5: the lower end of Silbert's z_c(mu) ~ 4.5-5 at mu ~ 0.3, stricter than
//   the frictional isostatic bound d + 1 = 4 (the high-friction limit of z_c; Song, Wang &
//   Makse, Nature 453 (2008) 629).
// - min_pressure (off by default): e.g. ten times the gravity stress of a full channel,
//   10 rho_b g H ~ 550 Pa for the seed.
// - max_fluctuation (off by default): e.g. 0.2, a plug moving as a rigid body (the seed's open
//   discharge shows ~10).
// - sustain_length: the criteria must hold in every bin of a contiguous run at least this long
//   along x, starting at the transition bin; <= 0 means half a lead (half a turn, L/2).
// - windows_required: how many windows must show a transition; 0 = all of them.
struct TransitionCriteria {
  // Which passing run marks the onset (each at least sustain_length long):
  // - first: the most upstream one (the rule as first stated: the criteria hold over the
  //   sustain length downstream of the onset);
  // - persistent: the most downstream one, and only if it reaches to within sustain_length of
  //   domain_end: the plug the plug model continues must persist to the DEM's end. A bed packed
  //   under the hopper by its head, which loosens again downstream as the screw draws it out of
  //   the intake, is then not taken for the plug's onset (docs/coupling.md §1).
  enum class Onset { first, persistent };
  Onset onset = Onset::first;
  std::optional<double> domain_end;  // [m], for persistent; unset: the last bin's far edge
  double min_packing = 0.58;
  double min_coordination = 4.5;
  std::optional<double> min_pressure;     // [Pa]
  std::optional<double> max_fluctuation;  // [-]
  double sustain_length = 0;              // [m]; <= 0: lead / 2
  std::size_t windows_required = 0;       // 0 = every window

  // The channel criteria (docs/coupling.md §1.1), each off unless set:
  // - reference_packing phi_ref: the packing test becomes phi >= min_fill_fraction phi_ref (the
  //   channel's own jammed packing, coupling/transition/reference_packing.hpp) instead of
  //   phi >= min_packing;
  // - backbone: the coordination test reads AxialProfile::backbone_coordination (walls counted,
  //   rattlers left out) instead of the mean mechanical coordination;
  // - min_axial_stress: every bin's axial stress -sigma_xx at least this [Pa];
  // - stress_rises: a passing run counts only if its axial stress rises downstream (the
  //   least-squares slope of -sigma_xx against x over the run's bins is > 0).
  std::optional<double> reference_packing;
  double min_fill_fraction = 0.95;
  bool backbone = false;
  std::optional<double> min_axial_stress;  // [Pa]
  bool stress_rises = false;

  // The packing a bin must reach: min_fill_fraction phi_ref, or min_packing without phi_ref.
  double packing_threshold() const {
    return reference_packing ? min_fill_fraction * *reference_packing : min_packing;
  }

  // Throws std::invalid_argument naming the criterion and its physical range.
  void validate() const;
};

struct ChannelScale {
  double barrel_diameter = 0;  // D_b [m], for L/D
  double lead = 0;             // L [m], for turns and the default sustain length
  double x_origin = 0;         // where L/D and turns count from [m] (the drive end: 0)
};

struct TransitionResult {
  bool found = false;
  // Found: the window-mean location, the mean of the per-window locations.
  double x = 0;             // [m]
  double x_over_d = 0;      // (x - x_origin) / D_b
  double turns = 0;         // (x - x_origin) / L
  // Uncertainty: u_x = sqrt(half_bin^2 + spread^2), half_bin half the width of the transition
  // bin, spread half the range of the per-window locations.
  double uncertainty_x = 0;     // [m]
  double uncertainty_x_over_d = 0;
  double half_bin = 0;          // [m]
  double window_spread = 0;     // [m]
  std::size_t windows = 0;      // windows given
  std::size_t windows_found = 0;
  std::vector<std::optional<double>> window_x;  // per-window location [m], nullopt = none
  double sustain_length = 0;    // the length used [m]
  // Always filled, on the window-mean profile (mean over windows per bin, NaN bins skipped):
  double max_packing = 0, max_packing_x = 0;            // [-], [m]
  double max_coordination = 0, max_coordination_x = 0;  // [-], [m]; the criteria's coordination
                                                       // (backbone when TransitionCriteria::backbone)
  double packing_threshold = 0;  // the packing each bin had to reach [-]

  // One line: "plug onset at x = ... m (L/D = ... +- ..., ... turns)" or
  // "none inside the DEM domain (largest packing ... at x = ..., coordination ... at ...)".
  std::string describe() const;
};

// Per-window rule: the transition is the centre of the first bin i of a run of contiguous passing
// bins i..j whose widths add up to at least the sustain length: the first such run (onset first)
// or the last one if it ends within the sustain length of domain_end (onset persistent); a
// passing run cut off by the end of the domain before that length does not count. Windows must share the bins
// (same x and width). Throws std::invalid_argument for malformed profiles (lengths, ordering,
// widths, differing bins) and when a criterion asks for a field a window does not have.
TransitionResult detect_transition(const std::vector<AxialProfile>& windows,
                                   const TransitionCriteria& criteria, const ChannelScale& scale);

}  // namespace fz::coupling
