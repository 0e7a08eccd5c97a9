// Mass flow through a cross-section of the screw x = x_s (seed §3.2: "counting the pellets passing
// the screw cross-section at 4.5 L/D"), net forward minus backward, without tracking pellets:
// between two readings the mass that crossed x_s going +x is exactly
//   ΔM_down + ΔM_out,
// M_down the mass of the pellets whose centre is at x >= x_s, M_out what has left the region
// downstream since (the ledger's discharged mass for an open discharge, its net +x mass across the
// period end for a periodic section). Both ledgers count at neighbour-list rebuilds, and a pellet
// past the discharge plane or the period end is still at x >= x_s (unwrapped) until then, so the
// balance holds at every step. It assumes no pellets are inserted downstream of x_s (the hopper
// is upstream of the section).
#pragma once
#include "dem/engine/system.hpp"

namespace fz::dem {

struct SectionReading {
  double time = 0;           // [s]
  double mass_beyond = 0;    // M_down + M_out [kg]
  double count_beyond = 0;   // the same in pellets
};

class SectionFlow {
 public:
  explicit SectionFlow(Real x_section) : x_(x_section) {}
  Real position() const { return x_; }

  SectionReading read(const System& sys) const;
  // Mass flow [kg/s] between two readings (b later than a).
  static double mass_flow(const SectionReading& a, const SectionReading& b) {
    return b.time > a.time ? (b.mass_beyond - a.mass_beyond) / (b.time - a.time) : 0.0;
  }

 private:
  Real x_;
};

}  // namespace fz::dem
