// What the screw channel holds, averaged over the observations of the averaging window: the
// hold-up mass (pellets inside the barrel between the flights' ends), the mean residence time it
// implies at the measured output, and the degree of fill of each screw turn (pellet volume /
// channel volume of that turn).
//
// Mean residence time: in a steady state the mass entering the channel per unit time equals the
// output G, and Little's law (mean number in a system = arrival rate x mean time in it) gives the
// mean time a pellet spends in the channel, t_res = M / G. In a steady state G is the same through
// every cross-section, so the output at output.flow_section_LD serves for the whole channel; out
// of the steady state (a filling transient) M / G is only a time scale.
#pragma once
#include <cstddef>
#include <span>
#include <vector>

#include "dem/core/vec3.hpp"

namespace fz::coupling {

// t_res = M / G [s]: hold-up M [kg], output G [kg/h]. NaN unless both are finite and > 0.
double mean_residence_time(double hold_up_kg, double output_kg_per_h) noexcept;

// Window sums of the channel's hold-up and of each turn's packing.
class HoldUpMeter {
 public:
  // Pellets count while inside the barrel (r <= R_b) with x0 <= x <= x1.
  HoldUpMeter(double barrel_radius, double x0, double x1, std::size_t turns);
  // One observation: pellet centres and masses, and the packing fraction of each turn now (the
  // pellet volume inside the turn's channel / its channel volume; turns values).
  void observe(std::span<const fz::dem::Vec3> x, std::span<const double> mass,
               std::span<const double> packing_by_turn);
  void reset();
  std::size_t observations() const { return n_; }
  double mean_mass() const;                   // [kg], NaN without observations
  double mean_domain_mass() const;            // every pellet of the domain [kg]
  std::vector<double> mean_fill_by_turn() const;  // [1], NaN without observations
  std::vector<double> save_sums() const;
  bool load_sums(const std::vector<double>& s);  // false: not from a meter of this layout

 private:
  double Rb_, x0_, x1_;
  std::size_t n_ = 0;
  double mass_ = 0, domain_mass_ = 0;
  std::vector<double> fill_;
};

}  // namespace fz::coupling
