#include "breach/core/frames.h"

#include <cmath>

namespace breach::core {

Eigen::Quaterniond AttitudeQuaternion(double heel_rad, double trim_rad, double yaw_rad) {
  return Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(trim_rad, Vec3::UnitY()) * Eigen::AngleAxisd(heel_rad, Vec3::UnitX());
}

Mat3 RotationFromAttitude(double heel_rad, double trim_rad, double yaw_rad) {
  return AttitudeQuaternion(heel_rad, trim_rad, yaw_rad).toRotationMatrix();
}

RigidTransform RigidTransform::Inverse() const {
  RigidTransform inv;
  inv.rotation = rotation.transpose();
  inv.translation = -(inv.rotation * translation);
  return inv;
}

RigidTransform operator*(const RigidTransform& a, const RigidTransform& b) {
  RigidTransform c;
  c.rotation = a.rotation * b.rotation;
  c.translation = a.rotation * b.translation + a.translation;
  return c;
}

}  // namespace breach::core
