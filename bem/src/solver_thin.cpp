// The finite-frequency solver with thin-wall (dipole) panels: the hypersingular rows of the thin
// walls, the wave term's second derivatives, and one system of body, thin and lid unknowns
// (docs/theory/bem.md "thin walls").
#include <algorithm>
#include <chrono>
#include <cmath>

#include "breach/bem/solver.h"
#include "breach/core/large_matrix.h"
#include "breach/core/units.h"
#include "solver_internal.h"

namespace breach::bem {

using core::Vec3;

namespace {

// The thin rows' kernels fall like 1/r^3 and 1/r^2: their far field's (d/r)^2 error, summed over
// many panels, leaves a bias refinement does not remove, so they are exact within this many times
// far_ratio diameters (limits.cpp measures it on Lamb's disc).
constexpr double kThinFar = 4.0;

}  // namespace

void BemSolver::WaveTerm::Second(const Vec3& x, const Vec3& nx, const Vec3& q, const FiniteDepthGreen::Profile* pq, const Vec3& nq, double delta,
                                 Complex& e, Complex& f) const {
  Complex w, w_r, w_zeta, w_z;
  const double dx = x.x() - q.x(), dy = x.y() - q.y();
  const double r = std::sqrt(dx * dx + dy * dy);
  if (!finite) {
    Evaluate(x, q, w, w_r, w_zeta, w_z);
    // W(R, V), V = z + zeta, with W_V = K W + 2K / rho (rho^2 = R^2 + V^2: the free-surface
    // condition of G = 1/r + 1/r1 + W on z = 0, which holds for every V since W depends on z + zeta
    // alone) and W_RR + W_R / R + W_VV = 0 (Laplace).
    const double k = nu, v = x.z() + q.z();
    const double rho2 = r * r + v * v, rho3 = rho2 * std::sqrt(rho2);
    const Complex w_rv = k * w_r - 2.0 * k * r / rho3;
    const Complex w_vv = k * w_zeta - 2.0 * k * v / rho3;
    double ex = 0.0, ey = 0.0;
    Complex w_rr, w_r_over_r;
    if (r > 1e-9 * std::sqrt(rho2)) {
      ex = dx / r;
      ey = dy / r;
      w_r_over_r = w_r / r;
      w_rr = -w_r_over_r - w_vv;
    } else {
      w_rr = -0.5 * w_vv;  // W_R / R -> W_RR on the axis
      w_r_over_r = w_rr;
    }
    const double en_x = ex * nx.x() + ey * nx.y(), en_q = ex * nq.x() + ey * nq.y();
    const double nn_h = nx.x() * nq.x() + nx.y() * nq.y();
    f = w_r * en_x + w_zeta * nx.z();
    // Mixed second derivatives d2W / dx_b dq_c: horizontal -W_RR e e^T - (W_R / R)(I - e e^T),
    // (z, horizontal c) -W_RV e_c, (horizontal b, zeta) W_RV e_b, (z, zeta) W_VV.
    e = -w_rr * en_x * en_q - w_r_over_r * (nn_h - en_x * en_q) - w_rv * en_q * nx.z() + w_rv * en_x * nq.z() + w_vv * nx.z() * nq.z();
    return;
  }
  EvaluateWith(x, nullptr, q, pq, w, w_r, w_zeta, w_z);
  f = (r > 0.0 ? w_r * ((dx * nx.x() + dy * nx.y()) / r) : Complex(0.0)) + w_z * nx.z();
  // dW/dn_q at y = x +- delta nx (W_R times the radial direction from y to q, plus W_zeta n_z).
  auto dn_q = [&](const Vec3& y) {
    Complex a, a_r, a_zeta, a_z;
    EvaluateWith(y, nullptr, q, pq, a, a_r, a_zeta, a_z);
    const double ux = q.x() - y.x(), uy = q.y() - y.y(), ry = std::sqrt(ux * ux + uy * uy);
    return (ry > 0.0 ? a_r * ((ux * nq.x() + uy * nq.y()) / ry) : Complex(0.0)) + a_zeta * nq.z();
  };
  e = (dn_q(x + delta * nx) - dn_q(x - delta * nx)) / (2.0 * delta);
}

void BemSolver::ThinRowInfluence(const Vec3& x, const Vec3& nx, std::size_t k, const WaveTerm& wave, Complex& e, Complex& f, bool smooth) const {
  const double far = smooth ? 0.0 : kThinFar * options_.far_ratio;
  double er = 0.0, fr = 0.0;
  auto add = [&](const FlatPanel& p) {
    er += nx.dot(DipoleGradient(p, x, far));
    fr += nx.dot(SourceIntegral(p, x, far).grad);
  };
  add(panels_[k]);
  add(images_[k]);
  if (!bottom_images_.empty()) add(bottom_images_[k]);
  const FlatPanel& p = panels_[k];
  Complex ew, fw;
  // The differencing step of the finite-depth second derivatives: far below the panel sizes and
  // the wavelength, far above round-off.
  const double delta = 1e-4 * p.diameter;
  wave.Second(x, nx, p.centroid, wave.Body(k), p.normal, delta, ew, fw);
  e = er + p.area * ew;
  f = fr + p.area * fw;
}

void BemSolver::SolveWithThin(double omega, const WaveTerm& wave, const Eigen::MatrixXcd& vn, Eigen::MatrixXcd& rhs, FrequencyResult& out) const {
  // Unknowns: phi on the body panels (0 .. nb-1), the jump mu on the thin panels (nb .. np-1), the
  // lid's auxiliary unknowns (np ..). Rows:
  //   body:  2 pi phi_i - sum_{body,thin} D_ik u_k - sum_L K_il phi'_l = - sum_body S_ik v_k
  //   thin:  sum_{body,thin} E_ik u_k + sum_L (n_i . grad K_il) phi'_l = 4 pi v_i + sum_body F_ik v_k
  //   lid:  -4 pi phi'_i - sum_{body,thin} D_ik u_k - sum_L K_il phi'_l = - sum_body S_ik v_k
  // K_il the lid kernel (LidInfluence), E and F the thin rows' kernels (ThinRowInfluence).
  const auto t_start = std::chrono::steady_clock::now();
  const auto nb = static_cast<Eigen::Index>(num_body_);
  const auto np = static_cast<Eigen::Index>(panels_.size());
  const auto nl = static_cast<Eigen::Index>(lid_.size());
  const Eigen::Index nt = np + nl, m = vn.cols();
  core::LargeComplexMatrix dmat(nt, nt);
  rhs = Eigen::MatrixXcd::Zero(nt, m);
  const double depth = options_.depth_m, far = kThinFar * options_.far_ratio;
  // Body-body pairs: W(x_i, q_k) is symmetric and both are centroids, so one evaluation serves
  // (i, k) and (k, i), as in SolveSystem; row k's sources go to a per-thread right-hand side.
  // (The pair's arithmetic repeats SolveSystem's inner loop on purpose: moved into a shared
  // member function it cost the intact solver's assembly 25-40 % in bench_bem.)
#pragma omp parallel
  {
    Eigen::MatrixXcd local = Eigen::MatrixXcd::Zero(nb, m);
#pragma omp for schedule(dynamic, 8) nowait
    for (Eigen::Index i = 0; i < nb; ++i) {
      const auto is = static_cast<std::size_t>(i);
      const FlatPanel& pi = panels_[is];
      for (Eigen::Index k = i; k < nb; ++k) {
        const auto ks = static_cast<std::size_t>(k);
        const FlatPanel& pk = panels_[ks];
        Complex w, dw_dr, dw_dzeta, dw_dz;
        wave.EvaluatePanels(pi.centroid, is, pk.centroid, ks, w, dw_dr, dw_dzeta, dw_dz);
        const double dx = pk.centroid.x() - pi.centroid.x(), dy = pk.centroid.y() - pi.centroid.y();
        const double r = std::sqrt(dx * dx + dy * dy), inv_r = r > 0.0 ? 1.0 / r : 0.0;
        double rd, rs, rd2, rs2;
        RankinePair(pi.centroid, ks, pk.centroid, is, rd, rs, rd2, rs2);
        const double radial_k = (dx * pk.normal.x() + dy * pk.normal.y()) * inv_r;
        dmat(i, k) = (i == k ? 2.0 * core::kPi : 0.0) - (rd + pk.area * (dw_dr * radial_k + dw_dzeta * pk.normal.z()));
        local.row(i) -= (rs + pk.area * w) * vn.row(k);
        if (i != k) {
          const double radial_i = -(dx * pi.normal.x() + dy * pi.normal.y()) * inv_r;
          dmat(k, i) = -(rd2 + pi.area * (dw_dr * radial_i + dw_dz * pi.normal.z()));
          local.row(k) -= (rs2 + pi.area * w) * vn.row(i);
        }
      }
    }
#pragma omp critical
    rhs.topRows(nb) += local;
  }
#pragma omp parallel for schedule(dynamic, 4)
  for (Eigen::Index i = 0; i < nt; ++i) {
    const bool lid_row = i >= np, thin_row = i >= nb && !lid_row;
    const Vec3& x = lid_row ? lid_[static_cast<std::size_t>(i - np)].centroid : panels_[static_cast<std::size_t>(i)].centroid;
    const FiniteDepthGreen::Profile* px = lid_row ? wave.Surface() : wave.Body(static_cast<std::size_t>(i));
    for (Eigen::Index k = (i < nb ? nb : 0); k < np; ++k) {  // body rows: their body columns are done
      const auto ks = static_cast<std::size_t>(k);
      if (thin_row) {
        Complex e, f;
        ThinRowInfluence(x, panels_[static_cast<std::size_t>(i)].normal, ks, wave, e, f);
        dmat(i, k) = e;
        if (k < nb) rhs.row(i) += f * vn.row(k);
      } else {
        Complex dip, src;
        Influence(x, ks, wave, dip, src, px);
        dmat(i, k) = (i == k ? 2.0 * core::kPi : 0.0) - dip;
        if (k < nb) rhs.row(i) -= src * vn.row(k);
      }
    }
    if (thin_row) rhs.row(i) += 4.0 * core::kPi * vn.row(i);
    for (Eigen::Index l = 0; l < nl; ++l) {
      const auto ls = static_cast<std::size_t>(l);
      if (!thin_row) {
        dmat(i, np + l) = (i == np + l ? -4.0 * core::kPi : 0.0) - LidInfluence(x, ls, wave, i == np + l, px);
        continue;
      }
      // n_i . grad of the lid kernel nu (2 S_l(x) + area W(x, q_l) [+ area / r to the bottom image of q_l]).
      const FlatPanel& pl = lid_[ls];
      const Vec3& nx = panels_[static_cast<std::size_t>(i)].normal;
      Complex ew, fw;
      wave.Second(x, nx, pl.centroid, wave.Surface(), Vec3::UnitZ(), 1e-4 * pl.diameter, ew, fw);
      Complex g = 2.0 * nx.dot(SourceIntegral(pl, x, far).grad) + pl.area * fw;
      if (std::isfinite(depth)) {
        const Vec3 d(x.x() - pl.centroid.x(), x.y() - pl.centroid.y(), x.z() + 2.0 * depth);
        g -= pl.area * nx.dot(d) / (d.squaredNorm() * d.norm());
      }
      dmat(i, np + l) = wave.nu * g;
    }
  }
  out.assembly_s = detail::Seconds(t_start);
  out.rcond = detail::FactorAndSolve(dmat, rhs, omega, out.factor_s, out.solve_s);
}

}  // namespace breach::bem
