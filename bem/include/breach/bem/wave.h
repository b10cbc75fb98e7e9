// The incident regular wave at one frequency, built once and shared by every part of a solve.
#pragma once

#include <limits>

namespace breach::bem {

struct WaveCondition {
  double omega_rad_s = 0.0;
  double nu_per_m = 0.0;  // K = omega^2 / g, the deep-water wavenumber
  double k0_per_m = 0.0;  // the incident wavenumber: K in deep water, k0 tanh(k0 h) = K in depth h
  // Throws InputError for omega <= 0, g <= 0 or depth <= 0; depth infinity is deep water.
  static WaveCondition At(double omega_rad_s, double gravity_m_s2,
                          double depth_m = std::numeric_limits<double>::infinity());
};

}  // namespace breach::bem
