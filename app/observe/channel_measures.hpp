// The figures an extrusion engineer reads off a feed section, measured by the run's observers
// (app/observe/measurements.hpp) over the same averaging window as the output: the hold-up
// mass and mean residence time (hold_up.hpp), the degree of fill of each screw turn with the turn
// mapped to its axial positions, the bulk density at the flow section, and the DEM's solids
// conveying angle beside Darnell–Mol's open-discharge angle for the same screw and wall friction
// (conveying_angle.hpp). Written as summary.json "hold_up" and "conveying" and the results.h5
// table channel/by_turn (docs/summary.md, docs/results.md).
#pragma once
#include <span>
#include <string>
#include <vector>

#include "app/observe/conveying_angle.hpp"
#include "app/observe/hold_up.hpp"
#include "app/output/checkpoint.hpp"
#include "app/output/results_file.hpp"
#include "app/output/summary.hpp"
#include "dem/core/particles.hpp"
#include "dem/observers/channel_profile.hpp"

namespace fz::coupling {

struct CaseConfig;

// Darnell–Mol's open-discharge conveying angle theta0 [rad] (no pressure rise along the plug,
// plug/darnell_mol.hpp) for the case's screw and the pellets' friction on barrel and screw
// (barrel.friction, screw.friction), flight thickness normal at the barrel. NaN, with `why`
// set, where the theory has no angle (M0 >= 1: the plug does not move without a pressure drop).
double darnell_mol_angle(const CaseConfig& k, std::string& why);

class ChannelMeasures {
 public:
  // frame: the observers' helical frame; per_turn: their per-turn channel profile (bins of one
  // turn, for the turns' positions and channel volumes).
  ChannelMeasures(const CaseConfig& k, const fz::dem::HelicalFrame& frame,
                  const fz::dem::ChannelProfile& per_turn);

  // One observation inside the averaging window: the pellets, the screw's angular velocity
  // [rad/s] and the packing of each turn now.
  void observe(const fz::dem::Particles& p, double omega, std::span<const double> packing_by_turn);
  void reset();  // the averaging window restarts

  // summary.json "hold_up" and "conveying". s must already hold "output" (the residence time
  // divides by output.kg_per_h); along: the window's along-channel profile (packing at the flow
  // section), section_x [m] the flow section (NaN: none); p: the pellets (their true density).
  void summarize(Summary& s, const fz::dem::ProfileData* along, double section_x,
                 const fz::dem::Particles& p) const;
  // results.h5 channel/by_turn.
  Table by_turn_table() const;

  void save(CheckpointMeta& m) const;
  // A checkpoint without these sums (older feedzone) leaves them empty: the window's figures
  // then cover the observations after the resume only.
  void restore(const CheckpointMeta& m);

 private:
  double barrel_diameter_;
  HoldUpMeter hold_up_;
  ConveyingAngleMeter angle_;
  std::vector<double> turn_start_LD_, turn_end_LD_, turn_volume_;
  double darnell_mol_ = 0;
  std::string darnell_mol_why_;
};

}  // namespace fz::coupling
