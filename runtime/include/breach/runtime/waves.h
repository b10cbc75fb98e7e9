// Incident waves for the time domain (docs/theory/runtime.md "Waves"): a sum of linear (Airy)
// components in deep or finite water, Wheeler-stretched above the mean level, as the nonlinear
// Froude-Krylov loads and the flooding need them: elevation, and pressure at any point under it.
//
// Conventions (docs/conventions.md): earth frame, z up, z = 0 the calm surface; a component
//   eta_j = a_j cos(omega_j t - k_j (x cos beta_j + y sin beta_j) + eps_j),
// i.e. Re{ a_j e^{i eps_j} e^{i omega_j t} e^{-i k_j (x cos beta + y sin beta)} } (e^{+i omega t}),
// beta the direction the waves travel towards (90 deg: beam sea from starboard), eps the phase
// lead of the crest at x = y = 0.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace breach::runtime {

struct WaveComponent {
  double amplitude_m = 0.0;
  double omega_rad_s = 0.0;
  double wavenumber_per_m = 0.0;  // from the dispersion relation at the sea's depth
  double heading_rad = 0.0;
  double phase_rad = 0.0;
};

// omega^2 = g k tanh(k h) solved for k (depth none: deep water, k = omega^2 / g). InputError for
// omega < 0 or a depth that is not positive.
double Wavenumber(double omega_rad_s, std::optional<double> depth_m, double g_m_s2);

enum class SpectrumKind { kJonswap, kPiersonMoskowitz };

// One-sided spectral density S(omega) (m^2 s/rad) of significant height hs and peak period tp:
// JONSWAP with peak enhancement gamma (sigma 0.07 below the peak, 0.09 above), scaled so that its
// zeroth moment is hs^2 / 16 exactly (the scale integrated once, numerically, to 1e-10);
// Pierson-Moskowitz is gamma = 1 (the two-parameter, ITTC form).
struct Spectrum {
  SpectrumKind kind = SpectrumKind::kJonswap;
  double hs_m = 0.0, tp_s = 0.0, gamma = 3.3;
  // InputError naming the field: hs and tp positive, gamma >= 1.
  void Validate() const;
  double Density(double omega_rad_s) const;
  // Zeroth moment of the density as normalised (hs^2 / 16).
  double m0() const { return hs_m * hs_m / 16.0; }

 private:
  mutable double scale_ = 0.0;  // alpha g^2 of the hs-normalised shape, computed on first use
};

namespace detail {

// cos x for the wave phases, inlined where the loads evaluate it at every hull vertex: x reduced
// by the nearest multiple n of pi/2 with pi/2 split in three parts (Cody and Waite; the first
// part's 33 bits keep n pi/2 exact for |n| < 2^20), then the minimax polynomials of sin and cos
// on [-pi/4, pi/4] (fdlibm's coefficients). Within 2 ulp of 1 of std::cos for |x| < 1.6e6
// (tests/test_nonlinear_loads.cpp); std::cos beyond.
inline double PhaseCos(double x) {
  if (!(std::abs(x) < 1.6e6)) return std::cos(x);
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2a = 1.57079632673412561417e+00, kPio2b = 6.07710050630396597660e-11, kPio2c = 2.02226624871116645580e-21;
  constexpr double kRound = 6755399441055744.0;  // 1.5 2^52: adding it rounds to the nearest whole number
  const double n = (x * kTwoOverPi + kRound) - kRound;
  const double r = ((x - n * kPio2a) - n * kPio2b) - n * kPio2c;
  const double z = r * r;
  const double c = 1.0 - 0.5 * z +
                   z * z * (4.16666666666666019037e-02 + z * (-1.38888888888741095749e-03 + z * (2.48015872894767294178e-05 + z * (-2.75573143513906633035e-07 + z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
  const double s = r + r * z * (-1.66666666666666324348e-01 + z * (8.33333333332248946124e-03 + z * (-1.98412698298579493134e-04 + z * (2.75573137070700676789e-06 + z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
  switch (static_cast<long long>(n) & 3) {
    case 0: return c;
    case 1: return -s;
    case 2: return -c;
    default: return s;
  }
}

}  // namespace detail

class Sea {
 public:
  Sea() = default;
  // depth none: deep water; rho and g for the pressure.
  Sea(std::vector<WaveComponent> components, std::optional<double> depth_m, double rho_kg_m3, double g_m_s2);

  // One regular wave of amplitude a (m) and period T (s) travelling towards heading (rad), crest at
  // the origin at t = phase / omega before 0 (phase = lead).
  static Sea Regular(double amplitude_m, double period_s, double heading_rad, std::optional<double> depth_m, double rho_kg_m3,
                     double g_m_s2, double phase_rad = 0.0);
  // An irregular long-crested sea from `spectrum`: n components, one in each of n equal bins over
  // [omega_lo, omega_hi] = [0.5, 4] omega_peak (99.5 % of m0 for Pierson-Moskowitz, more for gamma > 1), each
  // at a frequency drawn uniformly inside its bin and with a phase drawn uniformly in [0, 2 pi),
  // a_j = sqrt(2 S(omega_j) d omega). The frequencies are incommensurate, so the record does not
  // repeat; n = 0 takes the smallest count whose bin width d omega keeps 2 pi / d omega (the
  // period of an evenly spaced record) at least twice duration_s, and at least 100. The draws
  // come from the 64-bit Mersenne Twister seeded with `seed`, converted to [0, 1) by our own
  // rule (53 bits), so a seed gives the same sea on every machine.
  static Sea Irregular(const Spectrum& spectrum, double heading_rad, double duration_s, std::uint64_t seed, std::optional<double> depth_m,
                       double rho_kg_m3, double g_m_s2, std::size_t n = 0);

  const std::vector<WaveComponent>& components() const { return components_; }
  std::optional<double> depth_m() const { return depth_; }
  double rho() const { return rho_; }
  double g() const { return g_; }
  bool calm() const { return components_.empty(); }

  // Free-surface elevation at (x, y) and time t, m.
  double Elevation(double x, double y, double t) const;
  // Total pressure (hydrostatic + incident wave dynamic), Pa, at an earth-frame point under the
  // surface; eta the elevation there (Elevation(x, y, t), passed in because the caller has it).
  // Wheeler stretching: the linear profile is evaluated at z_s = (z - eta) h / (h + eta) (deep
  // water: z - eta), so p = 0 on the surface itself and the linear pressure is recovered as
  // a -> 0. Above the surface (z > eta) the water is absent: 0.
  double Pressure(double x, double y, double z, double t, double eta) const;
  // Pressure(x, y, z, t, Elevation(x, y, t)) in one pass over the components (each phase's
  // cosine computed once).
  // eta_out, when given, receives the elevation Elevation(x, y, t).
  double PressureAt(double x, double y, double z, double t, double* eta_out = nullptr) const;
  // The linear (small-amplitude) dynamic pressure at z <= 0 without stretching: rho g sum a_j
  // f_j(z) cos(theta_j), f = e^{kz} or cosh k(z + h) / cosh kh. For the linear checks.
  double LinearDynamicPressure(double x, double y, double z, double t) const;
  // Significant height of the components, 4 sqrt(sum a_j^2 / 2).
  double SignificantHeight() const;
  // The sum of the amplitudes: no point of the surface is higher (0 for calm water), m.
  double CrestBound() const { return crest_bound_; }

 private:
  std::vector<WaveComponent> components_;
  std::optional<double> depth_;
  double rho_ = 1025.0, g_ = 9.80665;
  // Per component: cos and sin of heading, for the phase.
  std::vector<double> kx_, ky_;
  double crest_bound_ = 0.0;
  std::vector<double> depth_factor_;  // finite depth: 1 / (1 + e^{-2 k h}) per component
};

}  // namespace breach::runtime
