#include "breach/bem/solver.h"

#include <chrono>
#include <cmath>
#include <string>

#define lapack_complex_float std::complex<float>
#define lapack_complex_double std::complex<double>
#include <lapacke.h>

#include <Eigen/LU>

#include "breach/bem/green_deep.h"
#include "breach/bem/quadrature.h"
#include "breach/core/error.h"
#include "breach/core/units.h"

namespace breach::bem {

using core::Vec3;

namespace {

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Incident potential (per metre of amplitude) and its gradient at x; depth h (infinity: deep water),
// k the wavenumber k0. The depth profile cosh k(z + h) / cosh kh and its tanh written without overflow.
void Incident(double omega, double k, double g, double depth, double heading, const Vec3& x, Complex& phi, Eigen::Vector3cd& grad) {
  const double c = std::cos(heading), s = std::sin(heading);
  const Complex i(0.0, 1.0);
  double profile = std::exp(k * x.z()), slope = 1.0;
  if (std::isfinite(depth)) {
    const double a = std::exp(-2.0 * k * (x.z() + depth)), b = std::exp(-2.0 * k * depth);
    profile *= (1.0 + a) / (1.0 + b);
    slope = (1.0 - a) / (1.0 + a);
  }
  phi = i * g / omega * profile * std::exp(-i * k * (x.x() * c + x.y() * s));
  grad = Eigen::Vector3cd(-i * k * c * phi, -i * k * s * phi, k * slope * phi);
}

}  // namespace

std::size_t EstimateMemoryBytes(std::size_t n, std::size_t headings) {
  // D (N x N complex, factorised in place), right-hand sides and solutions, one thread-local
  // copy of the right-hand sides per thread (2 here), panel data.
  const std::size_t m = 6 + headings;
  return 16 * n * n + 16 * n * m * 4 + 512 * n;
}

BemSolver::BemSolver(const core::Mesh& mesh, BemOptions options, const core::Mesh& lid) : options_(std::move(options)) {
  if (mesh.num_panels() == 0) throw core::InputError("bem: the mesh has no panels");
  if (options_.headings_rad.empty()) throw core::InputError("bem: the heading list is empty");
  const double depth = options_.depth_m;
  if (!(depth > 0.0)) throw core::InputError("bem: the water depth must be positive (got " + std::to_string(depth) + " m)");
  panels_.reserve(mesh.num_panels());
  images_.reserve(mesh.num_panels());
  for (std::size_t i = 0; i < mesh.num_panels(); ++i) {
    const auto& p = mesh.panels[i];
    Vec3 c[4], m[4];
    double zmax = -1e300;
    for (int k = 0; k < p.size(); ++k) {
      c[k] = mesh.vertex(p, k);
      zmax = std::max(zmax, c[k].z());
    }
    panels_.push_back(MakePanel(c, p.size()));
    const FlatPanel& fp = panels_.back();
    if (!(fp.area > 0.0)) throw core::InputError("bem: panel " + std::to_string(i) + " has zero area");
    if (zmax > 1e-6 * fp.diameter || fp.centroid.z() > -1e-9 * fp.diameter)
      throw core::InputError("bem: panel " + std::to_string(i) + " reaches above the free surface z = 0 (highest corner z = " +
                             std::to_string(zmax) + " m); give the wetted surface below the waterline");
    for (int k = 0; k < p.size(); ++k) {
      m[k] = c[p.size() - 1 - k];
      m[k].z() = -m[k].z();
    }
    images_.push_back(MakePanel(m, p.size()));
    if (std::isfinite(depth)) {
      double zmin = 1e300;
      for (int k = 0; k < p.size(); ++k) zmin = std::min(zmin, c[k].z());
      if (zmin < -depth * (1.0 + 1e-9))
        throw core::InputError("bem: panel " + std::to_string(i) + " reaches below the sea bed (corner z = " + std::to_string(zmin) + " m, depth " +
                               std::to_string(depth) + " m): the depth is shallower than the draft");
      for (int k = 0; k < p.size(); ++k) {
        m[k] = c[p.size() - 1 - k];
        m[k].z() = -2.0 * depth - m[k].z();
      }
      bottom_images_.push_back(MakePanel(m, p.size()));
    }
  }
  for (std::size_t i = 0; i < lid.num_panels(); ++i) {
    const auto& p = lid.panels[i];
    Vec3 c[4];
    for (int k = 0; k < p.size(); ++k) {
      c[k] = lid.vertex(p, k);
      if (std::abs(c[k].z()) > 1e-6 * (1.0 + std::abs(c[k].x()) + std::abs(c[k].y())))
        throw core::InputError("bem: lid panel " + std::to_string(i) + " is not on the free surface z = 0 (corner z = " + std::to_string(c[k].z()) + " m)");
      c[k].z() = 0.0;
    }
    lid_.push_back(MakePanel(c, p.size()));
    if (!(lid_.back().area > 0.0)) throw core::InputError("bem: lid panel " + std::to_string(i) + " has zero area");
  }
  generalized_normals_.resize(static_cast<Eigen::Index>(panels_.size()), 6);
  for (std::size_t i = 0; i < panels_.size(); ++i) {
    const FlatPanel& p = panels_[i];
    const Vec3 r = p.centroid - options_.reference_point_m;
    const Vec3 rot = r.cross(p.normal);
    for (int k = 0; k < 3; ++k) {
      generalized_normals_(static_cast<Eigen::Index>(i), k) = p.normal[k];
      generalized_normals_(static_cast<Eigen::Index>(i), 3 + k) = rot[k];
    }
  }
}

void BemSolver::WaveTerm::Evaluate(const Vec3& x, const Vec3& q, Complex& w, Complex& dw_dr, Complex& dw_dzeta, Complex& dw_dz) const {
  const double dx = q.x() - x.x(), dy = q.y() - x.y();
  const double r = std::sqrt(dx * dx + dy * dy);
  if (finite) {
    const FiniteDepthWavePart p = finite->Evaluate(r, x.z(), q.z());
    w = p.w;
    dw_dr = p.dw_dr;
    dw_dzeta = p.dw_dzeta;
    dw_dz = p.dw_dz;
    return;
  }
  // Deep water: W = 2K F(KR, KV) - 2 pi i K e^{KV} J0(KR), V = z_x + z_q.
  const double kk = nu, two_k = 2.0 * kk, two_pi_k = 2.0 * core::kPi * kk;
  const FastDeepTerm f = FastDeepWaveFunction(kk * r, kk * (x.z() + q.z()));
  w = Complex(two_k * f.f, -two_pi_k * f.exp_v * f.j0);
  dw_dr = Complex(two_k * kk * f.df_da, two_pi_k * kk * f.exp_v * f.j1);
  dw_dzeta = Complex(two_k * kk * f.df_dv, -two_pi_k * kk * f.exp_v * f.j0);
  dw_dz = dw_dzeta;
}

void BemSolver::WaveTerm::EvaluatePanels(const Vec3& x, std::size_t i, const Vec3& q, std::size_t k, Complex& w, Complex& dw_dr, Complex& dw_dzeta,
                                          Complex& dw_dz) const {
  if (!finite) return Evaluate(x, q, w, dw_dr, dw_dzeta, dw_dz);
  const double dx = q.x() - x.x(), dy = q.y() - x.y();
  const FiniteDepthWavePart p = finite->Evaluate(std::sqrt(dx * dx + dy * dy), x.z(), q.z(), profile[i], profile[k]);
  w = p.w;
  dw_dr = p.dw_dr;
  dw_dzeta = p.dw_dzeta;
  dw_dz = p.dw_dz;
}

std::unique_ptr<FiniteDepthGreen> BemSolver::MakeTable(double nu, const std::vector<Vec3>& extra) const {
  if (!finite_depth()) return nullptr;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300, zmin = 0.0;
  auto add = [&](const Vec3& p) {
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
    zmin = std::min(zmin, p.z());
  };
  for (const FlatPanel& p : panels_) add(p.centroid);
  for (const FlatPanel& p : lid_) add(p.centroid);
  for (const Vec3& p : extra) add(p);
  // The lid's self term samples points inside its panels: cover the panels' corners too.
  for (const FlatPanel& p : lid_)
    for (int k = 0; k < p.n; ++k) add(p.corner[static_cast<std::size_t>(k)]);
  const double r_max = std::hypot(xmax - xmin, ymax - ymin);
  return std::make_unique<FiniteDepthGreen>(nu, options_.depth_m, r_max, std::min(zmin, -1e-6 * options_.depth_m));
}

double BemSolver::IncidentWavenumber(double omega) const {
  const double nu = omega * omega / options_.gravity_m_s2;
  return finite_depth() ? FiniteDepthWavenumber(nu, options_.depth_m) : nu;
}

void BemSolver::RankineInfluence(const Vec3& x, std::size_t k, double& dipole, double& source) const {
  const SourceInfluence s = SourceIntegral(panels_[k], x, options_.far_ratio);
  const SourceInfluence t = SourceIntegral(images_[k], x, options_.far_ratio);
  dipole = s.omega + t.omega;
  source = s.s + t.s;
  if (!bottom_images_.empty()) {
    const SourceInfluence b = SourceIntegral(bottom_images_[k], x, options_.far_ratio);
    dipole += b.omega;
    source += b.s;
  }
}

void BemSolver::Influence(const Vec3& x, std::size_t k, const WaveTerm& wave, Complex& dipole, Complex& source) const {
  const FlatPanel& p = panels_[k];
  double rd, rs;
  RankineInfluence(x, k, rd, rs);
  // Wave term W at the centroid q of panel k (one point).
  // Tried: 3 x 3 Gauss points on panels within two diameters. It moved test02's values by up to
  // 2 % but made the small pitch and roll damping of test01 worse (-3.5 % against +0.8 %) and could
  // turn it negative: the gradient of W has a 1/rho part at the image of x, which sits just above
  // the waterline panels, and needs singularity subtraction rather than more points.
  const Vec3& q = p.centroid;
  Complex w, dw_dr, dw_dv, dw_dz;
  wave.Evaluate(x, q, w, dw_dr, dw_dv, dw_dz);
  const double dx = q.x() - x.x(), dy = q.y() - x.y();
  const double r = std::sqrt(dx * dx + dy * dy);
  // grad_q W . n = dW/dR (q_h - x_h) . n_h / R + dW/dzeta n_z
  const double radial = r > 0.0 ? (dx * p.normal.x() + dy * p.normal.y()) / r : 0.0;
  dipole = rd + p.area * (dw_dr * radial + dw_dv * p.normal.z());
  source = rs + p.area * w;
}

Complex BemSolver::LidInfluence(const Vec3& x, std::size_t l, const WaveTerm& wave, bool self) const {
  const FlatPanel& p = lid_[l];
  // Rankine part: the panel and its image coincide (2/r on zeta = 0); in finite depth the bottom
  // image (at distance >= 2h + z from x, smooth) joins the wave term.
  const double rankine = 2.0 * SourceIntegral(p, x, options_.far_ratio).s;
  const double depth = options_.depth_m;
  auto value = [&](const Vec3& q) {
    Complex w, dr, dzeta, dz;
    wave.Evaluate(x, q, w, dr, dzeta, dz);
    if (std::isfinite(depth)) w += 1.0 / std::hypot(std::hypot(q.x() - x.x(), q.y() - x.y()), x.z() + 2.0 * depth);
    return w;
  };
  Complex w = 0.0;
  if (!self) {
    w = p.area * value(p.centroid);
  } else {
    // The logarithmic singularity of W at x: Duffy-transformed 8 x 8 Gauss on the triangles
    // (x, corner k, corner k+1), whose Jacobian u removes it.
    const auto& rule = GaussLegendre01<8>();
    for (int k = 0; k < p.n; ++k) {
      const Vec3& a = p.corner[static_cast<std::size_t>(k)];
      const Vec3& b = p.corner[static_cast<std::size_t>((k + 1) % p.n)];
      const double jac = ((a - x).cross(b - a)).norm();
      for (int iu = 0; iu < 8; ++iu)
        for (int iv = 0; iv < 8; ++iv) {
          const double u = rule.x[static_cast<std::size_t>(iu)], v = rule.x[static_cast<std::size_t>(iv)];
          const Vec3 q = x + u * ((a - x) + v * (b - a));
          if ((q - x).norm() <= 0.0) continue;
          w += rule.w[static_cast<std::size_t>(iu)] * rule.w[static_cast<std::size_t>(iv)] * u * jac * value(q);
        }
    }
  }
  return wave.nu * (rankine + w);
}

void BemSolver::BoundaryData(double omega, Eigen::MatrixXcd& vn, Eigen::MatrixXcd* phi_inc, Eigen::MatrixXcd* dphi_inc) const {
  // Normal velocities: the six radiation modes, then -dphi_I/dn per heading; the incident
  // potential and its normal derivative at the centroids.
  const double g = options_.gravity_m_s2, k = IncidentWavenumber(omega);
  const auto n = static_cast<Eigen::Index>(panels_.size());
  const auto nh = static_cast<Eigen::Index>(options_.headings_rad.size());
  vn.resize(n, 6 + nh);
  if (phi_inc) phi_inc->resize(n, nh);
  if (dphi_inc) dphi_inc->resize(n, nh);
  for (Eigen::Index i = 0; i < n; ++i) {
    const FlatPanel& p = panels_[static_cast<std::size_t>(i)];
    for (int j = 0; j < 6; ++j) vn(i, j) = generalized_normals_(i, j);
    for (Eigen::Index h = 0; h < nh; ++h) {
      Complex phi;
      Eigen::Vector3cd grad;
      Incident(omega, k, g, options_.depth_m, options_.headings_rad[static_cast<std::size_t>(h)], p.centroid, phi, grad);
      const Complex dn = grad.x() * p.normal.x() + grad.y() * p.normal.y() + grad.z() * p.normal.z();
      if (phi_inc) (*phi_inc)(i, h) = phi;
      if (dphi_inc) (*dphi_inc)(i, h) = dn;
      vn(i, 6 + h) = -dn;
    }
  }
}

FrequencyResult BemSolver::Solve(double omega) const {
  if (!(omega > 0.0) || !std::isfinite(omega))
    throw core::InputError("bem: the frequency must be positive and finite (got omega = " + std::to_string(omega) +
                           " rad/s); the limits 0 and infinity are computed by AddedMassLimit");
  const auto t_start = std::chrono::steady_clock::now();
  const double g = options_.gravity_m_s2, nu = omega * omega / g, rho = options_.rho_kg_m3;
  const auto n = static_cast<Eigen::Index>(panels_.size());
  const std::unique_ptr<FiniteDepthGreen> table = MakeTable(nu, {});
  WaveTerm wave{nu, table.get(), {}};
  if (table)
    for (const FlatPanel& p : panels_) wave.profile.push_back(table->DepthProfile(p.centroid.z()));
  const auto nh = static_cast<Eigen::Index>(options_.headings_rad.size());
  const Eigen::Index m = 6 + nh;
  Eigen::MatrixXcd vn, phi_inc, dphi_inc;
  BoundaryData(omega, vn, &phi_inc, &dphi_inc);
  // Assembly by columns (panel k's influence on every collocation point), the right-hand side
  // rhs = S vn accumulated per thread. With a lid, rows and columns n.. belong to its panels:
  //   body rows:  2 pi phi_i - sum D phi - sum_L K G phi' = -sum S vn
  //   lid rows:  -4 pi phi'_i - sum D phi - sum_L K G phi' = -sum S vn.
  const auto nl = static_cast<Eigen::Index>(lid_.size());
  const Eigen::Index nt = n + nl;
  auto point = [&](Eigen::Index i) -> const Vec3& {
    return i < n ? panels_[static_cast<std::size_t>(i)].centroid : lid_[static_cast<std::size_t>(i - n)].centroid;
  };
  Eigen::MatrixXcd dmat(nt, nt);
  Eigen::MatrixXcd rhs = Eigen::MatrixXcd::Zero(nt, m);
  // Body-body pairs: the wave term W(x_i, q_k) is symmetric and both points are centroids, so one
  // evaluation serves (i, k) and (k, i) (its derivatives projected on either panel's normal). A
  // thread owns column kc and row kc left of the diagonal; the source integrals of column kc go
  // to the right-hand side as one contiguous rank-one update per column.
#pragma omp parallel
  {
    Eigen::MatrixXcd local = Eigen::MatrixXcd::Zero(nt, m);
    Eigen::VectorXcd src_col(nt);
    std::vector<Complex> src_row(static_cast<std::size_t>(n));
#pragma omp for schedule(dynamic, 8)
    for (Eigen::Index kc = 0; kc < nt; ++kc) {
      const auto ks = static_cast<std::size_t>(kc);
      if (kc < n) {
        const FlatPanel& pk = panels_[ks];
        for (Eigen::Index i = 0; i <= kc; ++i) {
          const auto is = static_cast<std::size_t>(i);
          const FlatPanel& pi = panels_[is];
          Complex w, dw_dr, dw_dzeta, dw_dz;
          wave.EvaluatePanels(pi.centroid, is, pk.centroid, ks, w, dw_dr, dw_dzeta, dw_dz);
          const double dx = pk.centroid.x() - pi.centroid.x(), dy = pk.centroid.y() - pi.centroid.y();
          const double r = std::sqrt(dx * dx + dy * dy), inv_r = r > 0.0 ? 1.0 / r : 0.0;
          double rd, rs;
          RankineInfluence(pi.centroid, ks, rd, rs);
          // (i, k): source q = centroid k, normal n_k; radial direction from x_i to q_k.
          const double radial_k = (dx * pk.normal.x() + dy * pk.normal.y()) * inv_r;
          dmat(i, kc) = (i == kc ? 2.0 * core::kPi : 0.0) - (rd + pk.area * (dw_dr * radial_k + dw_dzeta * pk.normal.z()));
          src_col[i] = rs + pk.area * w;
          if (i != kc) {
            // (k, i): source centroid i, field centroid k; its source depth is z_i (dw_dz above).
            RankineInfluence(pk.centroid, is, rd, rs);
            const double radial_i = -(dx * pi.normal.x() + dy * pi.normal.y()) * inv_r;
            dmat(kc, i) = -(rd + pi.area * (dw_dr * radial_i + dw_dz * pi.normal.z()));
            src_row[is] = rs + pi.area * w;
          }
        }
        for (Eigen::Index i = n; i < nt; ++i) {
          Complex dip, src;
          Influence(point(i), ks, wave, dip, src);
          dmat(i, kc) = -dip;
          src_col[i] = src;
        }
        // Column kc of S (rows 0..kc and the lid rows) times vn(kc, :), and row kc of S
        // (columns 0..kc-1) times vn(0..kc-1, :).
        for (Eigen::Index j = 0; j < m; ++j) {
          const Complex v = vn(kc, j);
          local.col(j).head(kc + 1) -= src_col.head(kc + 1) * v;
          local.col(j).tail(nl) -= src_col.tail(nl) * v;
          Complex acc = 0.0;
          for (Eigen::Index i = 0; i < kc; ++i) acc += src_row[static_cast<std::size_t>(i)] * vn(i, j);
          local(kc, j) -= acc;
        }
      } else {
        for (Eigen::Index i = 0; i < nt; ++i)
          dmat(i, kc) = (i == kc ? -4.0 * core::kPi : 0.0) - LidInfluence(point(i), ks - static_cast<std::size_t>(n), wave, i == kc);
      }
    }
#pragma omp critical
    rhs += local;
  }
  FrequencyResult out;
  out.omega_rad_s = omega;
  out.wavenumber_per_m = IncidentWavenumber(omega);
  out.assembly_s = Seconds(t_start);
  // LU with a condition estimate.
  const auto t_lu = std::chrono::steady_clock::now();
  const auto ln = static_cast<lapack_int>(nt);
  const double anorm = LAPACKE_zlange(LAPACK_COL_MAJOR, '1', ln, ln, dmat.data(), ln);
  std::vector<lapack_int> ipiv(static_cast<std::size_t>(nt));
  lapack_int info = LAPACKE_zgetrf(LAPACK_COL_MAJOR, ln, ln, dmat.data(), ln, ipiv.data());
  double rcond = 0.0;
  if (info == 0) LAPACKE_zgecon(LAPACK_COL_MAJOR, '1', ln, dmat.data(), ln, anorm, &rcond);
  out.rcond = rcond;
  out.factor_s = Seconds(t_lu);
  if (info != 0 || !(rcond > 1e-10))
    throw core::NumericalError("bem: the influence matrix at omega = " + std::to_string(omega) + " rad/s is singular or ill-conditioned (rcond " +
                               std::to_string(rcond) + "); an irregular frequency (try the lid) or a bad mesh (breach mesh check)");
  const auto t_solve = std::chrono::steady_clock::now();
  info = LAPACKE_zgetrs(LAPACK_COL_MAJOR, 'N', ln, static_cast<lapack_int>(m), dmat.data(), ln, ipiv.data(), rhs.data(), ln);
  if (info != 0) throw core::NumericalError("bem: the LU solve failed at omega = " + std::to_string(omega) + " rad/s (info " + std::to_string(info) + ")");
  const Eigen::MatrixXcd phi = rhs.topRows(n);
  // Integrals over the wetted surface.
  Eigen::VectorXd area(n);
  for (Eigen::Index i = 0; i < n; ++i) area[i] = panels_[static_cast<std::size_t>(i)].area;
  const Eigen::MatrixXd na = (generalized_normals_.array().colwise() * area.array()).matrix();  // n_k A per panel
  const Eigen::Matrix<Complex, 6, 6> z = -rho * na.transpose().cast<Complex>() * phi.leftCols(6);
  out.added_mass = z.real();
  out.damping = -omega * z.imag();
  const Complex iwr(0.0, omega * rho);
  out.froude_krylov = iwr * na.transpose().cast<Complex>() * phi_inc;
  out.diffraction = iwr * na.transpose().cast<Complex>() * phi.rightCols(nh);
  out.excitation = out.froude_krylov + out.diffraction;
  // Haskind: X_k = i omega rho sum (phi_I n_k - phi_k dphi_I/dn) A
  out.haskind = out.froude_krylov - iwr * phi.leftCols(6).transpose() * (dphi_inc.array().colwise() * area.array().cast<Complex>()).matrix();
  out.solve_s = Seconds(t_solve);
  if (options_.keep_potentials) out.potentials = rhs;  // body rows, then the lid's auxiliary unknowns
  return out;
}

BemSolver::FieldPotentials BemSolver::Field(const FrequencyResult& result, const std::vector<Vec3>& points) const {
  const auto n = static_cast<Eigen::Index>(panels_.size());
  const auto nh = static_cast<Eigen::Index>(options_.headings_rad.size());
  const auto nl = static_cast<Eigen::Index>(lid_.size());
  if (result.potentials.rows() != n + nl || result.potentials.cols() != 6 + nh)
    throw core::InputError("bem: field points need a result solved with keep_potentials on the same mesh");
  const double omega = result.omega_rad_s, g = options_.gravity_m_s2, k0 = result.wavenumber_per_m;
  const double nu = omega * omega / g;
  Eigen::MatrixXcd vn;
  BoundaryData(omega, vn, nullptr, nullptr);
  const auto np = static_cast<Eigen::Index>(points.size());
  FieldPotentials out;
  out.incident.resize(np, nh);
  Eigen::MatrixXcd total(np, 6 + nh);
  for (Eigen::Index pi = 0; pi < np; ++pi)
    if (!(points[static_cast<std::size_t>(pi)].z() <= 1e-9))
      throw core::InputError("bem: field point " + std::to_string(pi) + " lies above the free surface z = 0");
  if (finite_depth())
    for (Eigen::Index pi = 0; pi < np; ++pi)
      if (points[static_cast<std::size_t>(pi)].z() < -options_.depth_m)
        throw core::InputError("bem: field point " + std::to_string(pi) + " lies below the sea bed");
  const std::unique_ptr<FiniteDepthGreen> table = MakeTable(nu, points);
  const WaveTerm wave{nu, table.get(), {}};
#pragma omp parallel for schedule(dynamic, 4)
  for (Eigen::Index pi = 0; pi < np; ++pi) {
    const Vec3& x = points[static_cast<std::size_t>(pi)];
    Eigen::RowVectorXcd acc = Eigen::RowVectorXcd::Zero(6 + nh);
    for (Eigen::Index kc = 0; kc < n; ++kc) {
      Complex dip, src;
      Influence(x, static_cast<std::size_t>(kc), wave, dip, src);
      acc += dip * result.potentials.row(kc) - src * vn.row(kc);
    }
    for (Eigen::Index l = 0; l < nl; ++l) acc -= LidInfluence(x, static_cast<std::size_t>(l), wave, false) * result.potentials.row(n + l);
    total.row(pi) = acc / (4.0 * core::kPi);
    for (Eigen::Index h = 0; h < nh; ++h) {
      Complex phi;
      Eigen::Vector3cd grad;
      Incident(omega, k0, g, options_.depth_m, options_.headings_rad[static_cast<std::size_t>(h)], x, phi, grad);
      out.incident(pi, h) = phi;
    }
  }
  out.radiation = total.leftCols(6);
  out.scattered = total.rightCols(nh);
  return out;
}

Matrix6Xcd MotionRao(double omega, const Matrix6d& mass, const Matrix6d& added_mass, const Matrix6d& damping, const Matrix6d& stiffness,
                     const Matrix6Xcd& excitation) {
  const Complex i(0.0, 1.0);
  const Eigen::Matrix<Complex, 6, 6> h = (-omega * omega * (mass + added_mass) + stiffness).cast<Complex>() + i * omega * damping.cast<Complex>();
  Eigen::FullPivLU<Eigen::Matrix<Complex, 6, 6>> lu(h);
  Matrix6Xcd out(6, excitation.cols());
  // Modes without mass, stiffness or coupling (e.g. yaw of a free body at rest) stay at zero.
  for (Eigen::Index c = 0; c < excitation.cols(); ++c) out.col(c) = lu.solve(excitation.col(c));
  return out;
}

}  // namespace breach::bem
