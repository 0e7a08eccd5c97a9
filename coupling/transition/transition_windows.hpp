// The transition windows: what the transition detector judges (docs/coupling.md §5).
// Consecutive along-channel profiles of the DEM, each over a fixed number of observations (the
// coupling.window_revolutions turns of a case, counted in whole observations so that a window's
// length does not depend on the rounding of the accumulated rotation), each with the reading of
// the flow section (mass beyond it) at its first and last observation; the last `kept` complete
// ones are kept, oldest first. From them: the profiles the detector reads (AxialProfile), the net
// mass flow over their span, the window-mean values at a bin (what the hand-off carries to the
// plug). The application feeds it one observation at a time inside its averaging window; the
// coupling reads it. A plain value: its state saves and restores as named fields (State).
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "coupling/transition/transition_detector.hpp"
#include "dem/observers/channel_profile.hpp"

namespace fz::coupling {

// One transition window: the along-channel profile over its observations, and the flow
// section's reading (mass beyond it, dem/observers/section_flow.hpp) at its first and last one.
struct TransitionWindow {
  dem::ChannelProfile profile;
  double time_first = 0, time_last = 0;    // [s]
  double mass_first = 0, mass_last = 0;    // mass beyond the flow section [kg] (NaN: no section)
  double turns_first = 0, turns_last = 0;  // screw turns since the run's start at those
};

struct TransitionWindowSettings {
  std::size_t observations_per_window = 1;  // >= 1
  std::size_t kept = 1;                     // complete windows kept (the latest), >= 1
  double bin_width = 0;                     // axial width of a bin, b ds [m]
  // The profile carries the backbone columns ("backbone", "backbone_contacts",
  // dem/observers/backbone_coordination.hpp): AxialProfile::backbone_coordination is filled.
  bool backbone = false;
};

class TransitionWindows {
 public:
  // `bins`: the along-channel profile whose layout and fields each window copies (its sums are
  // not taken). Needs the fields "coordination" (and with settings.backbone the backbone ones)
  // and the Love–Weber stress. Throws std::invalid_argument for observations_per_window or kept 0.
  TransitionWindows(const dem::ChannelProfile& bins, const TransitionWindowSettings& settings);

  // One observation inside the averaging window: t [s], the mass beyond the flow section [kg]
  // and the screw turns since the run's start then.
  void observe(const dem::ObservedParticles& obs, double t, double mass_beyond, double turns);
  // The averaging window restarts (two-way coupling): every window, complete or not, is dropped.
  void clear();

  const TransitionWindowSettings& settings() const { return settings_; }
  const std::vector<TransitionWindow>& complete() const { return complete_; }  // oldest first

  // The complete windows as the detector reads them: bin centre x (x_centre), width b ds,
  // packing, coordination, pressure, axial stress -sigma_xx, backbone coordination (with
  // settings.backbone), and the down-channel fluctuation v_screw_down_rms / |v_screw_down|.
  std::vector<AxialProfile> axial_profiles() const;
  // Net mass flow through the flow section over the span of the complete windows [kg/s]: mass
  // beyond it at the last window's last observation less at the first window's first, over the
  // time between. NaN without windows or a span.
  double mass_flow() const;
  double time_first() const;  // [s], NaN without windows
  double time_last() const;

  // The window-mean values of the bin nearest x [m]: packing fraction, coordination and axial
  // stress -sigma_xx (compression positive, Love–Weber) [Pa]. NaN without windows.
  struct BinValues {
    std::size_t bin = 0;
    double x_centre = 0, packing = 0, axial_stress = 0, coordination = 0;
  };
  BinValues mean_at(double x) const;

  // The complete windows' profiles (ChannelProfile::result()), oldest first.
  std::vector<dem::ProfileData> results() const;

  // Everything accumulated, by name; restore() takes it back into windows of the same layout
  // (std::invalid_argument when the sums do not fit it).
  struct WindowState {
    double time_first = 0, time_last = 0, mass_first = 0, mass_last = 0, turns_first = 0,
           turns_last = 0;
    std::vector<double> sums;  // ChannelProfile::save_sums()
  };
  struct State {
    std::vector<WindowState> complete;   // oldest first
    std::optional<WindowState> filling;  // the window being filled
  };
  State save() const;
  void restore(const State& s);

 private:
  TransitionWindow fresh(double t, double mass_beyond, double turns) const;

  dem::ChannelProfile bins_;
  TransitionWindowSettings settings_;
  std::vector<TransitionWindow> complete_;
  std::optional<TransitionWindow> filling_;
};

// Per bin of profile results: the backbone coordination, (volume share x backbone contacts) /
// (volume share), NaN where the bin holds no backbone pellet; and -sigma_xx [Pa].
std::vector<double> backbone_coordination_of(const dem::ProfileData& d);
std::vector<double> axial_stress_of(const dem::ProfileData& d);
// Per-bin mean over windows of one column (component `comp` of `comps`), NaN entries skipped;
// NaN where every window is NaN.
std::vector<double> mean_over_windows(const std::vector<dem::ProfileData>& windows,
                                      const std::string& column, int comps = 1, int comp = 0);

}  // namespace fz::coupling
