// A wall of the scene: a shape (geometry only, in the wall's own frame), its motion (a rotation
// about an axis, identity for fixed walls), its friction, and the reaction it accumulates.
// A new shape is one header plus one entry in `WallShape`.
#pragma once
#include <string>
#include <variant>

#include <Eigen/Geometry>

#include "dem/walls/cylinder.hpp"
#include "dem/walls/plane.hpp"

namespace fz::dem {

using WallShape = std::variant<Plane, CylinderInside, CylinderOutside>;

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

struct Wall {
  std::string name;
  WallShape shape;
  Real mu = 0.29;  // particle-wall friction coefficient
  WallMotion motion;
  Vec3 reaction_force = Vec3::Zero();   // force the particles exert on the wall, last step [N]
  Vec3 reaction_torque = Vec3::Zero();  // its moment about motion.origin [N m]
};

}  // namespace fz::dem
