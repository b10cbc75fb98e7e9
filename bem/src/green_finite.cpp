// The finite-depth wave part (green_finite.h, docs/theory/bem.md "finite depth"): wavenumbers,
// John's series and the direct integral as references, and the tabulated form for assembly.
#include "breach/bem/green_finite.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "breach/bem/green_deep.h"
#include "breach/bem/quadrature.h"
#include "breach/core/error.h"
#include "breach/core/units.h"

namespace breach::bem {

namespace {

constexpr double kPi = core::kPi;
// Table spacing over the variation scale: bicubic Hermite error ~ (step / scale)^4 / 384 in the
// value and ~ (step / scale)^3 / 24 in the gradient (tested against John's series).
constexpr double kStepPerScale = 0.05;
using Quad = std::array<double, 4>;  // an integral and its derivatives: f, f_R, f_v, f_Rv

// e^{kv} J0(kR) and its derivatives with respect to R and v.
Quad Kernel(double k, double r, double v) {
  double j0, j1;
  BesselJ01(k * r, j0, j1);
  const double e = std::exp(k * v);
  return {e * j0, -k * e * j1, k * e * j0, -k * k * e * j1};
}

struct Pole {
  double k, residue;  // a simple pole of the amplitude and its residue
};

// PV integral over k in [0, infinity) of a(k) e^{kv} J0(kR) (and derivatives), a(k) with simple
// poles on the positive axis, a(k) e^{kv} decaying at least like e^{-k decay} (decay >= h). The poles are
// subtracted (a(k) K(k) - sum res K(k_p) / (k - k_p) is regular) and their PV over [0, K_max]
// added in closed form; 16-point Gauss-Legendre on pieces no wider than the oscillation of J0.
template <class Amplitude>
Quad PvTransform(const Amplitude& a, std::vector<Pole> poles, double r, double v, double decay, double max_width) {
  // Poles beyond the truncation carry at most e^{-46} of the integrand's scale (in E the pair at
  // nu and k0 nearly cancels there as well): leave them out and keep the nodes below them.
  double kmax = 46.0 / decay;
  std::erase_if(poles, [&](const Pole& p) { return p.k >= kmax / 1.5; });
  std::sort(poles.begin(), poles.end(), [](const Pole& p, const Pole& q) { return p.k < q.k; });
  std::vector<Quad> at_pole;
  for (const Pole& p : poles) at_pole.push_back(Kernel(p.k, r, v));
  std::vector<double> breaks{0.0};
  // Poles closer than 1e-8 k share one break: the regular integrand varies on the scale of k, not
  // of their distance, and Gauss nodes squeezed between them would lose it to round-off.
  for (const Pole& p : poles)
    if (p.k > breaks.back() * (1.0 + 1e-8)) breaks.push_back(p.k);
  breaks.push_back(kmax);
  // Piece width: the oscillation of J0(kR), the decay e^{-k decay} and the amplitude's own scale
  // (max_width) each change by a bounded amount across a piece.
  const double width = std::min({kmax / 16.0, r > 0.0 ? 2.5 / r : kmax, 3.0 / decay, max_width});
  const auto& rule = GaussLegendre01<16>();
  Quad sum{0.0, 0.0, 0.0, 0.0};
  for (std::size_t b = 0; b + 1 < breaks.size(); ++b) {
    const double lo = breaks[b], hi = breaks[b + 1];
    if (!(hi > lo)) continue;
    const int pieces = std::max(1, static_cast<int>(std::ceil((hi - lo) / width)));
    const double h = (hi - lo) / pieces;
    for (int piece = 0; piece < pieces; ++piece)
      for (std::size_t q = 0; q < rule.x.size(); ++q) {
        const double k = lo + h * (piece + rule.x[q]);
        const double amp = a(k);
        const Quad ker = Kernel(k, r, v);
        for (int c = 0; c < 4; ++c) {
          double value = amp * ker[static_cast<std::size_t>(c)];
          for (std::size_t p = 0; p < poles.size(); ++p) value -= poles[p].residue * at_pole[p][static_cast<std::size_t>(c)] / (k - poles[p].k);
          sum[static_cast<std::size_t>(c)] += h * rule.w[q] * value;
        }
      }
  }
  for (std::size_t p = 0; p < poles.size(); ++p) {
    const double lg = std::log((kmax - poles[p].k) / poles[p].k);
    for (int c = 0; c < 4; ++c) sum[static_cast<std::size_t>(c)] += poles[p].residue * at_pole[p][static_cast<std::size_t>(c)] * lg;
  }
  return sum;
}

// 1/sqrt(R^2 + v^2) and its derivatives.
Quad InverseDistance(double r, double v) {
  const double rho2 = r * r + v * v, rho = std::sqrt(rho2), i3 = 1.0 / (rho * rho2);
  return {1.0 / rho, -r * i3, -v * i3, 3.0 * r * v * i3 / rho2};
}

struct Dispersion {
  double nu, h, k0, c0;  // c0: residue of f(k) = (k + nu) / D(k) at k0
  double q;              // e^{-2 k0 h}
  double m0_denominator;  // (k0^2 - nu^2) h + nu
  // k0_given > 0: the root of k0 tanh(k0 h) = nu already solved by the caller (WaveCondition).
  Dispersion(double nu_, double h_, double k0_given = 0.0) : nu(nu_), h(h_) {
    k0 = k0_given > 0.0 ? k0_given : FiniteDepthWavenumber(nu, h);
    q = std::exp(-2.0 * k0 * h);
    const double dprime = 1.0 - q + 2.0 * h * (k0 + nu) * q;
    c0 = (k0 + nu) / dprime;
    const double sech2 = 4.0 * q / ((1.0 + q) * (1.0 + q));  // 1 - tanh^2(k0 h)
    m0_denominator = k0 * k0 * sech2 * h + nu;
  }
  double D(double k) const { return (k - nu) - (k + nu) * std::exp(-2.0 * k * h); }
  // f(k) - 1 = (2 nu + (k + nu) e^{-2kh}) / D(k)
  double FMinusOne(double k) const { return (2.0 * nu + (k + nu) * std::exp(-2.0 * k * h)) / D(k); }
  // E(k) = f(k) - (k + nu) / (k - nu) = (k + nu)^2 e^{-2kh} / (D(k) (k - nu))
  double E(double k) const {
    const double e = std::exp(-2.0 * k * h);
    return (k + nu) * (k + nu) * e / (D(k) * (k - nu));
  }
  // M0 cosh k0(z + h) cosh k0(zeta + h), written without overflow, and tanh k0(z + h), tanh k0(zeta + h).
  double Residue(double z, double zeta, double& tz, double& tzeta) const {
    const double ez = std::exp(-2.0 * k0 * (z + h)), ezeta = std::exp(-2.0 * k0 * (zeta + h));
    tz = (1.0 - ez) / (1.0 + ez);
    tzeta = (1.0 - ezeta) / (1.0 + ezeta);
    return 2.0 * k0 * k0 * std::exp(k0 * (z + zeta)) * (1.0 + ez) * (1.0 + ezeta) / ((1.0 + q) * (1.0 + q) * m0_denominator);
  }
};

// f(k) varies on the scales 1/h (e^{-2kh}) and, in shallow water, k0 (D(k) ~ 2 (h k^2 - nu)).
double AmplitudeScale(const Dispersion& d) { return std::min(1.0 / d.h, 0.5 * d.k0); }

// H(R, v) = 1/rho + PV integral of (f - 1) e^{kv} J0, v <= -h (derivatives with respect to R, v).
Quad HTerm(const Dispersion& d, double r, double v) {
  Quad out = PvTransform([&](double k) { return d.FMinusOne(k); }, {{d.k0, d.c0}}, r, v, -v, AmplitudeScale(d));
  const Quad inv = InverseDistance(r, v);
  for (std::size_t c = 0; c < 4; ++c) out[c] += inv[c];
  return out;
}

Quad C1Node(const Dispersion& d, double r, double v1) {
  Quad out = PvTransform([&](double k) { return d.E(k); }, {{d.k0, d.c0}, {d.nu, -2.0 * d.nu}}, r, v1, 2.0 * d.h - v1, AmplitudeScale(d));
  const Quad h2 = HTerm(d, r, -v1 - 4.0 * d.h);  // d v2 / d v1 = -1
  out[0] += h2[0];
  out[1] += h2[1];
  out[2] -= h2[2];
  out[3] -= h2[3];
  return out;
}

Quad C2Node(const Dispersion& d, double r, double u) {
  const Quad a = HTerm(d, r, u - 2.0 * d.h), b = HTerm(d, r, -u - 2.0 * d.h);
  return {a[0] + b[0], a[1] + b[1], a[2] - b[2], a[3] - b[3]};
}

void CheckArguments(double nu, double h) {
  if (!(nu > 0.0) || !std::isfinite(nu)) throw core::InputError("bem: finite-depth Green function needs omega^2/g > 0 (got " + std::to_string(nu) + " 1/m)");
  if (!(h > 0.0) || !std::isfinite(h)) throw core::InputError("bem: the water depth must be positive and finite (got " + std::to_string(h) + " m)");
}

}  // namespace

double FiniteDepthWavenumber(double nu, double h) {
  CheckArguments(nu, h);
  // Newton on g(k) = k tanh(kh) - nu from max(nu, sqrt(nu / h)), which lies below the root
  // (tanh x < 1 and tanh x < x).
  double k = std::max(nu, std::sqrt(nu / h));
  for (int it = 0; it < 100; ++it) {
    const double t = std::tanh(k * h);
    const double g = k * t - nu, dg = t + k * h * (1.0 - t * t);
    const double step = g / dg;
    k -= step;
    if (std::abs(step) <= 1e-15 * k) break;
  }
  return k;
}

std::vector<double> EvanescentWavenumbers(double nu, double h, int n) {
  CheckArguments(nu, h);
  std::vector<double> out;
  const double c = nu * h;
  for (int m = 1; m <= n; ++m) {
    // x sin x + c cos x = 0 on ((m - 1/2) pi, m pi): bisection to a bracket, then Newton.
    double lo = (m - 0.5) * kPi, hi = m * kPi;
    auto g = [&](double x) { return x * std::sin(x) + c * std::cos(x); };
    const double glo = g(lo);
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      if ((g(mid) > 0.0) == (glo > 0.0)) lo = mid;
      else hi = mid;
      if (hi - lo < 1e-13 * hi) break;
    }
    double x = 0.5 * (lo + hi);
    for (int it = 0; it < 3; ++it) {
      const double dg = std::sin(x) + x * std::cos(x) - c * std::sin(x);
      if (dg == 0.0) break;
      x -= g(x) / dg;
    }
    out.push_back(x / h);
  }
  return out;
}

FiniteDepthWavePart FiniteDepthWaveJohn(double nu, double h, double r, double z, double zeta) {
  CheckArguments(nu, h);
  if (!(r > 0.0)) throw core::InputError("bem: John's series needs R > 0");
  const Dispersion d(nu, h);
  double tz, tzeta;
  const double m = d.Residue(z, zeta, tz, tzeta);
  double y0, y1, j0, j1;
  BesselY01(d.k0 * r, y0, y1);
  BesselJ01(d.k0 * r, j0, j1);
  using C = std::complex<double>;
  const C bes(y0, j0), dbes(y1, j1);  // Y0 + i J0 and Y1 + i J1
  C w = -kPi * m * bes;
  C dr = kPi * m * d.k0 * dbes;
  C dzeta = -kPi * m * d.k0 * tzeta * bes;
  C dz = -kPi * m * d.k0 * tz * bes;
  // Evanescent modes: 4 (k^2 + nu^2) / ((k^2 + nu^2) h - nu) cos k(z + h) cos k(zeta + h) K0(kR),
  // until K0(k_m R) ~ e^{-k_m R} falls below 1e-17 (k_m ~ m pi / h).
  double re = 0.0, re_r = 0.0, re_zeta = 0.0, re_z = 0.0;
  const double wanted = 40.0 * h / (kPi * r) + 2.0;
  if (wanted > 2e6) throw core::InputError("bem: John's series needs R > 2e-5 h");
  const std::vector<double> ks = EvanescentWavenumbers(nu, h, static_cast<int>(wanted));
  for (auto it = ks.rbegin(); it != ks.rend(); ++it) {  // smallest terms first
    const double k = *it, kr = k * r;
    const double amp = 4.0 * (k * k + nu * nu) / ((k * k + nu * nu) * h - nu);
    const double cz = std::cos(k * (z + h)), czeta = std::cos(k * (zeta + h));
    const double sz = std::sin(k * (z + h)), szeta = std::sin(k * (zeta + h));
    const double k0v = std::cyl_bessel_k(0.0, kr), k1v = std::cyl_bessel_k(1.0, kr);
    re += amp * cz * czeta * k0v;
    re_r -= amp * cz * czeta * k * k1v;
    re_zeta -= amp * cz * szeta * k * k0v;
    re_z -= amp * sz * czeta * k * k0v;
  }
  // Remove the Rankine terms 1/r, 1/r1, 1/r2 (all with respect to R, zeta, z).
  auto inv = [](double rr, double dvz, double& f, double& fr, double& fv) {
    const double rho_ = std::hypot(rr, dvz);
    f = 1.0 / rho_;
    fr = -rr / (rho_ * rho_ * rho_);
    fv = -dvz / (rho_ * rho_ * rho_);
  };
  double f, fr, fv;
  inv(r, z - zeta, f, fr, fv);  // v = z - zeta: d/dz = +, d/dzeta = -
  re -= f;
  re_r -= fr;
  re_z -= fv;
  re_zeta += fv;
  inv(r, z + zeta, f, fr, fv);
  re -= f;
  re_r -= fr;
  re_z -= fv;
  re_zeta -= fv;
  inv(r, z + zeta + 2.0 * h, f, fr, fv);
  re -= f;
  re_r -= fr;
  re_z -= fv;
  re_zeta -= fv;
  FiniteDepthWavePart out;
  out.w = w + re;
  out.dw_dr = dr + re_r;
  out.dw_dzeta = dzeta + re_zeta;
  out.dw_dz = dz + re_z;
  return out;
}

FiniteDepthWavePart FiniteDepthWaveIntegral(double nu, double h, double r, double z, double zeta) {
  CheckArguments(nu, h);
  const double v1 = z + zeta;
  if (!(v1 < 0.0)) throw core::InputError("bem: the direct finite-depth integral needs z + zeta < 0");
  const Dispersion d(nu, h);
  // Integrand of W (the free-surface image 1/r1 = integral of e^{k v1} J0 removed):
  //   2 (k + nu) e^{-kh} cosh k(z + h) cosh k(zeta + h) / (k sinh kh - nu cosh kh) - e^{k v1},
  // written literally while kh is moderate; its derivatives in zeta and z by differentiating the
  // cosh factors. The pole at k0 has residue M0 cosh cosh (the same in every component's scale).
  auto amplitude = [&](double k, int which) {
    // which: 0 value, 1 d/dzeta, 2 d/dz (the R derivative comes from the kernel)
    const double cz = std::cosh(k * (z + h)), czeta = std::cosh(k * (zeta + h));
    const double sz = std::sinh(k * (z + h)), szeta = std::sinh(k * (zeta + h));
    const double den = k * std::sinh(k * h) - nu * std::cosh(k * h);
    const double pre = 2.0 * (k + nu) * std::exp(-k * h) / den;
    const double e1 = std::exp(k * v1);
    if (which == 0) return pre * cz * czeta - e1;
    if (which == 1) return pre * k * cz * szeta - k * e1;
    return pre * k * sz * czeta - k * e1;
  };
  double tz, tzeta;
  const double m = d.Residue(z, zeta, tz, tzeta);
  // The literal form (cosh and sinh of k h) overflows near k h = 710: the quadrature stops at
  // k = 46 / |z + zeta|, so |z + zeta| > h / 7 keeps k h below 340.
  const double decay = -v1;
  if (46.0 / decay * h > 340.0) throw core::InputError("bem: the direct finite-depth integral needs |z + zeta| > h / 7");
  // The amplitude carries the decay: PvTransform with v = 0 (kernel J0 alone).
  FiniteDepthWavePart out;
  const double res0 = m;  // residue of the value amplitude at k0 (the kernel J0(k0 R) applied by PvTransform)
  const Quad val = PvTransform([&](double k) { return amplitude(k, 0); }, {{d.k0, res0}}, r, 0.0, decay, AmplitudeScale(d));
  const Quad dze = PvTransform([&](double k) { return amplitude(k, 1); }, {{d.k0, res0 * d.k0 * tzeta}}, r, 0.0, decay, AmplitudeScale(d));
  const Quad dzz = PvTransform([&](double k) { return amplitude(k, 2); }, {{d.k0, res0 * d.k0 * tz}}, r, 0.0, decay, AmplitudeScale(d));
  double j0, j1;
  BesselJ01(d.k0 * r, j0, j1);
  out.w = std::complex<double>(val[0], -kPi * m * j0);
  out.dw_dr = std::complex<double>(val[1], kPi * m * d.k0 * j1);
  out.dw_dzeta = std::complex<double>(dze[0], -kPi * m * d.k0 * tzeta * j0);
  out.dw_dz = std::complex<double>(dzz[0], -kPi * m * d.k0 * tz * j0);
  return out;
}

FiniteDepthGreen::FiniteDepthGreen(double nu, double depth, double r_max, double z_min, bool john_beyond_depth, double k0_per_m)
    : nu_(nu), depth_(depth), r_john_(std::numeric_limits<double>::infinity()) {
  CheckArguments(nu, depth);
  if (!(r_max >= 0.0) || !std::isfinite(r_max)) throw core::InputError("bem: finite-depth table needs a horizontal range >= 0");
  if (!(z_min < 0.0) || z_min < -depth * (1.0 + 1e-12))
    throw core::InputError("bem: points at z = " + std::to_string(z_min) + " m lie below the sea bed at z = " + std::to_string(-depth) + " m");
  z_min = std::max(z_min, -depth);
  z_min_ = z_min;
  r_max_ = r_max;
  const Dispersion d(nu, depth, k0_per_m);
  k0_ = d.k0;
  residue_scale_ = 2.0 * d.k0 * d.k0 / ((1.0 + d.q) * (1.0 + d.q) * d.m0_denominator);
  // Node spacing: the tables vary on the scale of the first evanescent mode (h / pi) and, while
  // the parts oscillating with k0 are not negligible (their size is about e^{-k0 h}), of 1/k0.
  const double scale = d.k0 * depth > 23.0 ? depth / kPi : std::min(depth / kPi, 1.0 / d.k0);
  const double step = kStepPerScale * scale;
  auto setup = [&](Table& t, double x_extent, double y0, double y_extent) {
    t.x0 = 0.0;
    t.nx = std::max(2, static_cast<int>(std::ceil(x_extent / step)) + 1);
    t.dx = std::max(x_extent, 1e-9 * depth) / (t.nx - 1);
    t.y0 = y0;
    t.ny = std::max(2, static_cast<int>(std::ceil(y_extent / step)) + 1);
    t.dy = std::max(y_extent, 1e-9 * depth) / (t.ny - 1);
    t.values.assign(static_cast<std::size_t>(t.nx) * static_cast<std::size_t>(t.ny) * 4, 0.0);
  };
  // Beyond R = h John's series converges fast (its modes fall like e^{-m pi R / h}, ten of them
  // reach 1e-13 at R = h): the tables stop there.
  double table_extent = r_max;
  if (john_beyond_depth && r_max > depth) {
    r_john_ = depth;
    table_extent = depth;
    km_ = EvanescentWavenumbers(nu, depth, kMaxModes);
    for (double k : km_) amp_.push_back(4.0 * (k * k + nu * nu) / ((k * k + nu * nu) * depth - nu));
    // Bessel functions on uniform grids in their argument, step 0.02 (cubic Hermite error about
    // 0.02^4 / 384 = 4e-10 of the function's scale), the derivatives from the recurrences.
    constexpr double kBesselStep = 0.02;
    auto fill = [&](Pair1d& t, double x_from, double x_to, auto values) {
      t.x0 = x_from;
      t.n = std::max(2, static_cast<int>(std::ceil((x_to - x_from) / kBesselStep)) + 2);
      t.dx = kBesselStep;
      t.nodes.resize(static_cast<std::size_t>(t.n) * 4);
      for (int i = 0; i < t.n; ++i) {
        const auto v = values(x_from + i * t.dx);
        for (std::size_t c = 0; c < 4; ++c) t.nodes[static_cast<std::size_t>(i) * 4 + c] = v[c];
      }
    };
    // Y0 and Y1 less their singular parts, U0 = Y0 - (2/pi) ln(x) J0 and
    // U1 = Y1 - (2/pi) ln(x) J1 + 2 / (pi x), entire functions (k0 h is small in shallow water).
    fill(y01_, d.k0 * depth, d.k0 * r_max, [](double x) {
      double y0, y1, j0, j1;
      BesselY01(x, y0, y1);
      BesselJ01(x, j0, j1);
      const double l = 2.0 / kPi * std::log(x), c = 2.0 / kPi;
      const double dy0 = -y1, dy1 = y0 - y1 / x, dj0 = -j1, dj1 = j0 - j1 / x;
      return Quad{y0 - l * j0, dy0 - c * j0 / x - l * dj0, y1 - l * j1 + c / x, dy1 - c * j1 / x - l * dj1 - c / (x * x)};
    });
    fill(k01_, km_.front() * depth, 30.0, [](double x) {
      const double k0 = std::cyl_bessel_k(0.0, x), k1 = std::cyl_bessel_k(1.0, x);
      return Quad{k0, -k1, k1, -k0 - k1 / x};
    });
  }
  setup(c1_, table_extent, 2.0 * z_min, -2.0 * z_min);
  setup(c2_, table_extent, 0.0, -z_min);
  const int n1 = c1_.nx * c1_.ny, n2 = c2_.nx * c2_.ny;
#pragma omp parallel for schedule(dynamic, 4)
  for (int idx = 0; idx < n1 + n2; ++idx) {
    Table& t = idx < n1 ? c1_ : c2_;
    const int local = idx < n1 ? idx : idx - n1;
    const int i = local % t.nx, j = local / t.nx;
    const double x = t.x0 + i * t.dx;
    const double y = std::min(t.y0 + j * t.dy, idx < n1 ? 0.0 : -z_min);
    const Quad q = idx < n1 ? C1Node(d, x, std::min(y, 0.0)) : C2Node(d, x, y);
    for (std::size_t c = 0; c < 4; ++c) t.values[static_cast<std::size_t>(local) * 4 + c] = q[c];
  }
  c1_.Build();
  c2_.Build();
}

void FiniteDepthGreen::Table::Build() {
  // Cubic Hermite on [0, 1] in powers of s: value f0, f1 and scaled slopes d0, d1 give
  // c = H [f0, f1, d0, d1], and the bicubic's coefficients are A = H F H^T with F the corner data
  // (value, slope in y; slope in x, cross slope), all slopes scaled by the cell size.
  static constexpr double kH[4][4] = {{1, 0, 0, 0}, {0, 0, 1, 0}, {-3, 3, -2, -1}, {2, -2, 1, 1}};
  coef.assign(static_cast<std::size_t>(nx - 1) * static_cast<std::size_t>(ny - 1) * 16, 0.0);
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      double f[4][4];
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          const double* n = &values[(static_cast<std::size_t>(j + b) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i + a)) * 4];
          f[a][b] = n[0];
          f[a][2 + b] = n[2] * dy;
          f[2 + a][b] = n[1] * dx;
          f[2 + a][2 + b] = n[3] * dx * dy;
        }
      double* out = &coef[(static_cast<std::size_t>(j) * static_cast<std::size_t>(nx - 1) + static_cast<std::size_t>(i)) * 16];
      for (int p = 0; p < 4; ++p)
        for (int q = 0; q < 4; ++q) {
          double sum = 0.0;
          for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) sum += kH[p][a] * f[a][b] * kH[q][b];
          out[p * 4 + q] = sum;
        }
    }
}

void FiniteDepthGreen::Table::Lookup(double x, double y, double& f, double& fx, double& fy) const {
  double s = (x - x0) / dx, t = (y - y0) / dy;
  int i = static_cast<int>(std::floor(s)), j = static_cast<int>(std::floor(t));
  i = std::clamp(i, 0, nx - 2);
  j = std::clamp(j, 0, ny - 2);
  s -= i;
  t -= j;
  const double* a = &coef[(static_cast<std::size_t>(j) * static_cast<std::size_t>(nx - 1) + static_cast<std::size_t>(i)) * 16];
  // Horner in t for each power of s, then in s.
  double g[4], gt[4];
  for (int p = 0; p < 4; ++p) {
    const double* r = a + 4 * p;
    g[p] = ((r[3] * t + r[2]) * t + r[1]) * t + r[0];
    gt[p] = (3.0 * r[3] * t + 2.0 * r[2]) * t + r[1];
  }
  f = ((g[3] * s + g[2]) * s + g[1]) * s + g[0];
  fx = ((3.0 * g[3] * s + 2.0 * g[2]) * s + g[1]) / dx;
  fy = (((gt[3] * s + gt[2]) * s + gt[1]) * s + gt[0]) / dy;
}

void FiniteDepthGreen::Pair1d::Lookup(double x, double& f, double& g) const {
  double s = (x - x0) / dx;
  const int i = std::clamp(static_cast<int>(std::floor(s)), 0, n - 2);
  s -= i;
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0, h10 = (s3 - 2.0 * s2 + s) * dx, h01 = 3.0 * s2 - 2.0 * s3, h11 = (s3 - s2) * dx;
  const double* a = &nodes[static_cast<std::size_t>(i) * 4];
  f = h00 * a[0] + h10 * a[1] + h01 * a[4] + h11 * a[5];
  g = h00 * a[2] + h10 * a[3] + h01 * a[6] + h11 * a[7];
}

FiniteDepthGreen::Profile FiniteDepthGreen::BasicProfile(double z) const {
  const double e = std::exp(-2.0 * k0_ * (z + depth_));
  Profile out;
  out.p = std::exp(k0_ * z) * (1.0 + e);
  out.t = (1.0 - e) / (1.0 + e);
  return out;
}

FiniteDepthGreen::Profile FiniteDepthGreen::DepthProfile(double z) const {
  Profile out = BasicProfile(z);
  out.modes = static_cast<int>(km_.size());
  for (std::size_t m = 0; m < km_.size(); ++m) {
    out.c[m] = std::cos(km_[m] * (z + depth_));
    out.s[m] = std::sin(km_[m] * (z + depth_));
  }
  return out;
}

FiniteDepthWavePart FiniteDepthGreen::Evaluate(double r, double z, double zeta) const {
  if (r > r_john_) return Evaluate(r, z, zeta, DepthProfile(z), DepthProfile(zeta));
  return Evaluate(r, z, zeta, BasicProfile(z), BasicProfile(zeta));
}

FiniteDepthWavePart FiniteDepthGreen::EvaluateJohn(double r, double z, double zeta, const Profile& pz, const Profile& pzeta) const {
  if (pz.modes < static_cast<int>(km_.size()) || pzeta.modes < static_cast<int>(km_.size()))
    throw core::NumericalError("bem: finite-depth Green function beyond R = h needs the points' full depth profiles (DepthProfile)");
  // Propagating mode: -pi M0 cosh k0(z + h) cosh k0(zeta + h) (Y0 + i J0)(k0 R).
  const double k0 = k0_, m = residue_scale_ * pz.p * pzeta.p;
  const double x = k0 * r, l = 2.0 / kPi * std::log(x);
  double y0, y1, j0, j1;
  y01_.Lookup(x, y0, y1);
  BesselJ01(x, j0, j1);
  y0 += l * j0;
  y1 += l * j1 - 2.0 / (kPi * x);
  double re = -kPi * m * y0, re_r = kPi * m * k0 * y1, re_zeta = -kPi * m * k0 * pzeta.t * y0, re_z = -kPi * m * k0 * pz.t * y0;
  // Evanescent modes, amp_m cos k_m(z + h) cos k_m(zeta + h) K0(k_m R), while k_m R <= 30.
  for (std::size_t n = 0; n < km_.size(); ++n) {
    const double k = km_[n], xm = k * r;
    if (xm > 30.0) break;
    double kk0, kk1;
    k01_.Lookup(xm, kk0, kk1);
    const double a = amp_[n];
    re += a * pz.c[n] * pzeta.c[n] * kk0;
    re_r -= a * pz.c[n] * pzeta.c[n] * k * kk1;
    re_zeta -= a * pz.c[n] * pzeta.s[n] * k * kk0;
    re_z -= a * pz.s[n] * pzeta.c[n] * k * kk0;
  }
  // Less the Rankine terms 1/r, 1/r1, 1/r2, which the panel integrals carry.
  auto rankine = [&](double dv, double sign_z, double sign_zeta) {
    const double inv = 1.0 / std::sqrt(r * r + dv * dv), inv3 = inv * inv * inv;
    re -= inv;
    re_r += r * inv3;
    re_z += sign_z * dv * inv3;
    re_zeta += sign_zeta * dv * inv3;
  };
  rankine(z - zeta, 1.0, -1.0);
  rankine(z + zeta, 1.0, 1.0);
  rankine(z + zeta + 2.0 * depth_, 1.0, 1.0);
  FiniteDepthWavePart out;
  out.w = {re, -kPi * m * j0};
  out.dw_dr = {re_r, kPi * m * k0 * j1};
  out.dw_dzeta = {re_zeta, -kPi * m * k0 * pzeta.t * j0};
  out.dw_dz = {re_z, -kPi * m * k0 * pz.t * j0};
  return out;
}

FiniteDepthWavePart FiniteDepthGreen::Evaluate(double r, double z, double zeta, const Profile& pz, const Profile& pzeta) const {
  const double v1 = z + zeta, u = z - zeta, au = std::abs(u), su = u >= 0.0 ? 1.0 : -1.0;
  const double tol = 1e-9 * depth_;
  if (r > r_max_ + tol || z < z_min_ - tol || zeta < z_min_ - tol || z > tol || zeta > tol || !(r >= 0.0))
    throw core::InputError("bem: finite-depth Green function evaluated outside its table (R = " + std::to_string(r) + " m, z = " + std::to_string(z) +
                           " m, zeta = " + std::to_string(zeta) + " m)");
  if (r > r_john_) return EvaluateJohn(r, z, zeta, pz, pzeta);
  const FastDeepTerm f = FastDeepWaveFunction(nu_ * r, nu_ * std::min(v1, 0.0));
  double c1, c1r, c1v, c2, c2r, c2u;
  c1_.Lookup(r, v1, c1, c1r, c1v);
  c2_.Lookup(r, au, c2, c2r, c2u);
  const double two_nu = 2.0 * nu_;
  const double re = two_nu * f.f + c1 + c2;
  const double re_r = two_nu * nu_ * f.df_da + c1r + c2r;
  const double re_v = two_nu * nu_ * f.df_dv + c1v;
  // Imaginary part: -pi M0 cosh k0(z + h) cosh k0(zeta + h) J0(k0 R).
  const double k0 = k0_;
  const double m = residue_scale_ * pz.p * pzeta.p;
  double j0, j1;
  BesselJ01(k0 * r, j0, j1);
  FiniteDepthWavePart out;
  out.w = {re, -kPi * m * j0};
  out.dw_dr = {re_r, kPi * m * k0 * j1};
  out.dw_dzeta = {re_v - su * c2u, -kPi * m * k0 * pzeta.t * j0};
  out.dw_dz = {re_v + su * c2u, -kPi * m * k0 * pz.t * j0};
  return out;
}

}  // namespace breach::bem
