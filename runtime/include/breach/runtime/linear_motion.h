// Linear motions with constant coefficients in regular waves (docs/theory/runtime.md; Kong 2009,
// 7.2.2): the frequency-domain database's coefficients at one frequency, in the time domain,
//   (M + A) x'' + B x' + C x = Re{ a X e^{i omega t} }          (e^{+i omega t}, docs/conventions.md)
// DOF order surge..yaw about the reference point; any subset of DOFs can be frozen (held at zero:
// Kong compares sway-roll, sway-heave-roll, ... and all six). Integration by Boost.Odeint's RK4.
// The first step of the runtime; Cummins' memory, nonlinear loads and flooding build on it.
#pragma once

#include <array>
#include <complex>
#include <vector>

#include "breach/core/dof.h"

namespace breach::runtime {

using Vector6 = Eigen::Matrix<double, 6, 1>;

struct LinearModel {
  core::Matrix66 mass = core::Matrix66::Zero();       // M + A(omega): kg, kg m, kg m^2 by DOF pair
  core::Matrix66 damping = core::Matrix66::Zero();    // B(omega) (+ linearised viscous roll damping)
  core::Matrix66 stiffness = core::Matrix66::Zero();  // C
  Eigen::Matrix<std::complex<double>, 6, 1> excitation = Eigen::Matrix<std::complex<double>, 6, 1>::Zero();  // X per m
  double amplitude_m = 0.0, omega_rad_s = 0.0;
  std::array<bool, 6> active{true, true, true, true, true, true};
  // InputError naming what is wrong: non-finite entries, no active DOF, an active mass block that
  // is not positive definite, omega < 0.
  void Validate() const;
};

struct MotionSeries {
  std::vector<double> t_s;
  std::vector<Vector6> x, v;  // displacement (m, rad) and velocity, all six DOFs (frozen: 0)
};

// From x(0) = x0, x'(0) = v0 (frozen DOFs' values ignored) at t = 0, dt, ..., t_end. InputError if
// dt exceeds 2 / omega_max, omega_max the highest natural frequency of the active DOFs (RK4's
// accuracy limit), naming it; NumericalError naming the time if the motion becomes non-finite.
MotionSeries SimulateLinear(const LinearModel& model, const Vector6& x0, const Vector6& v0, double dt_s,
                            double t_end_s);

// The natural frequencies (rad/s, ascending) of the active DOFs' undamped system C v = w^2 M v.
std::vector<double> NaturalFrequencies(const LinearModel& model);

}  // namespace breach::runtime
