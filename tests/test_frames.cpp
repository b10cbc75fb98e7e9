// One rotation convention: core's attitude rotation and the floating position's agree.
#include <catch2/catch.hpp>
#include <cmath>

#include "breach/core/frames.h"
#include "breach/meshtool/hydrostatics.h"

using breach::core::Mat3;
using breach::core::Vec3;

TEST_CASE("Attitude: meshtool's floating position rotates as core::RotationFromAttitude", "[unit][frames]") {
  for (double heel : {-0.7, 0.0, 0.3, 1.2})
    for (double trim : {-0.2, 0.0, 0.05})
      for (double axis : {0.0, 0.4, -1.1}) {
        INFO("heel " << heel << " trim " << trim << " axis " << axis);
        breach::meshtool::FloatingPosition p;
        p.heel_rad = heel;
        p.trim_rad = trim;
        p.heel_axis_rad = axis;
        const Mat3 r = breach::meshtool::AttitudeRotation(p);
        // Without a heel axis the two are one function.
        if (axis == 0.0) CHECK((r - breach::core::RotationFromAttitude(heel, trim, 0.0)).cwiseAbs().maxCoeff() == 0.0);
        // Ry(trim) Rx(heel) Rz(-axis), written out independently with Eigen's angle-axis products.
        const Mat3 expected = (Eigen::AngleAxisd(trim, Vec3::UnitY()) * Eigen::AngleAxisd(heel, Vec3::UnitX()) *
                               Eigen::AngleAxisd(-axis, Vec3::UnitZ()))
                                  .toRotationMatrix();
        CHECK((r - expected).cwiseAbs().maxCoeff() < 1e-15);
        // And core's matrix is Rz Ry Rx as matrices, to round-off.
        const Mat3 rz_ry_rx = Eigen::AngleAxisd(trim, Vec3::UnitY()).toRotationMatrix() *
                              Eigen::AngleAxisd(heel, Vec3::UnitX()).toRotationMatrix();
        CHECK((breach::core::RotationFromAttitude(heel, trim, 0.0) - rz_ry_rx).cwiseAbs().maxCoeff() < 1e-15);
      }
  // Signs (docs/conventions.md): positive heel puts starboard (-y) down, positive trim the bow
  // (+x) down, positive yaw turns the bow to port (+y).
  CHECK((breach::core::RotationFromAttitude(0.1, 0, 0) * Vec3(0, -1, 0)).z() < 0.0);
  CHECK((breach::core::RotationFromAttitude(0, 0.1, 0) * Vec3(1, 0, 0)).z() < 0.0);
  CHECK((breach::core::RotationFromAttitude(0, 0, 0.1) * Vec3(1, 0, 0)).y() > 0.0);
}
