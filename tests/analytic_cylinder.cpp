// Matched eigenfunction expansions for the heaving and surging truncated cylinder (see
// analytic_cylinder.h). Written from the boundary-value problem; it shares no code with bem/.
#include "analytic_cylinder.h"

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

namespace breach::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
using C = std::complex<double>;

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

// The vertical eigenfunctions of both regions and their overlaps, for angular order 0 (heave) or
// 1 (surge): exterior Z_m with the log-derivatives kappa_m of the radial functions (H^(2)_order,
// K_order) at r = a, interior cos(lambda_n s) with gamma_n (I_order), C_nm = int_0^b cos(lambda_n s)
// Z_m ds, and W_m = int_b^h Z_m ds (the wall).
struct Modes {
  double a = 0.0, b = 0.0, h = 0.0, k0 = 0.0, cg = 0.0;
  int n_in = 0, n_out = 0;
  std::vector<double> km, norm, lambda, gamma, wall;
  std::vector<C> kappa;
  C h_order;  // H^(2)_order(k0 a)
  Eigen::MatrixXd cm;
};

Modes MakeModes(double a, double draft, double h, double omega, double g, int modes, int order, const char* who) {
  if (!(a > 0.0 && draft > 0.0 && h > draft && omega > 0.0 && modes > 0))
    throw std::invalid_argument(std::string(who) + ": need radius > 0, 0 < draft < depth, omega > 0, modes > 0");
  Modes md;
  md.a = a;
  md.h = h;
  md.b = h - draft;
  const double b = md.b, nu = omega * omega / g;
  md.k0 = PropagatingRoot(nu, h);
  const double k0 = md.k0;
  if (k0 * h > 300.0) throw std::invalid_argument(std::string(who) + ": k0 h > 300 (use a smaller depth)");
  md.cg = 0.5 * omega / k0 * (1.0 + 2.0 * k0 * h / std::sinh(2.0 * k0 * h));
  md.n_in = modes;
  md.n_out = static_cast<int>(std::ceil(modes * h / b)) + 20;
  const auto no = static_cast<std::size_t>(md.n_out) + 1, ni = static_cast<std::size_t>(md.n_in) + 1;
  md.km.resize(no);
  md.norm.resize(no);
  md.kappa.resize(no);
  md.wall.resize(no);
  md.km[0] = k0;
  md.norm[0] = std::sqrt(0.5 * (h + std::sinh(2.0 * k0 * h) / (2.0 * k0)));
  md.wall[0] = (std::sinh(k0 * h) - std::sinh(k0 * b)) / (k0 * md.norm[0]);
  const double x0 = k0 * a;
  const C h0(std::cyl_bessel_j(0.0, x0), -std::cyl_neumann(0.0, x0));
  const C h1(std::cyl_bessel_j(1.0, x0), -std::cyl_neumann(1.0, x0));
  // H0' = -H1; H1' = H0 - H1 / x.
  md.h_order = order == 0 ? h0 : h1;
  md.kappa[0] = order == 0 ? -k0 * h1 / h0 : k0 * (h0 / h1 - 1.0 / x0);
  for (std::size_t m = 1; m < no; ++m) {
    const double k = EvanescentRoot(nu, h, static_cast<int>(m)), x = k * a;
    md.km[m] = k;
    md.norm[m] = std::sqrt(0.5 * (h + std::sin(2.0 * k * h) / (2.0 * k)));
    md.wall[m] = (std::sin(k * h) - std::sin(k * b)) / (k * md.norm[m]);
    // K0' = -K1; K1' = -K0 - K1 / x.
    md.kappa[m] = order == 0 ? -k * RatioK(x) : k * (-1.0 / RatioK(x) - 1.0 / x);
  }
  md.lambda.resize(ni);
  md.gamma.resize(ni);
  for (std::size_t n = 0; n < ni; ++n) {
    const double l = static_cast<double>(n) * kPi / b, x = l * a;
    md.lambda[n] = l;
    // I0' = I1; I1' = I0 - I1 / x (the n = 0 radial functions: 1 and r / a).
    if (order == 0) md.gamma[n] = n == 0 ? 0.0 : l * RatioI(x);
    else md.gamma[n] = n == 0 ? 1.0 / a : l * (1.0 / RatioI(x) - 1.0 / x);
  }
  md.cm.resize(md.n_in + 1, md.n_out + 1);
  for (std::size_t n = 0; n < ni; ++n) {
    const double sign = (n % 2) ? -1.0 : 1.0, l = md.lambda[n];
    for (std::size_t m = 0; m < no; ++m) {
      const double k = md.km[m];
      const double v = m == 0 ? sign * k * std::sinh(k * b) / (k * k + l * l) : sign * k * std::sin(k * b) / (k * k - l * l);
      md.cm(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(m)) = v / md.norm[m];
    }
  }
  return md;
}

// Continuity of phi on r = a, 0 < s < b, projected on cos(lambda_n s), with beta_m eliminated by the
// velocity condition beta_m kappa_m = sum_p gamma_p C_pm alpha_p + q_m:
//   b eps_n alpha_n - sum_p (sum_m C_nm C_pm / kappa_m) gamma_p alpha_p = sum_m C_nm q_m / kappa_m - P_n.
// Returns alpha; beta from it.
Eigen::VectorXcd SolveMatching(const Modes& md, const std::vector<C>& q, const std::vector<double>& p, std::vector<C>& beta) {
  const Eigen::Index ni = md.n_in + 1, no = md.n_out + 1;
  Eigen::MatrixXcd mat(ni, ni);
  Eigen::VectorXcd rhs(ni);
  Eigen::MatrixXcd scaled(ni, no);  // C_nm / kappa_m
  for (Eigen::Index n = 0; n < ni; ++n)
    for (Eigen::Index m = 0; m < no; ++m) scaled(n, m) = md.cm(n, m) / md.kappa[static_cast<std::size_t>(m)];
  const Eigen::MatrixXcd overlap = scaled * md.cm.transpose().cast<C>();  // sum_m C_nm C_pm / kappa_m
  for (Eigen::Index n = 0; n < ni; ++n) {
    C r = -p[static_cast<std::size_t>(n)];
    for (Eigen::Index m = 0; m < no; ++m) r += scaled(n, m) * q[static_cast<std::size_t>(m)];
    rhs[n] = r;
    for (Eigen::Index k = 0; k < ni; ++k)
      mat(n, k) = -overlap(n, k) * md.gamma[static_cast<std::size_t>(k)] + (n == k ? md.b * (n == 0 ? 1.0 : 0.5) : 0.0);
  }
  const Eigen::VectorXcd alpha = mat.partialPivLu().solve(rhs);
  beta.assign(static_cast<std::size_t>(no), C(0.0));
  for (Eigen::Index m = 0; m < no; ++m) {
    C v = q[static_cast<std::size_t>(m)];
    for (Eigen::Index k = 0; k < ni; ++k) v += md.gamma[static_cast<std::size_t>(k)] * md.cm(k, m) * alpha[k];
    beta[static_cast<std::size_t>(m)] = v / md.kappa[static_cast<std::size_t>(m)];
  }
  return alpha;
}

}  // namespace

CylinderMode TruncatedCylinderHeave(double a, double draft, double h, double omega, double g, double rho, int modes) {
  // Unit heave velocity: dphi/dz = 1 on the bottom. Under the body the particular solution
  // phi_p = (s^2 - r^2 / 2) / (2 b) carries it; its radial derivative -a / (2 b) enters q.
  const Modes md = MakeModes(a, draft, h, omega, g, modes, 0, "TruncatedCylinderHeave");
  const double b = md.b;
  std::vector<C> q(static_cast<std::size_t>(md.n_out) + 1);
  for (std::size_t m = 0; m < q.size(); ++m) q[m] = -a / (2.0 * b) * md.cm(0, static_cast<Eigen::Index>(m));
  // P_n = int_0^b phi_p(a, s) cos(lambda_n s) ds
  std::vector<double> p(static_cast<std::size_t>(md.n_in) + 1);
  for (std::size_t n = 0; n < p.size(); ++n)
    p[n] = n == 0 ? b * b / 6.0 - a * a / 4.0 : ((n % 2) ? -1.0 : 1.0) / (md.lambda[n] * md.lambda[n]);
  std::vector<C> beta;
  const Eigen::VectorXcd alpha = SolveMatching(md, q, p, beta);
  // int_0^a phi(r, s = b) 2 pi r dr
  C bottom = (b * b * a * a / 2.0 - a * a * a * a / 8.0) / (2.0 * b) + alpha[0] * a * a / 2.0;
  for (Eigen::Index n = 1; n <= md.n_in; ++n) {
    const double l = md.lambda[static_cast<std::size_t>(n)];
    bottom += alpha[n] * ((n % 2) ? -1.0 : 1.0) * a * RatioI(l * a) / l;
  }
  bottom *= 2.0 * kPi;
  // F3 = -i omega rho (bottom) per unit velocity = -(i omega A33 + B33).
  CylinderMode out;
  out.added_mass = rho * bottom.real();
  out.damping = -omega * rho * bottom.imag();
  out.damping_energy_flux = 4.0 * omega * rho * std::norm(beta[0]) / std::norm(md.h_order);
  out.wavenumber = md.k0;
  out.group_velocity = md.cg;
  return out;
}

CylinderMode TruncatedCylinderSurge(double a, double draft, double h, double omega, double g, double rho, int modes) {
  // Unit surge velocity, phi = f(r, s) cos(theta): df/dr = 1 on the wall (b < s < h), df/ds = 0 on
  // the bottom; the wall's velocity enters q.
  const Modes md = MakeModes(a, draft, h, omega, g, modes, 1, "TruncatedCylinderSurge");
  std::vector<C> q(md.wall.begin(), md.wall.end());
  std::vector<double> p(static_cast<std::size_t>(md.n_in) + 1, 0.0);
  std::vector<C> beta;
  SolveMatching(md, q, p, beta);
  // int over the wall of f(a, s) ds; F1 = -int p n1 dS = i omega rho pi a (wall) = -(i omega A11 + B11).
  C wall = 0.0;
  for (std::size_t m = 0; m < beta.size(); ++m) wall += beta[m] * md.wall[m];
  CylinderMode out;
  out.added_mass = -rho * kPi * a * wall.real();
  out.damping = omega * rho * kPi * a * wall.imag();
  out.damping_energy_flux = 2.0 * omega * rho * std::norm(beta[0]) / std::norm(md.h_order);
  out.wavenumber = md.k0;
  out.group_velocity = md.cg;
  return out;
}

}  // namespace breach::test
