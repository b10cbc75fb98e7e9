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

// The fast form used in assembly (docs/theory/bem.md, "fast wave term"), exact in its analysis:
//   F(a, v) = e^v [F0(a) - I(a, b)],  b = -v,  F0(a) = F(a, 0) = -(pi/2) (H0(a) + Y0(a)),
//   I(a, b) = integral over [0, b] of e^u / sqrt(a^2 + u^2) du,
// from dF/dv = F + 1/rho (rho = sqrt(a^2 + v^2)). F0 comes from a table of its regular part
// F0 + ln(a) J0(a) (power series in long double, Struve asymptotics beyond a = 20); I from its
// power series in u (a < b) or Gauss-Legendre (a >= b); beyond rho = 30 the asymptotic expansion
// F = -pi e^v Y0(a) - sum m! P_m(b / rho) / rho^(m+1). Relative accuracy about 1e-9 (tested against
// DeepWaveFunction) at a cost of about 0.1 us.
struct FastDeepTerm {
  double f = 0.0, df_da = 0.0, df_dv = 0.0;  // as DeepWaveTerm
  double j0 = 0.0, j1 = 0.0;                 // J0(a), J1(a), for the imaginary part
  double exp_v = 0.0;                        // e^v
};
FastDeepTerm FastDeepWaveFunction(double a, double v);

// Bessel J0, J1 (and Y0, Y1 for a > 0): tables below a = 32, Hankel's asymptotic series beyond.
void BesselJ01(double x, double& j0, double& j1);
void BesselY01(double x, double& y0, double& y1);

}  // namespace breach::bem
