// The wave part of the infinite-depth free-surface Green function (first step of the finite-
// frequency solver; docs/theory/bem.md). Time convention e^{+i omega t} (docs/conventions.md).
//
//   G(x, xi) = 1/r + 1/r1 + W(R, V),   W = 2K F(KR, KV) - 2 pi i K e^{KV} J0(KR),
//   F(a, v) = PV integral over t from 0 to infinity of e^{t v} J0(t a) / (t - 1) dt,
// with K = omega^2 / g, R the horizontal distance, V = z + zeta <= 0, r1 the distance to the image
// of xi in the free surface. F is computed from its angular representation
//   F(a, v) = (2/pi) integral over [0, pi/2] of Re{ e^w (E1(w) + i pi) } dphi,  w = v + i a sin(phi),
// by graded Gauss-Legendre quadrature, with E1 of complex argument by its series (|w| small) or
// continued fraction. Accurate to about 1e-9 relative over 1e-3 <= a <= 300, -300 <= v < 0; slow
// (hundreds of E1 evaluations per call): the tabulated or approximated form for assembly is to come.
#pragma once

#include <complex>

namespace breach::bem {

// Exponential integral E1(z), principal branch (cut along the negative real axis).
std::complex<double> ExpIntE1(std::complex<double> z);

struct DeepWaveTerm {
  double f = 0.0, df_da = 0.0, df_dv = 0.0;  // F and its derivatives (non-dimensional)
};
// F(a, v) for a >= 0, v < 0 (v = 0 is allowed for a > 0).
DeepWaveTerm DeepWaveFunction(double a, double v);

struct DeepWavePart {
  std::complex<double> w, dw_dr, dw_dv;  // W and its derivatives with respect to R and V (1/m, 1/m^2)
};
DeepWavePart InfiniteDepthWavePart(double wavenumber_per_m, double r_m, double v_m);

}  // namespace breach::bem
