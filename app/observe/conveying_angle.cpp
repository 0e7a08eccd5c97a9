// The DEM's solids conveying angle from the pellets' mean velocities at the barrel (the formulas
// and their derivation: conveying_angle.hpp).
#include "app/observe/conveying_angle.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace fz::coupling {

double conveying_angle_from_channel(double down, double cross, double barrel_speed,
                                    double helix_barrel) noexcept {
  const double s = std::sin(helix_barrel), c = std::cos(helix_barrel);
  const double axial = down * s - cross * c;
  const double circ = barrel_speed - down * c - cross * s;
  if (!(barrel_speed > 0)) return std::numeric_limits<double>::quiet_NaN();
  return std::atan2(axial, circ);
}

ConveyingAngleMeter::ConveyingAngleMeter(double barrel_radius, double lead, double x0, double x1)
    : Rb_(barrel_radius),
      phi_b_(std::atan(lead / (2 * std::numbers::pi * barrel_radius))),  // seed eq. 13 at R_b
      x0_(x0),
      x1_(x1) {}

void ConveyingAngleMeter::observe(std::span<const fz::dem::Vec3> x,
                                  std::span<const fz::dem::Vec3> v, std::span<const double> mass,
                                  double omega) {
  // Conveying direction: +x while omega < 0 (right-handed flights); sense of rotation sign(omega).
  const double conv = omega <= 0 ? 1.0 : -1.0, rot = omega < 0 ? -1.0 : 1.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r2 = x[i].y() * x[i].y() + x[i].z() * x[i].z();
    if (x[i].x() < x0_ || x[i].x() > x1_ || r2 <= 0 || r2 > Rb_ * Rb_) continue;
    // Angular velocity about +x: (y v_z - z v_y) / r^2; at R_b its circumferential velocity.
    const double Omega = (x[i].y() * v[i].z() - x[i].z() * v[i].y()) / r2;
    m_ += mass[i];
    m_va_ += mass[i] * conv * v[i].x();
    m_vt_ += mass[i] * rot * Omega * Rb_;
    m_vb_ += mass[i] * std::abs(omega) * Rb_;
  }
}

void ConveyingAngleMeter::reset() { m_ = m_va_ = m_vt_ = m_vb_ = 0; }

ConveyingVelocities ConveyingAngleMeter::result() const {
  ConveyingVelocities r;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.mass = m_;
  if (!(m_ > 0)) {
    r.axial = r.circumferential = r.barrel = r.down_channel = r.cross_channel = r.angle = nan;
    return r;
  }
  r.axial = m_va_ / m_;
  r.circumferential = m_vt_ / m_;
  r.barrel = m_vb_ / m_;
  // Screw-frame velocity at the barrel in the (rotation, conveying) basis: (V_theta - V_b, V_a);
  // e_l = (-cos phi_b, sin phi_b), e_w = (-sin phi_b, -cos phi_b) there (conveying_angle.hpp).
  const double s = std::sin(phi_b_), c = std::cos(phi_b_);
  const double slip = r.barrel - r.circumferential;
  r.down_channel = slip * c + r.axial * s;
  r.cross_channel = slip * s - r.axial * c;
  r.angle = conveying_angle_from_channel(r.down_channel, r.cross_channel, r.barrel, phi_b_);
  return r;
}

std::vector<double> ConveyingAngleMeter::save_sums() const { return {m_, m_va_, m_vt_, m_vb_}; }

bool ConveyingAngleMeter::load_sums(const std::vector<double>& s) {
  if (s.size() != 4) return false;
  m_ = s[0], m_va_ = s[1], m_vt_ = s[2], m_vb_ = s[3];
  return true;
}

}  // namespace fz::coupling
