// An axial back pressure at the downstream end of the DEM domain, as a force field
// (System::add_force_field): the pellets whose centres lie in a "pressure zone" of axial length
// ell just upstream of the discharge plane x_end share one axial force -P*A (A the free axial
// cross-section of the channel), so that the bed upstream of the zone carries a mean axial stress
// of about P, while the discharge itself stays open and pellets still leave through it.
//
// Why a zone and not a stress-controlled piston: a piston closes the channel, so nothing can leave
// unless it is made porous or moves away at the throughput, which ties the boundary to a flow rate
// the DEM should predict. The zone imposes a force, not a flow: pellets reach x_end whenever the
// bed behind them pushes harder than P*A, and the sink there removes them as for an open
// discharge. Static check: the pellets in the zone are in equilibrium when the contact forces on
// them from upstream (minus wall friction inside the zone) add up to P*A, i.e. a mean axial stress
// P across A at the zone's upstream face.
//
// The force is a pressure on the area the pellets present: the total is -P * min(A, S / phi_hex),
// S = sum of pi r_i^2 over the pellets in the zone and phi_hex = pi / (2 sqrt 3) (discs packed
// hexagonally cover 90.7 % of a plane). Once the zone holds at least one full layer the total is
// exactly P*A; a few pellets arriving at the zone feel P * pi r^2 / phi_hex each, not the whole
// P*A (a lone pellet carrying P*A would be pushed into its neighbours by a force the soft seed
// spring turns into overlaps of a diameter at 1 kPa). Sharing: by projected area (pellet i gets
// the total * r_i^2 / sum r_j^2, the default) or equally (total / n). An empty zone applies
// nothing (the bed front has not reached it).
// Ramp: P(t) goes linearly from the previous value to the target over ramp_time after each
// set_pressure (and after construction, from 0), so the bed is not hit by a shock.
// Units: SI throughout (Pa, m, s, N).
#pragma once
#include <cstddef>
#include <memory>

#include "dem/engine/system.hpp"

namespace fz::dem {

struct BackPressureParams {
  Real pressure = 0;     // target P [Pa], >= 0
  Real x_end = 0;        // discharge plane (zone's downstream end) [m]
  Real zone_length = 0;  // ell [m], > 0: the zone is x_end - ell <= x <= x_end
  Real area = 0;         // A, free axial cross-section the pressure acts on [m^2], > 0
  Real ramp_time = 0;    // [s], >= 0 (0 = apply at once)
  enum class Share { projected_area, equal } share = Share::projected_area;
};

// Free axial cross-section of a screw channel: the annulus between root and barrel minus the
// flights' axial share. A flight of constant axial thickness e_ax on lead L occupies the angular
// fraction e_ax/L of every plane x = const, so A = pi (R_b^2 - R_r^2) (1 - p e_ax / L) exactly.
Real screw_channel_area(Real barrel_radius, Real root_radius, Real axial_flight_thickness,
                        int flights, Real lead);

// What the zone did at its last call.
struct BackPressureReport {
  Real time = 0;             // [s]
  Real pressure = 0;         // P(t) applied [Pa]
  std::size_t pellets = 0;   // pellets in the zone
  Real applied_force = 0;    // sum of the axial forces applied (<= 0; = -P(t) A once a layer is in) [N]
  Real coverage = 0;         // min(1, sum pi r^2 / (phi_hex A)) of the pellets in the zone
};

class BackPressureZone {
 public:
  // Throws std::invalid_argument naming the parameter and its allowed range. The ramp starts at
  // start_time [s] (the System's time when the zone is added).
  explicit BackPressureZone(const BackPressureParams& params, Real start_time = 0);

  // Applies the zone's forces to p.f (x component only; no torque: the force acts through the
  // centre). Serial, no allocation.
  void apply(Particles& p, Real time);

  // New target pressure [Pa], ramped from the pressure applied at `time` over ramp_time.
  void set_pressure(Real pressure, Real time);
  // P(t) [Pa] the zone applies at `time`.
  Real pressure_at(Real time) const;

  const BackPressureParams& params() const { return params_; }
  const BackPressureReport& last() const { return last_; }

 private:
  BackPressureParams params_;
  Real ramp_from_ = 0;   // pressure at the start of the current ramp [Pa]
  Real ramp_start_ = 0;  // [s]
  BackPressureReport last_;
};

// The force field to hand to System::add_force_field; it shares ownership of the zone, so the
// caller keeps a pointer to read last() and to call set_pressure().
System::ForceField as_force_field(std::shared_ptr<BackPressureZone> zone);

}  // namespace fz::dem
