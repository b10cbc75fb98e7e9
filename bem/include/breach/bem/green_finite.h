// The wave part of the finite-depth free-surface Green function (docs/theory/bem.md, "finite
// depth"). Time convention e^{+i omega t} (docs/conventions.md); free surface z = 0, rigid bottom
// z = -h; nu = omega^2 / g; k0 the real root of k tanh(k h) = nu.
//
//   G(x, xi) = 1/r + 1/r1 + 1/r2 + W(R, z, zeta),
// r1 the distance to the image of xi in the free surface (zeta -> -zeta), r2 to its image in the
// bottom (zeta -> -2h - zeta). From the Wehausen-Laitone integral, with v1 = z + zeta,
// v2 = -(z + zeta) - 4h, v3 = z - zeta - 2h, v4 = zeta - z - 2h and f(k) = (k + nu) / D(k),
// D(k) = (k - nu) - (k + nu) e^{-2kh}:
//   W = PV integral of [f(k) - 1] e^{k v1} J0(kR) dk + sum over j = 2..4 of PV integral of f(k) e^{k vj} J0(kR) dk
//       - i pi M0 cosh k0(z + h) cosh k0(zeta + h) J0(k0 R),   M0 = 2 (k0^2 - nu^2) / ((k0^2 - nu^2) h + nu).
// The fast form used in assembly splits off the infinite-depth term of the same nu, which carries
// the logarithmic singularity, and tabulates what is left, a smooth real function of (R, v1) plus
// one of (R, z - zeta):
//   Re W = 2 nu F(nu R, nu v1) + C1(R, v1) + C2(R, |z - zeta|),
//   C1 = PV integral of E(k) e^{k v1} J0 dk + H(R, v2),   E = f - (k + nu)/(k - nu) = (k + nu)^2 e^{-2kh} / (D (k - nu)),
//   C2 = H(R, v3) + H(R, v4),   H(R, v) = 1/sqrt(R^2 + v^2) + PV integral of [f - 1] e^{k v} J0 dk   (v <= -h),
// all of whose integrands decay at least like e^{-kh}: the tables' nodes come from Gauss-Legendre
// quadrature with the poles at nu and k0 subtracted, and bicubic Hermite interpolation (values
// and derivatives at the nodes) gives W between them.
#pragma once

#include <array>
#include <complex>
#include <limits>
#include <vector>

namespace breach::bem {

// k0 with k0 tanh(k0 h) = nu (Newton from the deep- or shallow-water value), nu > 0, h > 0.
double FiniteDepthWavenumber(double nu_per_m, double depth_m);
// The first n roots k_m of k tan(k h) = -nu, k_m in ((m - 1/2) pi / h, m pi / h).
std::vector<double> EvanescentWavenumbers(double nu_per_m, double depth_m, int n);

struct FiniteDepthWavePart {
  std::complex<double> w;                     // W (1/m)
  std::complex<double> dw_dr, dw_dzeta, dw_dz;  // derivatives with respect to R, the source depth zeta, the field depth z (1/m^2)
};

// Reference evaluations (slow; tests and checks):
// John's eigenfunction series, for R > 0 (terms until they fall below 1e-15 of the sum).
FiniteDepthWavePart FiniteDepthWaveJohn(double nu, double depth, double r, double z, double zeta);
// Direct Gauss-Legendre quadrature of the Wehausen-Laitone integral (the pole at k0 subtracted),
// for z + zeta < 0.
FiniteDepthWavePart FiniteDepthWaveIntegral(double nu, double depth, double r, double z, double zeta);

// The fast form for one frequency and depth, over R in [0, r_max], z and zeta in [z_min, 0]:
// the tables for R <= h and, beyond (when r_max > h), John's series with its Bessel functions
// tabulated in one variable and its depth factors per point (Profile), the Rankine terms taken
// off in closed form. The tables' cost then no longer grows with (r_max / h)^2.
class FiniteDepthGreen {
 public:
  // Throws InputError for nu <= 0, depth <= 0, r_max < 0 or z_min outside [-depth, 0).
  // john_beyond_depth = false keeps the tables over the whole range (tests). k0_per_m: the
  // incident wavenumber when the caller has solved it (WaveCondition), else 0 (solved here).
  FiniteDepthGreen(double nu_per_m, double depth_m, double r_max_m, double z_min_m, bool john_beyond_depth = true, double k0_per_m = 0.0);

  // Points outside the covered range throw InputError.
  FiniteDepthWavePart Evaluate(double r, double z, double zeta) const;
  // The depth factors of one point: e^{k0 z} (1 + e^{-2 k0 (z + h)}) and tanh k0 (z + h), which the
  // imaginary part needs, and cos, sin k_m (z + h) of the evanescent modes when John's series is
  // in use; computed once per point, they save the exponentials and cosines of every pair.
  static constexpr int kMaxModes = 10;  // k_m R <= 30 at R = h keeps m <= 10
  struct Profile {
    double p = 0.0, t = 0.0;
    int modes = 0;
    std::array<double, kMaxModes> c{}, s{};
  };
  Profile DepthProfile(double z) const;
  FiniteDepthWavePart Evaluate(double r, double z, double zeta, const Profile& pz, const Profile& pzeta) const;

  double nu() const { return nu_; }
  double k0() const { return k0_; }
  double depth() const { return depth_; }
  std::size_t table_nodes() const { return (c1_.values.size() + c2_.values.size()) / 4; }
  // R from which John's series is used (infinity when the tables cover the whole range).
  double john_from() const { return r_john_; }

 private:
  struct Table {
    double x0 = 0.0, y0 = 0.0, dx = 1.0, dy = 1.0;
    int nx = 0, ny = 0;
    std::vector<double> values;  // per node: f, f_x, f_y, f_xy
    std::vector<double> coef;    // per cell: the bicubic's 16 coefficients a_pq of s^p t^q (local 0..1)
    void Build();                // coef from values
    void Lookup(double x, double y, double& f, double& fx, double& fy) const;
  };
  // A pair of functions (f, g) on a uniform grid in x with their derivatives, cubic Hermite.
  struct Pair1d {
    double x0 = 0.0, dx = 1.0;
    int n = 0;
    std::vector<double> nodes;  // per node: f, f', g, g'
    void Lookup(double x, double& f, double& g) const;
  };
  FiniteDepthWavePart EvaluateJohn(double r, double z, double zeta, const Profile& pz, const Profile& pzeta) const;
  Profile BasicProfile(double z) const;
  double nu_, k0_, depth_, z_min_ = 0.0, r_max_ = 0.0;
  double residue_scale_;  // 2 k0^2 / ((1 + e^{-2 k0 h})^2 ((k0^2 - nu^2) h + nu))
  Table c1_, c2_;  // C1(R, v1) on v1 in [2 z_min, 0]; C2(R, u) on u = |z - zeta| in [0, -z_min]
  double r_john_;
  std::vector<double> km_, amp_;  // evanescent wavenumbers and 4 (k^2 + nu^2) / ((k^2 + nu^2) h - nu)
  Pair1d y01_, k01_;              // (U0, U1), Y0 and Y1 less their singular parts, on [k0 h, k0 r_max]; (K0, K1) on [k_1 h, 30]
};

}  // namespace breach::bem
