// The solver by planes of symmetry: the image tables and one system per symmetry class
// (docs/theory/bem.md).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include "breach/bem/solver.h"
#include "breach/core/error.h"
#include "breach/core/units.h"
#include "mirror.h"
#include "solver_internal.h"

namespace breach::bem {

using core::Vec3;

void BemSolver::BuildSymmetry(SymmetryPlanes planes) {
  sym_ = Symmetry{};
  if (!planes.any()) return;
  if (options_.formulation == Formulation::kSource)
    throw core::InputError("bem: the source formulation solves the whole body; it takes no planes of symmetry");
  const double tol = detail::MirrorTolerance(panels_);
  std::optional<std::vector<std::size_t>> by[2], bl[2];  // per axis: body, lid partners
  const bool ok[2] = {planes.x0, planes.y0};
  for (int axis = 0; axis < 2; ++axis) {
    if (!ok[axis]) continue;
    by[axis] = detail::MirrorPartners(panels_, axis, tol);
    bl[axis] = detail::MirrorPartners(lid_, axis, tol);
    if (!by[axis] || !bl[axis])
      throw core::InputError(std::string("bem: the ") + (by[axis] ? "lid" : "wetted surface") +
                             " is not mirrored in the plane " + (axis == 0 ? "x = 0" : "y = 0") +
                             " that the given symmetry names");
  }
  sym_.mirror_x = ok[0];
  sym_.mirror_y = ok[1];
  sym_.order = planes.order();
  // Group elements: 0 identity, 1 mirror y (y -> -y), 2 mirror x, 3 both. The fundamental part:
  // y > 0 (if mirrored in y) and x > 0 (if mirrored in x).
  auto fill = [&](const std::vector<FlatPanel>& panels, const std::optional<std::vector<std::size_t>>& px,
                  const std::optional<std::vector<std::size_t>>& py, std::vector<std::array<std::size_t, 4>>& out) {
    for (std::size_t i = 0; i < panels.size(); ++i) {
      const Vec3& c = panels[i].centroid;
      if ((ok[1] && c.y() < 0.0) || (ok[0] && c.x() < 0.0)) continue;
      std::array<std::size_t, 4> img{i, i, i, i};
      if (ok[1]) img[1] = (*py)[i];
      if (ok[0]) img[2] = (*px)[i];
      if (ok[0] && ok[1]) img[3] = (*px)[(*py)[i]];
      out.push_back(img);
    }
  };
  fill(panels_, by[0], by[1], sym_.body);
  fill(lid_, bl[0], bl[1], sym_.lid);
}

void BemSolver::SolveSymmetric(double omega, const WaveTerm& wave, const Eigen::MatrixXcd& vn,
                               Eigen::MatrixXcd& solution, FrequencyResult& out) const {
  // Characters of the group (identity, mirror y, mirror x, both): one system per character c on
  // the fundamental part F,
  //   D^c_ik = sum_g chi_c(g) D_(i, g k),  S^c likewise,  vn^c_k = (1/|G|) sum_g chi_c(g) vn_(g k),
  // and the potential phi_(g k) = sum_c chi_c(g) phi^c_k.
  const auto t_start = std::chrono::steady_clock::now();
  const std::vector<int> elements = detail::GroupElements(sym_.mirror_x, sym_.mirror_y);
  const int order = sym_.order;
  auto chi = [&](int c, int g) { return detail::Character(order, c, g); };
  const auto nf = static_cast<Eigen::Index>(sym_.body.size());
  const auto nfl = static_cast<Eigen::Index>(sym_.lid.size());
  const Eigen::Index ntf = nf + nfl, m = vn.cols();
  auto point = [&](Eigen::Index i) -> const Vec3& {
    return i < nf ? panels_[sym_.body[static_cast<std::size_t>(i)][0]].centroid
                  : lid_[sym_.lid[static_cast<std::size_t>(i - nf)][0]].centroid;
  };
  const std::vector<Eigen::MatrixXcd> vnc = ProjectOnCharacters(vn);
  std::vector<core::LargeComplexMatrix> dm;
  for (int c = 0; c < order; ++c) dm.emplace_back(ntf, ntf);
  std::vector<Eigen::MatrixXcd> rhs(static_cast<std::size_t>(order), Eigen::MatrixXcd::Zero(ntf, m));
#pragma omp parallel
  {
    std::vector<Eigen::MatrixXcd> local(static_cast<std::size_t>(order), Eigen::MatrixXcd::Zero(ntf, m));
    std::vector<Eigen::VectorXcd> src(static_cast<std::size_t>(order), Eigen::VectorXcd(ntf));
    std::vector<std::vector<Complex>> src_row(static_cast<std::size_t>(order),
                                              std::vector<Complex>(static_cast<std::size_t>(nf)));
#pragma omp for schedule(dynamic, 8)
    for (Eigen::Index kc = 0; kc < ntf; ++kc) {
      const bool body = kc < nf;
      for (int c = 0; c < order; ++c) {
        if (!body)
          dm[static_cast<std::size_t>(c)].map().col(kc).setZero();
        else
          dm[static_cast<std::size_t>(c)].map().col(kc).tail(nfl).setZero();
        src[static_cast<std::size_t>(c)].setZero();
      }
      if (body) {
        // Body rows i <= kc: the wave term of (x_i, panel g kc) equals that of (x_kc, panel g i)
        // (g an isometry of the horizontal plane, both points centroids), so one evaluation fills
        // (i, kc) and (kc, i) of every character's matrix.
        const auto ks = static_cast<std::size_t>(kc);
        for (Eigen::Index i = 0; i <= kc; ++i) {
          const auto is = static_cast<std::size_t>(i);
          Complex d_ik[4], d_ki[4], s_ik[4], s_ki[4];
          for (int e = 0; e < order; ++e) {
            const int g = elements[static_cast<std::size_t>(e)];
            const std::size_t pk = sym_.body[ks][static_cast<std::size_t>(g)],
                              pi = sym_.body[is][static_cast<std::size_t>(g)];
            const FlatPanel& qk = panels_[pk];
            const FlatPanel& qi = panels_[pi];
            const Vec3& xi = panels_[sym_.body[is][0]].centroid;
            const Vec3& xk = panels_[sym_.body[ks][0]].centroid;
            Complex w, dw_dr, dw_dzeta, dw_dz;
            wave.EvaluatePanels(xi, sym_.body[is][0], qk.centroid, pk, w, dw_dr, dw_dzeta, dw_dz);
            double rd, rs, rd2, rs2;
            RankinePair(xi, pk, xk, pi, rd, rs, rd2, rs2);
            const double dx = qk.centroid.x() - xi.x(), dy = qk.centroid.y() - xi.y();
            const double r = std::sqrt(dx * dx + dy * dy), inv_r = r > 0.0 ? 1.0 / r : 0.0;
            d_ik[e] =
                rd + qk.area * (dw_dr * ((dx * qk.normal.x() + dy * qk.normal.y()) * inv_r) + dw_dzeta * qk.normal.z());
            s_ik[e] = rs + qk.area * w;
            if (i != kc) {
              rd = rd2;
              rs = rs2;
              const double ex = qi.centroid.x() - xk.x(), ey = qi.centroid.y() - xk.y();
              d_ki[e] =
                  rd + qi.area * (dw_dr * ((ex * qi.normal.x() + ey * qi.normal.y()) * inv_r) + dw_dz * qi.normal.z());
              s_ki[e] = rs + qi.area * w;
            }
          }
          for (int c = 0; c < order; ++c) {
            Complex dsum = 0.0, ssum = 0.0, dsum2 = 0.0, ssum2 = 0.0;
            for (int e = 0; e < order; ++e) {
              const double x = chi(c, elements[static_cast<std::size_t>(e)]);
              dsum += x * d_ik[e];
              ssum += x * s_ik[e];
              if (i != kc) {
                dsum2 += x * d_ki[e];
                ssum2 += x * s_ki[e];
              }
            }
            dm[static_cast<std::size_t>(c)](i, kc) = (i == kc ? 2.0 * core::kPi : 0.0) - dsum;
            src[static_cast<std::size_t>(c)][i] = ssum;
            if (i != kc) {
              dm[static_cast<std::size_t>(c)](kc, i) = -dsum2;
              src_row[static_cast<std::size_t>(c)][is] = ssum2;
            }
          }
        }
        for (int e = 0; e < order; ++e) {
          const int g = elements[static_cast<std::size_t>(e)];
          const std::size_t image = sym_.body[ks][static_cast<std::size_t>(g)];
          for (Eigen::Index i = nf; i < ntf; ++i) {
            Complex dip, sr;
            Influence(point(i), image, wave, dip, sr, wave.Surface());  // lid rows: points on z = 0
            for (int c = 0; c < order; ++c) {
              const double x = chi(c, g);
              dm[static_cast<std::size_t>(c)](i, kc) -= x * dip;
              src[static_cast<std::size_t>(c)][i] += x * sr;
            }
          }
        }
        // Column kc of S^c (rows 0..kc and the lid rows) and row kc (columns 0..kc-1).
        for (int c = 0; c < order; ++c) {
          auto& loc = local[static_cast<std::size_t>(c)];
          const auto& sc = src[static_cast<std::size_t>(c)];
          const auto& v = vnc[static_cast<std::size_t>(c)];
          for (Eigen::Index j = 0; j < m; ++j) {
            loc.col(j).head(kc + 1) -= sc.head(kc + 1) * v(kc, j);
            loc.col(j).tail(nfl) -= sc.tail(nfl) * v(kc, j);
            Complex acc = 0.0;
            for (Eigen::Index i = 0; i < kc; ++i)
              acc += src_row[static_cast<std::size_t>(c)][static_cast<std::size_t>(i)] * v(i, j);
            loc(kc, j) -= acc;
          }
        }
      } else {
        for (int e = 0; e < order; ++e) {
          const int g = elements[static_cast<std::size_t>(e)];
          const std::size_t image = sym_.lid[static_cast<std::size_t>(kc - nf)][static_cast<std::size_t>(g)];
          for (Eigen::Index i = 0; i < ntf; ++i) {
            const Complex dip =
                LidInfluence(point(i), image, wave, i == kc && g == 0,
                             i < nf ? wave.Body(sym_.body[static_cast<std::size_t>(i)][0]) : wave.Surface());
            for (int c = 0; c < order; ++c) dm[static_cast<std::size_t>(c)](i, kc) -= chi(c, g) * dip;
          }
        }
        for (int c = 0; c < order; ++c) dm[static_cast<std::size_t>(c)](kc, kc) += -4.0 * core::kPi;
      }
    }
#pragma omp critical
    for (int c = 0; c < order; ++c) rhs[static_cast<std::size_t>(c)] += local[static_cast<std::size_t>(c)];
  }
  out.assembly_s = detail::Seconds(t_start);
  out.rcond = 1.0;
  for (int c = 0; c < order; ++c)
    out.rcond =
        std::min(out.rcond, detail::FactorAndSolve(dm[static_cast<std::size_t>(c)], rhs[static_cast<std::size_t>(c)],
                                                   omega, out.factor_s, out.solve_s));
  solution = FromCharacters(rhs, m);
}

std::vector<Eigen::MatrixXcd> BemSolver::ProjectOnCharacters(const Eigen::MatrixXcd& vn) const {
  // vn^c_k = (1/|G|) sum_g chi_c(g) vn_(g k) on the fundamental body panels k.
  const std::vector<int> elements = detail::GroupElements(sym_.mirror_x, sym_.mirror_y);
  const int order = sym_.order;
  const auto nf = static_cast<Eigen::Index>(sym_.body.size());
  std::vector<Eigen::MatrixXcd> vnc(static_cast<std::size_t>(order), Eigen::MatrixXcd::Zero(nf, vn.cols()));
  for (int c = 0; c < order; ++c)
    for (Eigen::Index k = 0; k < nf; ++k)
      for (int e = 0; e < order; ++e) {
        const int g = elements[static_cast<std::size_t>(e)];
        vnc[static_cast<std::size_t>(c)].row(k) +=
            detail::Character(order, c, g) / order * vn.row(static_cast<Eigen::Index>(sym_.body[static_cast<std::size_t>(k)][static_cast<std::size_t>(g)]));
      }
  return vnc;
}

Eigen::MatrixXcd BemSolver::FromCharacters(const std::vector<Eigen::MatrixXcd>& rhs, Eigen::Index m) const {
  // phi_(g k) = sum_c chi_c(g) phi^c_k: every panel (body rows, then the lid's, in the solver's order).
  const std::vector<int> elements = detail::GroupElements(sym_.mirror_x, sym_.mirror_y);
  const int order = sym_.order;
  const auto nf = static_cast<Eigen::Index>(sym_.body.size());
  const Eigen::Index ntf = nf + static_cast<Eigen::Index>(sym_.lid.size());
  const auto n = static_cast<Eigen::Index>(panels_.size());
  Eigen::MatrixXcd solution = Eigen::MatrixXcd::Zero(n + static_cast<Eigen::Index>(lid_.size()), m);
  for (Eigen::Index k = 0; k < ntf; ++k)
    for (int e = 0; e < order; ++e) {
      const int g = elements[static_cast<std::size_t>(e)];
      const auto row =
          k < nf
              ? static_cast<Eigen::Index>(sym_.body[static_cast<std::size_t>(k)][static_cast<std::size_t>(g)])
              : n + static_cast<Eigen::Index>(sym_.lid[static_cast<std::size_t>(k - nf)][static_cast<std::size_t>(g)]);
      for (int c = 0; c < order; ++c) solution.row(row) += detail::Character(order, c, g) * rhs[static_cast<std::size_t>(c)].row(k);
    }
  return solution;
}

}  // namespace breach::bem
