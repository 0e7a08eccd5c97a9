// Geometry of the screw channel seen by the solid plug: barrel diameter, lead, flight width,
// number of flights and the channel depth H(l) (constant, or tabulated along the axial position
// l for a compression section). Gives the local cross-section quantities of docs/plug-model.md §1:
// mean and root diameters, helix angles, channel widths and the axial flow area.
#pragma once

#include "plug/tabulated.hpp"

namespace fz::plug {

// Which axial area carries the plug. Annulus: pi*Dbar*H, the textbook Darnell–Mol output formula
// (flight width neglected, docs/plug-model.md eq (1.1)). Channel: annulus minus the flights' axial
// thickness, docs/plug-model.md eq (1.2).
enum class FlowArea { annulus, channel };

// Local cross-section quantities at one axial position (SI units, angles in rad).
struct CrossSection {
  double barrel_diameter;  // D_b [m]
  double depth;            // H [m]
  double mean_diameter;    // Dbar = D_b - H [m]
  double root_diameter;    // D_s = D_b - 2H [m]
  double helix_barrel;     // theta_b [rad]
  double helix_mean;       // thetabar [rad]
  double helix_root;       // theta_s [rad]
  double width_barrel;     // W_b = (L/p) cos theta_b - e [m]
  double width_mean;       // Wbar [m]
  double width_root;       // W_s [m]
  double flow_area;        // axial area carrying the plug [m^2]
  double lead;             // L [m]
  int flights;             // p
};

struct ScrewGeometry {
  double barrel_diameter = 0.0;  // D_b [m]
  double lead = 0.0;             // L, axial advance per turn [m]
  double flight_width = 0.0;     // e, normal to the flight [m]
  int flights = 1;               // p
  Table1D depth;                 // H(l) [m] against axial position l [m]
  double length = 0.0;           // axial length of the plug section [m]
  FlowArea flow_area = FlowArea::channel;

  // Throws InputError (naming the input and the limit) unless the geometry is a real channel at
  // every tabulated depth: D_b, L, length > 0, e >= 0, p >= 1, 0 < H < D_b/2, W_s > 0.
  void validate() const;
  // Local cross-section at axial position l (noexcept: usable in the ODE right-hand side).
  CrossSection at(double l) const noexcept;
};

// Cross-section for depth H (docs/plug-model.md §1; eq (1.1)/(1.2) for the area).
CrossSection cross_section(double barrel_diameter, double depth, double lead, double flight_width,
                           int flights, FlowArea area) noexcept;

}  // namespace fz::plug
