#include "breach/bem/green_deep.h"

#include <cmath>
#include <limits>
#include <vector>

#include "breach/bem/quadrature.h"
#include "breach/core/error.h"
#include "breach/core/units.h"

namespace breach::bem {

using cd = std::complex<double>;

cd ExpIntE1(cd z) {
  constexpr double kEulerGamma = 0.57721566490153286061;
  const double az = std::abs(z);
  if (az == 0.0) throw core::NumericalError("E1(0) is infinite");
  if (az <= 5.0 || (z.real() < 0 && std::abs(z.imag()) < 2.0 && az < 40.0)) {
    // E1(z) = -gamma - log z - sum_{n >= 1} (-z)^n / (n n!) (Abramowitz & Stegun 5.1.11)
    cd sum = 0.0, term = 1.0;
    for (int n = 1; n < 600; ++n) {
      term *= -z / static_cast<double>(n);
      const cd add = term / static_cast<double>(n);
      sum += add;
      if (std::abs(add) < 1e-17 * std::abs(sum)) break;
    }
    return -kEulerGamma - std::log(z) - sum;
  }
  // Continued fraction E1(z) = e^{-z} / (z + 1 - 1/(z + 3 - 4/(z + 5 - ...))) (A&S 5.1.22), Lentz.
  cd b = z + 1.0, c = 1.0 / 1e-300, d = 1.0 / b, h = d;
  for (int i = 1; i < 20000; ++i) {
    const double an = -static_cast<double>(i) * static_cast<double>(i);
    b += 2.0;
    d = 1.0 / (an * d + b);
    c = b + an / c;
    const cd del = c * d;
    h *= del;
    if (std::abs(del - 1.0) < 1e-16) break;
  }
  return h * std::exp(-z);
}

DeepWaveTerm DeepWaveFunction(double a, double v) {
  if (!(a >= 0.0) || !(v <= 0.0) || (a == 0.0 && v == 0.0))
    throw core::NumericalError("deep-water wave function outside its domain (a >= 0, v <= 0, not both 0)");
  // Subintervals of phi in [0, pi/2]: graded towards phi = 0 (w close to the real axis, where the
  // integrand varies on the scale |v| / a), then no longer than 1 / a (oscillation e^{i a sin phi}).
  const double half_pi = 0.5 * core::kPi;
  const double h_max = std::min(0.2, 1.0 / std::max(a, 1e-12));
  double h0 = a > 0 ? std::min(h_max, 0.25 * std::max(std::abs(v), 1e-9) / a) : h_max;
  std::vector<double> edges{0.0};
  double x = 0.0, h = h0;
  while (x < half_pi) {
    x = std::min(half_pi, x + h);
    edges.push_back(x);
    h = std::min(h_max, 2.0 * h);
  }
  DeepWaveTerm out;
  const cd ipi(0.0, core::kPi);
  double f = 0.0, fa = 0.0;
  const auto& rule = GaussLegendre01<16>();
  for (std::size_t s = 0; s + 1 < edges.size(); ++s) {
    const double lo = edges[s], len = edges[s + 1] - lo;
    for (int k = 0; k < 16; ++k) {
      const double phi = lo + rule.x[static_cast<std::size_t>(k)] * len, wgt = rule.w[static_cast<std::size_t>(k)] * len;
      const double sp = std::sin(phi);
      const cd w(v, a * sp);
      const cd g = std::exp(w) * (ExpIntE1(w) + ipi);
      f += wgt * g.real();
      // d/dw [e^w (E1(w) + i pi)] = e^w (E1(w) + i pi) - 1/w;  dw/da = i sin(phi)
      const cd dg = g - 1.0 / w;
      fa += wgt * (cd(0.0, sp) * dg).real();
    }
  }
  out.f = 2.0 / core::kPi * f;
  out.df_da = 2.0 / core::kPi * fa;
  // dF/dv = F + 1 / sqrt(a^2 + v^2) exactly (the t-integral of e^{tv} J0(ta)).
  out.df_dv = out.f + 1.0 / std::hypot(a, v);
  return out;
}

DeepWavePart InfiniteDepthWavePart(double k, double r, double v) {
  const DeepWaveTerm t = DeepWaveFunction(k * r, k * v);
  const double e = std::exp(k * v);
  const double j0 = std::cyl_bessel_j(0.0, k * r), j1 = std::cyl_bessel_j(1.0, k * r);
  DeepWavePart out;
  const cd i(0.0, 1.0);
  out.w = 2.0 * k * t.f - 2.0 * core::kPi * i * k * e * j0;
  out.dw_dr = 2.0 * k * k * t.df_da + 2.0 * core::kPi * i * k * k * e * j1;
  out.dw_dv = 2.0 * k * k * t.df_dv - 2.0 * core::kPi * i * k * k * e * j0;
  return out;
}

}  // namespace breach::bem
