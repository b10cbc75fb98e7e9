#include "source_method.h"

#include <cmath>
#include <stdexcept>
#include <string>

#define lapack_complex_float std::complex<float>
#define lapack_complex_double std::complex<double>
#include <lapacke.h>

#include "breach/bem/green_deep.h"
#include "breach/bem/rankine.h"
#include "breach/core/units.h"

namespace breach::test {

using Complex = std::complex<double>;

SourceMethodResult SolveSourceMethod(const core::Mesh& wetted, double omega, double rho, double gravity, const std::vector<double>& headings_rad,
                                     const core::Vec3& reference_point) {
  const std::size_t n = wetted.num_panels();
  const auto nn = static_cast<Eigen::Index>(n);
  std::vector<bem::FlatPanel> panel(n), image(n);
  for (std::size_t j = 0; j < n; ++j) {
    const auto& p = wetted.panels[j];
    core::Vec3 c[4], ci[4];
    for (int k = 0; k < p.size(); ++k) {
      c[k] = wetted.vertex(p, k);
      ci[p.size() - 1 - k] = core::Vec3(c[k].x(), c[k].y(), -c[k].z());  // the image in z = 0, order reversed
    }
    panel[j] = bem::MakePanel(c, p.size());
    image[j] = bem::MakePanel(ci, p.size());
    if (panel[j].centroid.z() >= 0.0) throw std::invalid_argument("SolveSourceMethod: panel " + std::to_string(j) + " is not below z = 0");
  }
  const double nu = omega * omega / gravity;
  // m: the normal derivative at centroid i of panel j's potential; s: the potential itself.
  Eigen::MatrixXcd m(nn, nn), s(nn, nn);
#pragma omp parallel for schedule(dynamic, 4)
  for (Eigen::Index i = 0; i < nn; ++i) {
    const bem::FlatPanel& pi = panel[static_cast<std::size_t>(i)];
    const core::Vec3& x = pi.centroid;
    for (Eigen::Index j = 0; j < nn; ++j) {
      const bem::FlatPanel& pj = panel[static_cast<std::size_t>(j)];
      const bem::SourceInfluence direct = bem::SourceIntegral(pj, x), mirrored = bem::SourceIntegral(image[static_cast<std::size_t>(j)], x);
      // W(R, V) = 2 nu F(nu R, nu V) - 2 pi i nu e^{nu V} J0(nu R), V = z + zeta; its gradient in x.
      const double dx = x.x() - pj.centroid.x(), dy = x.y() - pj.centroid.y(), r = std::hypot(dx, dy);
      const bem::FastDeepTerm f = bem::FastDeepWaveFunction(nu * r, nu * (x.z() + pj.centroid.z()));
      const Complex w(2.0 * nu * f.f, -2.0 * core::kPi * nu * f.exp_v * f.j0);
      const Complex dw_dr(2.0 * nu * nu * f.df_da, 2.0 * core::kPi * nu * nu * f.exp_v * f.j1);
      const Complex dw_dz(2.0 * nu * nu * f.df_dv, -2.0 * core::kPi * nu * nu * f.exp_v * f.j0);
      const double radial = r > 0.0 ? (dx * pi.normal.x() + dy * pi.normal.y()) / r : 0.0;
      s(i, j) = direct.s + mirrored.s + pj.area * w;
      m(i, j) = (direct.grad + mirrored.grad).dot(pi.normal) + pj.area * (dw_dr * radial + dw_dz * pi.normal.z());
      if (i == j) m(i, j) -= 2.0 * core::kPi;  // the jump of the normal derivative on the fluid side
    }
  }
  // Right-hand sides: six radiation modes, then -dphi_I/dn per heading.
  const auto nh = static_cast<Eigen::Index>(headings_rad.size());
  Eigen::MatrixXd normals(nn, 6);
  Eigen::MatrixXcd rhs(nn, 6 + nh), incident(nn, nh);
  for (Eigen::Index i = 0; i < nn; ++i) {
    const bem::FlatPanel& p = panel[static_cast<std::size_t>(i)];
    const core::Vec3 rot = (p.centroid - reference_point).cross(p.normal);
    for (int k = 0; k < 3; ++k) {
      normals(i, k) = p.normal[k];
      normals(i, 3 + k) = rot[k];
    }
    for (Eigen::Index h = 0; h < nh; ++h) {
      const double beta = headings_rad[static_cast<std::size_t>(h)];
      const double kx = nu * std::cos(beta), ky = nu * std::sin(beta);
      const Complex phi = Complex(0.0, gravity / omega) * std::exp(Complex(nu * p.centroid.z(), -(kx * p.centroid.x() + ky * p.centroid.y())));
      const Complex dphi_dn = phi * (Complex(0.0, -kx) * p.normal.x() + Complex(0.0, -ky) * p.normal.y() + nu * p.normal.z());
      incident(i, h) = phi;
      rhs(i, 6 + h) = -dphi_dn;
    }
  }
  rhs.leftCols(6) = normals.cast<Complex>();
  Eigen::MatrixXcd sigma = rhs;
  std::vector<lapack_int> ipiv(n);
  const lapack_int info = LAPACKE_zgesv(LAPACK_COL_MAJOR, static_cast<lapack_int>(nn), static_cast<lapack_int>(sigma.cols()), m.data(),
                                        static_cast<lapack_int>(nn), ipiv.data(), sigma.data(), static_cast<lapack_int>(nn));
  if (info != 0) throw std::runtime_error("SolveSourceMethod: singular system (zgesv info " + std::to_string(info) + ")");
  const Eigen::MatrixXcd phi = s * sigma;
  Eigen::VectorXd area(nn);
  for (Eigen::Index i = 0; i < nn; ++i) area(i) = panel[static_cast<std::size_t>(i)].area;
  SourceMethodResult out;
  // Z(k, l) = sum_i n_k,i phi_l,i a_i.
  const Eigen::MatrixXcd z = normals.transpose().cast<Complex>() * area.cast<Complex>().asDiagonal() * phi;
  for (int k = 0; k < 6; ++k)
    for (int l = 0; l < 6; ++l) {
      out.added_mass(k, l) = -rho * z(k, l).real();
      out.damping(k, l) = rho * omega * z(k, l).imag();
    }
  out.excitation.resize(6, nh);
  for (Eigen::Index h = 0; h < nh; ++h)
    for (int k = 0; k < 6; ++k) out.excitation(k, h) = Complex(0.0, omega * rho) * (z(k, 6 + h) + (normals.col(k).cwiseProduct(area).cast<Complex>().dot(incident.col(h))));
  out.heave_source_sum = area.cast<Complex>().dot(sigma.col(2));  // dot() conjugates its left side: real here
  return out;
}

}  // namespace breach::test
