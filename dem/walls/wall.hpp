// A wall of the scene: a shape (geometry only, in the wall's own frame), its motion (a rotation
// about an axis, identity for fixed walls), its friction, and the reaction it accumulates.
// A new shape is one header plus one entry in `WallShape`.
#pragma once
#include <string>
#include <variant>

#include <Eigen/Geometry>

#include <limits>

#include "dem/walls/barrel.hpp"
#include "dem/walls/cylinder.hpp"
#include "dem/walls/helical_flight.hpp"
#include "dem/walls/hopper_throat.hpp"
#include "dem/walls/plane.hpp"
#include "dem/walls/screw_root.hpp"
#include "dem/walls/servo_plate.hpp"

namespace fz::dem {

using WallShape = std::variant<Plane, CylinderInside, CylinderOutside, HelicalFlight, ScrewRoot,
                               Barrel, HopperThroat, ServoPlate>;

// How far a point of the surface moves per radian of rotation about the wall's own x axis (the
// screw axis): 0 for shapes symmetric about it, the largest radius for the flight, and infinity
// for shapes that must not rotate. Used to keep the neighbour lists valid as walls turn.
inline Real sweep_radius(const WallShape& shape) {
  constexpr Real inf = std::numeric_limits<Real>::infinity();
  struct {
    Real operator()(const Plane&) const { return inf; }
    Real operator()(const CylinderInside&) const { return 0; }   // must be coaxial (checked)
    Real operator()(const CylinderOutside&) const { return 0; }  // must be coaxial (checked)
    Real operator()(const HelicalFlight& f) const { return f.params().barrel_radius; }
    Real operator()(const ScrewRoot&) const { return 0; }
    Real operator()(const Barrel& b) const { return b.params().radius; }
    Real operator()(const HopperThroat&) const { return inf; }
    Real operator()(const ServoPlate&) const { return inf; }  // moves along its normal only
  } visitor;
  return std::visit(visitor, shape);
}

// Rigid rotation of a wall's frame about the axis through `origin` along unit `axis`.
struct WallMotion {
  Vec3 origin = Vec3::Zero();
  Vec3 axis = Vec3::UnitX();
  Real omega = 0;  // angular speed [rad/s], right-handed about `axis`
  Real angle = 0;  // rotation reached [rad]

  bool moving() const { return omega != 0; }
  Eigen::Matrix3d rotation() const { return Eigen::AngleAxisd(angle, axis).toRotationMatrix(); }
  Vec3 surface_velocity(const Vec3& at) const { return omega * axis.cross(at - origin); }
};

// Lab <-> a wall's own frame at its current angle (identity, without arithmetic, while unturned).
struct WallFrame {
  bool identity = true;
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Vec3 o = Vec3::Zero();
  explicit WallFrame(const WallMotion& m) {
    if (m.angle != 0) {
      identity = false;
      r = m.rotation();
      o = m.origin;
    }
  }
  Vec3 to_wall(const Vec3& x) const { return identity ? x : Vec3(r.transpose() * (x - o) + o); }
  Vec3 to_lab(const Vec3& x) const { return identity ? x : Vec3(r * (x - o) + o); }
  Vec3 to_lab_dir(const Vec3& v) const { return identity ? v : Vec3(r * v); }
};

struct Wall {
  std::string name;
  WallShape shape;
  Real mu = 0.29;  // particle-wall friction coefficient
  WallMotion motion;
  Vec3 reaction_force = Vec3::Zero();   // force the particles exert on the wall, last step [N]
  Vec3 reaction_torque = Vec3::Zero();  // its moment about motion.origin [N m]
  Real mu_r = 0;  // particle-wall rolling friction coefficient (SystemSettings::rolling)
};

// Signed gap from lab point p to the wall at its current angle: > 0 on the open side [m].
inline Real wall_gap(const Wall& wall, const Vec3& p) {
  const Vec3 q = WallFrame(wall.motion).to_wall(p);
  return std::visit([&](const auto& shape) { return shape.closest(q).gap; }, wall.shape);
}

}  // namespace fz::dem
