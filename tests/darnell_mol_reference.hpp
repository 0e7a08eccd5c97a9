// The Darnell–Mol solid plug of a constant-depth single-flighted screw, written out here
// independently of fz::plug so that the plug and coupling tests compare the code with the
// equations rather than with itself. Every formula is the textbook one (Darnell & Mol, SPE J. 12
// (1956) 20; Tadmor & Klein, Engineering Principles of Plasticating Extrusion (1970), solids
// conveying), numbered as in docs/plug-model.md: helix angles and channel widths (§1), the
// kinematic factor F(θ) and output, eq (1.1)-(1.3) (§2), the coefficients K, M0, B of the
// eliminated force and torque balance, eq (1.6) (§3), the constant logarithmic pressure gradient
// A(θ) = (cos θ − K sin θ − M0)/B of eq (1.7) (§4) and the screw torque from eq (1.5) rearranged.
// Defaults: the seed paper's Table 2 extruder (Michelangelli et al.) with f_b = 0.28, f_s = 0.25
// and ρ_b = 0.555 × 945 kg/m³ (docs/plug-model.md §6), SI units throughout.
#pragma once

#include <cmath>
#include <numbers>

namespace fz::test {

struct DarnellMolReference {
  double Db = 0.0508, H = 0.01016, L = 0.0508, e = 0.00508, fb = 0.28, fs = 0.25;
  double rho = 524.475;  // bulk density [kg/m^3]
  double rpm = 100.0;
  // Wall normal stress ratios (barrel, root, flights): all 1 for Darnell–Mol; Schneider's
  // anisotropic form (docs/plug-model.md §3) divides the M0 terms and B by K_b.
  double Kb = 1.0, Ks = 1.0, Kf = 1.0;

  static constexpr double pi = std::numbers::pi;
  double N() const { return rpm / 60.0; }                        // [rev/s]
  double Dm() const { return Db - H; }                           // mean diameter
  double Ds() const { return Db - 2 * H; }                       // root diameter
  double helix(double D) const { return std::atan(L / (pi * D)); }  // tan θ(D) = L/(π D)
  double tb() const { return helix(Db); }
  double tm() const { return helix(Dm()); }
  double ts() const { return helix(Ds()); }
  double width(double D) const { return L * std::cos(helix(D)) - e; }  // W(D) = L cos θ(D) − e
  double Wb() const { return width(Db); }
  double Wm() const { return width(Dm()); }
  double Ws() const { return width(Ds()); }

  // eq (1.6)
  double K() const {
    return (Dm() / Db) * (std::sin(tm()) + fs * std::cos(tm())) /
           (std::cos(tm()) - fs * std::sin(tm()));
  }
  double M0() const {
    const double k = K();
    return (Kf / Kb) * 2 * (H / Wb()) * (fs / fb) * std::sin(tb()) *
               (k + (Dm() / Db) / std::tan(tm())) +
           (Ks / Kb) * (Ws() / Wb()) * (fs / fb) * std::sin(tb()) *
               (k + (Ds() / Db) / std::tan(ts()));
  }
  double B() const {  // [m]
    return (1 / Kb) * (Wm() / Wb()) * (H / fb) * std::sin(tb()) *
           (K() + (Dm() / Db) / std::tan(tm()));
  }
  // Root of cos θ − K sin θ = M in (0, 90°): θ = acos(M / sqrt(1 + K²)) − atan K.
  double theta_for_M(double M) const {
    return std::acos(M / std::sqrt(1 + K() * K())) - std::atan(K());
  }
  double theta0() const { return theta_for_M(M0()); }  // open discharge

  // eq (1.7): (1/P) dP/dz̄ = A(θ), and per unit axial length dz̄ = dl / sin θ̄.
  double A(double theta) const { return (std::cos(theta) - K() * std::sin(theta) - M0()) / B(); }
  double dlnP_dl(double theta) const { return A(theta) / std::sin(tm()); }
  // The angle that gives the axial gradient a = d ln P / dl.
  double theta_for_dlnP_dl(double a) const { return theta_for_M(M0() + B() * a * std::sin(tm())); }

  // §2 kinematics: V_axial = π N D_b F(θ); axial flow areas of eq (1.1) and (1.2).
  double F(double theta) const {
    return std::tan(theta) * std::tan(tb()) / (std::tan(theta) + std::tan(tb()));
  }
  double annulus_area() const { return pi * Dm() * H; }
  double channel_area() const { return annulus_area() * (1 - e / (pi * Dm() * std::sin(tm()))); }
  double mass_flow(double theta, double area) const {  // [kg/s]
    return rho * pi * N() * Db * F(theta) * area;
  }
  double specific_output(double theta, double area) const {  // [kg/h per rpm]
    return mass_flow(theta, area) * 3600 / rpm;
  }
  double theta_for_mass_flow(double G, double area) const {  // inverse of mass_flow
    const double f = G / (rho * pi * N() * Db * area);
    return std::atan(f * std::tan(tb()) / (std::tan(tb()) - f));
  }

  // Screw torque over an axial length l from P1 at constant θ: dΓ/dl = [F1 cos θ D_b − F7 cos θ̄ D̄]/2
  // with F1 = f_b P W_b / sin θ_b and F7 = H W̄ A P / sin θ̄ per unit axial length, P = P1 e^{a l}.
  double torque(double theta, double P1, double l) const {
    const double c1 = 0.5 * (fb * Wb() * std::cos(theta) * Db / std::sin(tb()) -
                             H * Wm() * A(theta) * std::cos(tm()) * Dm() / std::sin(tm()));
    const double a = dlnP_dl(theta);
    return c1 * P1 * (a == 0 ? l : std::expm1(a * l) / a);
  }
};

}  // namespace fz::test
