// Matched eigenfunction expansions for the heaving truncated cylinder (see analytic_cylinder.h).
// Written from the boundary-value problem; it shares no code with bem/.
#include "analytic_cylinder.h"

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

namespace breach::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

// I1(x) / I0(x) and K1(x) / K0(x), with their large-argument series where the functions
// themselves leave the range of double.
double RatioI(double x) {
  if (x < 500.0) return std::cyl_bessel_i(1.0, x) / std::cyl_bessel_i(0.0, x);
  return 1.0 - 0.5 / x - 0.125 / (x * x) - 0.125 / (x * x * x);
}
double RatioK(double x) {
  if (x < 500.0) return std::cyl_bessel_k(1.0, x) / std::cyl_bessel_k(0.0, x);
  return 1.0 + 0.5 / x - 0.125 / (x * x) + 0.125 / (x * x * x);
}

// k tanh(k h) = nu by bisection (the left side grows with k).
double PropagatingRoot(double nu, double h) {
  double lo = 0.0, hi = nu + 1.0 / h;
  while (hi * std::tanh(hi * h) < nu) hi *= 2.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mid * std::tanh(mid * h) < nu ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The m-th root of k tan(k h) = -nu, in ((m - 1/2) pi / h, m pi / h), by bisection.
double EvanescentRoot(double nu, double h, int m) {
  double lo = (m - 0.5) * kPi, hi = m * kPi;  // x = k h; f(x) = x sin x + nu h cos x
  auto f = [&](double x) { return x * std::sin(x) + nu * h * std::cos(x); };
  const double flo = f(lo);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((f(mid) > 0.0) == (flo > 0.0) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) / h;
}

}  // namespace

CylinderHeave TruncatedCylinderHeave(double a, double draft, double h, double omega, double g, double rho, int modes) {
  if (!(a > 0.0 && draft > 0.0 && h > draft && omega > 0.0 && modes > 0))
    throw std::invalid_argument("TruncatedCylinderHeave: need radius > 0, 0 < draft < depth, omega > 0, modes > 0");
  using C = std::complex<double>;
  const double b = h - draft, nu = omega * omega / g;
  const double k0 = PropagatingRoot(nu, h);
  if (k0 * h > 300.0) throw std::invalid_argument("TruncatedCylinderHeave: k0 h > 300 (use a smaller depth)");
  const int n_in = modes;
  const int n_out = static_cast<int>(std::ceil(modes * h / b)) + 20;
  // Exterior modes: wavenumber, normalisation, log-derivative of the radial function at r = a.
  std::vector<double> km(static_cast<std::size_t>(n_out) + 1), norm(km.size());
  std::vector<C> kappa(km.size());
  km[0] = k0;
  norm[0] = std::sqrt(0.5 * (h + std::sinh(2.0 * k0 * h) / (2.0 * k0)));
  const C h0(std::cyl_bessel_j(0.0, k0 * a), -std::cyl_neumann(0.0, k0 * a));
  const C h1(std::cyl_bessel_j(1.0, k0 * a), -std::cyl_neumann(1.0, k0 * a));
  kappa[0] = -k0 * h1 / h0;
  for (int m = 1; m <= n_out; ++m) {
    const double k = EvanescentRoot(nu, h, m);
    km[static_cast<std::size_t>(m)] = k;
    norm[static_cast<std::size_t>(m)] = std::sqrt(0.5 * (h + std::sin(2.0 * k * h) / (2.0 * k)));
    kappa[static_cast<std::size_t>(m)] = -k * RatioK(k * a);
  }
  // Interior modes.
  std::vector<double> lambda(static_cast<std::size_t>(n_in) + 1), gamma(lambda.size()), p(lambda.size());
  for (int n = 0; n <= n_in; ++n) {
    const double l = n * kPi / b;
    lambda[static_cast<std::size_t>(n)] = l;
    gamma[static_cast<std::size_t>(n)] = n == 0 ? 0.0 : l * RatioI(l * a);
    // P_n = int_0^b phi_p(a, s) cos(lambda_n s) ds
    p[static_cast<std::size_t>(n)] = n == 0 ? b * b / 6.0 - a * a / 4.0 : ((n % 2) ? -1.0 : 1.0) / (l * l);
  }
  // C_nm = int_0^b cos(lambda_n s) Z_m(s) ds
  Eigen::MatrixXd cm(n_in + 1, n_out + 1);
  for (int n = 0; n <= n_in; ++n) {
    const double sign = (n % 2) ? -1.0 : 1.0, l = lambda[static_cast<std::size_t>(n)];
    for (int m = 0; m <= n_out; ++m) {
      const double k = km[static_cast<std::size_t>(m)];
      const double v = m == 0 ? sign * k * std::sinh(k * b) / (k * k + l * l) : sign * k * std::sin(k * b) / (k * k - l * l);
      cm(n, m) = v / norm[static_cast<std::size_t>(m)];
    }
  }
  // b eps_n alpha_n - sum_p (sum_m C_nm C_pm / kappa_m) gamma_p alpha_p = -P_n - a / (2 b) sum_m C_nm C_0m / kappa_m
  Eigen::MatrixXcd mat(n_in + 1, n_in + 1);
  Eigen::VectorXcd rhs(n_in + 1);
  for (int n = 0; n <= n_in; ++n) {
    C r = -p[static_cast<std::size_t>(n)];
    for (int m = 0; m <= n_out; ++m) r -= a / (2.0 * b) * cm(n, m) * cm(0, m) / kappa[static_cast<std::size_t>(m)];
    rhs[n] = r;
    for (int q = 0; q <= n_in; ++q) {
      C s = 0.0;
      for (int m = 0; m <= n_out; ++m) s += cm(n, m) * cm(q, m) / kappa[static_cast<std::size_t>(m)];
      mat(n, q) = -s * gamma[static_cast<std::size_t>(q)] + (n == q ? b * (n == 0 ? 1.0 : 0.5) : 0.0);
    }
  }
  const Eigen::VectorXcd alpha = mat.partialPivLu().solve(rhs);
  // beta_0 = (1 / kappa_0) (-a / (2 b) C_00 + sum_p gamma_p C_p0 alpha_p)
  C beta0 = -a / (2.0 * b) * cm(0, 0);
  for (int q = 1; q <= n_in; ++q) beta0 += gamma[static_cast<std::size_t>(q)] * cm(q, 0) * alpha[q];
  beta0 /= kappa[0];
  // int_0^a phi(r, s = b) 2 pi r dr
  C bottom = (b * b * a * a / 2.0 - a * a * a * a / 8.0) / (2.0 * b) + alpha[0] * a * a / 2.0;
  for (int n = 1; n <= n_in; ++n) {
    const double l = lambda[static_cast<std::size_t>(n)];
    bottom += alpha[n] * ((n % 2) ? -1.0 : 1.0) * a * RatioI(l * a) / l;
  }
  bottom *= 2.0 * kPi;
  CylinderHeave out;
  out.added_mass = rho * bottom.real();
  out.damping = -omega * rho * bottom.imag();
  out.damping_energy_flux = 4.0 * omega * rho * std::norm(beta0) / std::norm(h0);
  out.wavenumber = k0;
  out.group_velocity = 0.5 * omega / k0 * (1.0 + 2.0 * k0 * h / std::sinh(2.0 * k0 * h));
  return out;
}

}  // namespace breach::test
