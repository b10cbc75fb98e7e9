// The incident regular wave: the wave condition of a frequency and the incident potential.
#include <cmath>
#include <complex>

#include "breach/bem/green_finite.h"
#include "breach/bem/wave.h"
#include "breach/core/error.h"
#include "solver_internal.h"

namespace breach::bem {

using core::Vec3;

namespace detail {

void Incident(double omega, double k, double g, double depth, double heading, const Vec3& x, std::complex<double>& phi,
              Eigen::Vector3cd& grad) {
  const double c = std::cos(heading), s = std::sin(heading);
  const std::complex<double> i(0.0, 1.0);
  double profile = std::exp(k * x.z()), slope = 1.0;
  if (std::isfinite(depth)) {
    const double a = std::exp(-2.0 * k * (x.z() + depth)), b = std::exp(-2.0 * k * depth);
    profile *= (1.0 + a) / (1.0 + b);
    slope = (1.0 - a) / (1.0 + a);
  }
  phi = i * g / omega * profile * std::exp(-i * k * (x.x() * c + x.y() * s));
  grad = Eigen::Vector3cd(-i * k * c * phi, -i * k * s * phi, k * slope * phi);
}

}  // namespace detail

WaveCondition WaveCondition::At(double omega, double g, double depth) {
  if (!(omega > 0.0) || !std::isfinite(omega))
    throw core::InputError("bem: omega must be positive and finite (rad/s), found " + std::to_string(omega));
  if (!(g > 0.0)) throw core::InputError("bem: g must be positive, found " + std::to_string(g));
  if (!(depth > 0.0))
    throw core::InputError("bem: the water depth must be positive, found " + std::to_string(depth) + " m");
  WaveCondition w;
  w.omega_rad_s = omega;
  w.nu_per_m = omega * omega / g;
  w.k0_per_m = std::isfinite(depth) ? FiniteDepthWavenumber(w.nu_per_m, depth) : w.nu_per_m;
  return w;
}

}  // namespace breach::bem
