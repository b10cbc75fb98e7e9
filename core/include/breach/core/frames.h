// Coordinate frames and rigid transforms (docs/conventions.md is the reference).
//
// ship frame  : x forward, y to port, z up; origin where the mesh puts it (for generated hulls the
//               aft perpendicular, on the centreline, at the baseline).
// earth frame : x, y horizontal, z up, z = 0 at the calm free surface.
// Attitude    : heel phi about x (positive = starboard down), trim theta about y (positive = bow
//               down), yaw psi about z (positive = bow to port); applied as R = Rz(psi) Ry(theta) Rx(phi).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace breach::core {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Rotation earth_from_ship for the given attitude (radians): R = Rz(yaw) Ry(trim) Rx(heel), the one
// attitude convention of breach (as a quaternion, and as a matrix).
Eigen::Quaterniond AttitudeQuaternion(double heel_rad, double trim_rad, double yaw_rad);
Mat3 RotationFromAttitude(double heel_rad, double trim_rad, double yaw_rad);

// x_to = rotation * x_from + translation.
struct RigidTransform {
  Mat3 rotation = Mat3::Identity();
  Vec3 translation = Vec3::Zero();

  Vec3 Apply(const Vec3& x) const { return rotation * x + translation; }
  RigidTransform Inverse() const;
  // (a * b).Apply(x) == a.Apply(b.Apply(x)).
  friend RigidTransform operator*(const RigidTransform& a, const RigidTransform& b);
};

}  // namespace breach::core
