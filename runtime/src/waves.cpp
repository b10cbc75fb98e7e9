#include "breach/runtime/waves.h"

#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "breach/core/error.h"
#include "text.h"

namespace breach::runtime {

using core::InputError;
using detail::Num;

double Wavenumber(double omega_rad_s, std::optional<double> depth_m, double g_m_s2) {
  if (!(omega_rad_s >= 0.0) || !std::isfinite(omega_rad_s)) throw InputError("wave frequency: expected omega >= 0 rad/s, found " + Num(omega_rad_s));
  const double k_deep = omega_rad_s * omega_rad_s / g_m_s2;
  if (!depth_m) return k_deep;
  const double h = *depth_m;
  if (!(h > 0.0) || !std::isfinite(h)) throw InputError("water depth: expected a positive number of metres, found " + Num(h));
  if (omega_rad_s == 0.0) return 0.0;
  // Newton on f(k) = k tanh(kh) - K from the larger of the deep and shallow estimates (f convex
  // and increasing in k: Newton from above converges monotonically).
  double k = std::max(k_deep, omega_rad_s / std::sqrt(g_m_s2 * h));
  for (int it = 0; it < 100; ++it) {
    const double t = std::tanh(k * h);
    const double f = k * t - k_deep;
    const double df = t + k * h * (1.0 - t * t);
    const double step = f / df;
    k -= step;
    if (std::abs(step) <= 1e-15 * k) break;
  }
  return k;
}

void Spectrum::Validate() const {
  if (!(hs_m > 0.0) || !std::isfinite(hs_m)) throw InputError("wave spectrum: expected hs_m > 0, found " + Num(hs_m));
  if (!(tp_s > 0.0) || !std::isfinite(tp_s)) throw InputError("wave spectrum: expected tp_s > 0, found " + Num(tp_s));
  if (kind == SpectrumKind::kJonswap && (!(gamma >= 1.0) || !std::isfinite(gamma)))
    throw InputError("wave spectrum: expected a JONSWAP gamma >= 1, found " + Num(gamma));
}

namespace {

// The spectrum's shape without scale: omega^-5 exp(-5/4 (wp/w)^4) gamma^r.
double Shape(double w, double wp, double gamma) {
  if (w <= 0.0) return 0.0;
  const double x = wp / w;
  const double base = std::pow(w, -5.0) * std::exp(-1.25 * x * x * x * x);
  if (gamma == 1.0) return base;
  const double sigma = w <= wp ? 0.07 : 0.09;
  const double d = (w - wp) / (sigma * wp);
  return base * std::pow(gamma, std::exp(-0.5 * d * d));
}

// Integral of the shape over (0, inf): Simpson on the substitution w = wp / s (s in (0, 4]: beyond,
// exp(-5/4 s^4) < 1e-138), refined until two passes agree to 1e-12.
double ShapeIntegral(double wp, double gamma) {
  // int_0^inf S(w) dw = int_0^smax S(wp / s) wp / s^2 ds.
  auto f = [&](double s) { return s <= 0.0 ? 0.0 : Shape(wp / s, wp, gamma) * wp / (s * s); };
  const double a = 0.0, b = 4.0;
  double previous = 0.0;
  for (int n = 256; n <= (1 << 22); n *= 2) {
    const double h = (b - a) / n;
    double sum = f(a) + f(b);
    for (int i = 1; i < n; ++i) sum += f(a + i * h) * (i % 2 ? 4.0 : 2.0);
    const double value = sum * h / 3.0;
    if (n > 256 && std::abs(value - previous) <= 1e-12 * std::abs(value)) return value;
    previous = value;
  }
  return previous;
}

// [0, 1) from the generator's 64 bits: the top 53 bits over 2^53 (the same on every machine,
// unlike std::uniform_real_distribution, whose algorithm the standard leaves open).
double Uniform(std::mt19937_64& gen) { return static_cast<double>(gen() >> 11) * 0x1.0p-53; }

}  // namespace

double Spectrum::Density(double omega_rad_s) const {
  const double wp = 2.0 * std::numbers::pi / tp_s;
  const double g = kind == SpectrumKind::kPiersonMoskowitz ? 1.0 : gamma;
  if (scale_ == 0.0) scale_ = m0() / ShapeIntegral(wp, g);
  return scale_ * Shape(omega_rad_s, wp, g);
}

Sea::Sea(std::vector<WaveComponent> components, std::optional<double> depth_m, double rho_kg_m3, double g_m_s2)
    : components_(std::move(components)), depth_(depth_m), rho_(rho_kg_m3), g_(g_m_s2) {
  if (!(rho_ > 0.0) || !(g_ > 0.0)) throw InputError("sea: expected rho and g positive, found rho " + Num(rho_) + ", g " + Num(g_));
  for (std::size_t j = 0; j < components_.size(); ++j) {
    const auto& c = components_[j];
    if (!std::isfinite(c.amplitude_m) || c.amplitude_m < 0.0 || !std::isfinite(c.omega_rad_s) || c.omega_rad_s <= 0.0 ||
        !std::isfinite(c.heading_rad) || !std::isfinite(c.phase_rad) || !std::isfinite(c.wavenumber_per_m) || c.wavenumber_per_m <= 0.0)
      throw InputError("sea: wave component " + std::to_string(j + 1) + " needs a finite amplitude >= 0, omega > 0 and k > 0; found a " +
                       Num(c.amplitude_m) + " m, omega " + Num(c.omega_rad_s) + " rad/s, k " + Num(c.wavenumber_per_m) + " 1/m");
    kx_.push_back(c.wavenumber_per_m * std::cos(c.heading_rad));
    ky_.push_back(c.wavenumber_per_m * std::sin(c.heading_rad));
    crest_bound_ += c.amplitude_m;
    if (depth_) depth_factor_.push_back(1.0 / (1.0 + std::exp(-2.0 * c.wavenumber_per_m * *depth_)));
  }
}

Sea Sea::Regular(double amplitude_m, double period_s, double heading_rad, std::optional<double> depth_m, double rho_kg_m3, double g_m_s2,
                 double phase_rad) {
  if (!(amplitude_m >= 0.0) || !std::isfinite(amplitude_m)) throw InputError("regular wave: expected amplitude_m >= 0, found " + Num(amplitude_m));
  if (!(period_s > 0.0) || !std::isfinite(period_s)) throw InputError("regular wave: expected period_s > 0, found " + Num(period_s));
  if (amplitude_m == 0.0) return Sea({}, depth_m, rho_kg_m3, g_m_s2);
  WaveComponent c;
  c.amplitude_m = amplitude_m;
  c.omega_rad_s = 2.0 * std::numbers::pi / period_s;
  c.wavenumber_per_m = Wavenumber(c.omega_rad_s, depth_m, g_m_s2);
  c.heading_rad = heading_rad;
  c.phase_rad = phase_rad;
  return Sea({c}, depth_m, rho_kg_m3, g_m_s2);
}

Sea Sea::Irregular(const Spectrum& spectrum, double heading_rad, double duration_s, std::uint64_t seed, std::optional<double> depth_m,
                   double rho_kg_m3, double g_m_s2, std::size_t n) {
  spectrum.Validate();
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) throw InputError("irregular sea: expected a duration > 0 s, found " + Num(duration_s));
  const double wp = 2.0 * std::numbers::pi / spectrum.tp_s;
  const double lo = 0.5 * wp, hi = 4.0 * wp;
  if (n == 0) {
    // 2 pi / dw >= 2 duration  <=>  n >= (hi - lo) duration / pi.
    n = static_cast<std::size_t>(std::ceil((hi - lo) * duration_s / std::numbers::pi));
    n = std::max<std::size_t>(n, 100);
  }
  const double dw = (hi - lo) / static_cast<double>(n);
  std::mt19937_64 gen(seed);
  std::vector<WaveComponent> comps;
  comps.reserve(n);
  for (std::size_t j = 0; j < n; ++j) {
    WaveComponent c;
    c.omega_rad_s = lo + (static_cast<double>(j) + Uniform(gen)) * dw;
    c.phase_rad = 2.0 * std::numbers::pi * Uniform(gen);
    c.amplitude_m = std::sqrt(2.0 * spectrum.Density(c.omega_rad_s) * dw);
    c.wavenumber_per_m = Wavenumber(c.omega_rad_s, depth_m, g_m_s2);
    c.heading_rad = heading_rad;
    comps.push_back(c);
  }
  return Sea(std::move(comps), depth_m, rho_kg_m3, g_m_s2);
}

double Sea::Elevation(double x, double y, double t) const {
  double eta = 0.0;
  for (std::size_t j = 0; j < components_.size(); ++j) {
    const auto& c = components_[j];
    eta += c.amplitude_m * detail::PhaseCos(c.omega_rad_s * t - kx_[j] * x - ky_[j] * y + c.phase_rad);
  }
  return eta;
}

double Sea::Pressure(double x, double y, double z, double t, double eta) const {
  if (z >= eta) return 0.0;
  double zs = z - eta;  // Wheeler: the water column [-h, eta] mapped onto [-h, 0]
  if (depth_) {
    const double h = *depth_;
    zs = (z - eta) * h / (h + eta);
  }
  double dyn = 0.0;
  for (std::size_t j = 0; j < components_.size(); ++j) {
    const auto& c = components_[j];
    const double k = c.wavenumber_per_m;
    double f;
    if (!depth_) {
      f = std::exp(k * zs);
    } else {
      const double h = *depth_;
      // cosh k(zs + h) / cosh kh without overflow for large kh.
      f = std::exp(k * zs) * (1.0 + std::exp(-2.0 * k * (zs + h))) / (1.0 + std::exp(-2.0 * k * h));
    }
    dyn += c.amplitude_m * f * detail::PhaseCos(c.omega_rad_s * t - kx_[j] * x - ky_[j] * y + c.phase_rad);
  }
  return rho_ * g_ * (dyn - z);
}

double Sea::PressureAt(double x, double y, double z, double t, double* eta_out) const {
  constexpr std::size_t kCache = 256;
  const std::size_t n = components_.size();
  if (n > kCache) {
    const double eta = Elevation(x, y, t);
    if (eta_out) *eta_out = eta;
    return Pressure(x, y, z, t, eta);
  }
  std::array<double, kCache> c;
  double eta = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const auto& w = components_[j];
    c[j] = w.amplitude_m * detail::PhaseCos(w.omega_rad_s * t - kx_[j] * x - ky_[j] * y + w.phase_rad);
    eta += c[j];
  }
  if (eta_out) *eta_out = eta;
  if (z >= eta) return 0.0;
  const double zs = depth_ ? (z - eta) * *depth_ / (*depth_ + eta) : z - eta;
  double dyn = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double k = components_[j].wavenumber_per_m;
    double f = std::exp(k * zs);
    if (depth_) f = f * (1.0 + std::exp(-2.0 * k * (zs + *depth_))) * depth_factor_[j];
    dyn += c[j] * f;
  }
  return rho_ * g_ * (dyn - z);
}

double Sea::LinearDynamicPressure(double x, double y, double z, double t) const {
  double dyn = 0.0;
  for (std::size_t j = 0; j < components_.size(); ++j) {
    const auto& c = components_[j];
    const double k = c.wavenumber_per_m;
    double f = std::exp(k * z);
    if (depth_) f = f * (1.0 + std::exp(-2.0 * k * (z + *depth_))) / (1.0 + std::exp(-2.0 * k * *depth_));
    dyn += c.amplitude_m * f * detail::PhaseCos(c.omega_rad_s * t - kx_[j] * x - ky_[j] * y + c.phase_rad);
  }
  return rho_ * g_ * dyn;
}

double Sea::SignificantHeight() const {
  double s = 0.0;
  for (const auto& c : components_) s += c.amplitude_m * c.amplitude_m;
  return 4.0 * std::sqrt(s / 2.0);
}

}  // namespace breach::runtime
