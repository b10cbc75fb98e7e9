#include "breach/dynamics/rigid_body.h"

#include <Eigen/LU>

namespace breach::dynamics {

core::Matrix66 RigidBodyMass(double m, const core::Vec3& c, const core::Vec3& k) {
  core::Matrix66 mm = core::Matrix66::Zero();
  mm.topLeftCorner<3, 3>() = m * core::Mat3::Identity();
  core::Mat3 sk;
  sk << 0, -c.z(), c.y(), c.z(), 0, -c.x(), -c.y(), c.x(), 0;
  mm.block<3, 3>(0, 3) = -m * sk;
  mm.block<3, 3>(3, 0) = m * sk;
  core::Mat3 ig = core::Mat3::Zero();
  ig.diagonal() << m * k.x() * k.x(), m * k.y() * k.y(), m * k.z() * k.z();
  mm.block<3, 3>(3, 3) = ig - m * sk * sk;
  return mm;
}

core::Matrix6Xcd MotionRao(double omega, const core::Matrix66& mass, const core::Matrix66& added_mass,
                           const core::Matrix66& damping, const core::Matrix66& stiffness,
                           const core::Matrix6Xcd& excitation) {
  using Complex = std::complex<double>;
  const Complex i(0.0, 1.0);
  const Eigen::Matrix<Complex, 6, 6> h =
      (-omega * omega * (mass + added_mass) + stiffness).cast<Complex>() + i * omega * damping.cast<Complex>();
  Eigen::FullPivLU<Eigen::Matrix<Complex, 6, 6>> lu(h);
  core::Matrix6Xcd out(6, excitation.cols());
  for (Eigen::Index col = 0; col < excitation.cols(); ++col) out.col(col) = lu.solve(excitation.col(col));
  return out;
}

}  // namespace breach::dynamics
