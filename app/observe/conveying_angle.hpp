// The solids conveying angle the DEM's pellets show, for comparison with Darnell–Mol's theta.
//
// Definition (Darnell & Mol 1956; Tadmor & Klein, "Engineering Principles of Plasticating
// Extrusion", 1970, ch. 4; Rauwendaal, "Polymer Extrusion", solids conveying; the plug model's
// docs/plug-model.md §2): theta is the angle between the barrel's velocity and the barrel's
// velocity relative to the solids, in the frame where the screw stands still. Relative velocities
// at one point do not depend on the frame, so in the LAB frame (barrel at rest, screw turning)
// theta is the direction of the solids' own motion at the barrel, measured from the
// circumferential direction of the screw's rotation:
//     tan theta = V_a / V_theta,
// V_a the axial velocity towards the discharge, V_theta the lab circumferential velocity at the
// barrel radius R_b in the sense of the screw's rotation (a plug turning with the screw has
// V_theta = V_b = |omega| R_b and theta = 0; one that does not turn at all, theta = 90 deg).
//
// Derivation from the screw-frame velocities the observers report (dem/observers/
// helical_coordinates.hpp, omega < 0 conveying +x): at the barrel, with the helix angle phi_b
// (tan phi_b = L / (2 pi R_b)), the down-channel unit vector is e_l = sin phi_b e_x + cos phi_b
// e_theta and the cross-channel one e_w = sin phi_b e_theta - cos phi_b e_x (towards the pushing
// flank). The screw-frame velocity is the lab one less the screw's surface velocity omega R_b
// e_theta, so its parts u_d (down) and u_c (cross) give
//     V_a     = u_d sin phi_b - u_c cos phi_b,
//     V_theta = V_b - u_d cos phi_b - u_c sin phi_b,
// and theta = atan2(V_a, V_theta). A plug sliding exactly down the channel (u_c = 0) gives
// tan theta = V_a / (V_b - V_a / tan phi_b), i.e. V_a = V_b tan theta tan phi_b / (tan theta +
// tan phi_b): Darnell–Mol's kinematic relation (plug/conveying_angle.hpp displacement_fraction).
//
// The DEM's pellets are no rigid plug: each pellet is taken at the barrel radius by its angular
// velocity about the axis (its lab circumferential velocity times R_b / r) and its axial velocity;
// the means are mass-weighted over the pellets inside the barrel between the flights' ends and
// over the observations of the averaging window.
#pragma once
#include <cstddef>
#include <span>
#include <vector>

#include "dem/core/vec3.hpp"

namespace fz::coupling {

// Velocities at the barrel radius [m/s] and the angle [rad]. NaN where undefined (no pellets,
// a screw standing still).
struct ConveyingVelocities {
  double axial = 0;          // V_a, lab, positive towards the discharge
  double circumferential = 0;  // V_theta, lab, at R_b, positive in the screw's sense of rotation
  double barrel = 0;         // V_b = |omega| R_b
  double down_channel = 0;   // u_d, screw frame, positive towards the discharge
  double cross_channel = 0;  // u_c, screw frame, positive towards the pushing flank
  double angle = 0;          // theta = atan2(V_a, V_theta) [rad]
  double mass = 0;           // pellet mass the means are over, summed over observations [kg]
};

// theta from the screw-frame down- and cross-channel velocities at the barrel (file comment).
double conveying_angle_from_channel(double down, double cross, double barrel_speed,
                                    double helix_barrel) noexcept;

// Mass-weighted sums over observations of the pellets inside the barrel (0 < r <= R_b) with
// x0 <= x <= x1. omega [rad/s]: the screw's angular velocity about +x (< 0 conveys +x for the
// right-handed flights of dem/walls/helical_flight.hpp).
class ConveyingAngleMeter {
 public:
  ConveyingAngleMeter(double barrel_radius, double lead, double x0, double x1);
  void observe(std::span<const fz::dem::Vec3> x, std::span<const fz::dem::Vec3> v,
               std::span<const double> mass, double omega);
  void reset();
  ConveyingVelocities result() const;
  // The sums, for checkpoints (load_sums takes what save_sums gave; false if the size is wrong).
  std::vector<double> save_sums() const;
  bool load_sums(const std::vector<double>& s);

 private:
  double Rb_, phi_b_, x0_, x1_;
  double m_ = 0, m_va_ = 0, m_vt_ = 0, m_vb_ = 0;
};

}  // namespace fz::coupling
