// The panel method's systems with the compressed (H-matrix) operator: the same entries as the
// dense assembly (solver.cpp, solver_symmetry.cpp, solver_thin.cpp), handed out block by block to
// the H-matrix library (compressed.h; docs/theory/bem.md "compressed operator").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "breach/bem/solver.h"
#include "breach/core/error.h"
#include "breach/core/large_matrix.h"
#include "breach/core/units.h"
#include "compressed.h"
#include "mirror.h"
#include "solver_internal.h"

namespace breach::bem {

using core::Vec3;


const char* LinearSolverName(LinearSolver s) {
  return s == LinearSolver::kDense ? "dense" : s == LinearSolver::kHMatrix ? "hmatrix" : "auto";
}

std::size_t BemSolver::SystemUnknowns() const {
  if (panels_.size() > num_body_ || sym_.order == 1) return panels_.size() + lid_.size();
  return sym_.body.size() + sym_.lid.size();
}

bool BemSolver::UseCompressed() const {
  if (options_.formulation == Formulation::kSource) return false;
  switch (options_.solver) {
    case LinearSolver::kDense: return false;
    case LinearSolver::kHMatrix: return true;
    case LinearSolver::kAuto: break;
  }
  const std::size_t n = SystemUnknowns();
  if (n >= kAutoHMatrixUnknowns) return true;
  const auto avail = static_cast<double>(core::AvailableMemoryBytes());
  return avail > 0.0 && 16.0 * static_cast<double>(n) * static_cast<double>(n) > 0.8 * avail;
}

void BemSolver::SolveCompressed(double omega, const WaveTerm& wave, const Eigen::MatrixXcd& vn, Eigen::MatrixXcd& solution, FrequencyResult& out) const {
  const auto nb = static_cast<Eigen::Index>(num_body_);
  const auto np = static_cast<Eigen::Index>(panels_.size());
  const auto nl = static_cast<Eigen::Index>(lid_.size());
  const Eigen::Index m = vn.cols();
  const double tol = options_.compression_tolerance, depth = options_.depth_m;
  out.solver = "hmatrix";
  out.compression_tolerance = tol;
  out.rcond = 0.0;
  auto keep = [&](const detail::CompressedFigures& f) {
    out.assembly_s += f.assembly_s;
    out.factor_s += f.factor_s;
    out.solve_s += f.solve_s;
    out.max_rank = std::max(out.max_rank, f.max_rank);
    out.operator_bytes = std::max(out.operator_bytes, static_cast<double>(f.bytes));
    out.compression_ratio = f.ratio;
    out.residual = std::max(out.residual, f.residual);
  };
  using Complex = std::complex<double>;
  if (np > nb || sym_.order == 1) {
    // One system over every unknown (body, thin, lid), the rows and columns of SolveSystem and
    // SolveWithThin: body and lid rows
    //   (2 pi | -4 pi) delta - D (body, thin columns) - K (lid columns),  R = -S,
    // thin rows E (body, thin columns), n . grad K (lid columns),  R = F,  b0 = 4 pi vn.
    const Eigen::Index nt = np + nl;
    auto point = [&](Eigen::Index i) -> const Vec3& {
      return i < np ? panels_[static_cast<std::size_t>(i)].centroid : lid_[static_cast<std::size_t>(i - np)].centroid;
    };
    auto profile = [&](Eigen::Index i) { return i < np ? wave.Body(static_cast<std::size_t>(i)) : wave.Surface(); };
    detail::CompressedProblem p;
    for (Eigen::Index i = 0; i < nt; ++i) p.points.push_back(point(i));
    const double far = 4.0 * options_.far_ratio;  // the thin rows' exact range (solver_thin.cpp kThinFar)
    p.entries = [&](const int* rows, int nr, const int* cols, int nc, Complex* oa, Complex* orr, bool smooth) {
      for (int b = 0; b < nc; ++b) {
        const Eigen::Index k = cols[b];
        for (int a = 0; a < nr; ++a) {
          const Eigen::Index i = rows[a];
          const bool thin_row = i >= nb && i < np;
          const Vec3& x = point(i);
          Complex va = 0.0, vr = 0.0;
          if (thin_row && k < np) {
            ThinRowInfluence(x, panels_[static_cast<std::size_t>(i)].normal, static_cast<std::size_t>(k), wave, va, vr, smooth);
          } else if (thin_row) {
            const FlatPanel& pl = lid_[static_cast<std::size_t>(k - np)];
            const Vec3& nx = panels_[static_cast<std::size_t>(i)].normal;
            Complex ew, fw;
            wave.Second(x, nx, pl.centroid, wave.Surface(), Vec3::UnitZ(), 1e-4 * pl.diameter, ew, fw);
            const SourceInfluence si = SourceIntegral(pl, x, smooth ? 0.0 : far);
            Complex g = 2.0 * nx.dot(si.grad) + pl.area * fw;
            vr = 2.0 * nx.dot(si.grad);  // not a source (v is zero here): a smooth filler for the compression of R
            if (std::isfinite(depth)) {
              const Vec3 d(x.x() - pl.centroid.x(), x.y() - pl.centroid.y(), x.z() + 2.0 * depth);
              g -= pl.area * nx.dot(d) / (d.squaredNorm() * d.norm());
            }
            va = wave.nu * g;
          } else if (k < np) {
            Complex dip, src;
            Influence(x, static_cast<std::size_t>(k), wave, dip, src, profile(i), smooth);
            va = (i == k ? 2.0 * core::kPi : 0.0) - dip;
            vr = -src;
          } else {
            va = (i == k ? -4.0 * core::kPi : 0.0) - LidInfluence(x, static_cast<std::size_t>(k - np), wave, i == k, profile(i), smooth);
            vr = -2.0 * SourceIntegral(lid_[static_cast<std::size_t>(k - np)], x, smooth ? 0.0 : options_.far_ratio).s;  // filler, as above
          }
          const long at = static_cast<long>(b) * nr + a;
          if (oa) oa[at] = va;
          // R's columns beyond the body's are not sources (v is zero there) but carry the kernel's
          // smooth values all the same: columns of zeros mislead ACA+'s choice of pivots.
          if (orr) orr[at] = vr;
        }
      }
    };
    // Exact Rankine integrals within far_ratio diameters of the source panel (its images are
    // farther from any point in the water), within kThinFar times that for the thin rows.
    auto diameter = [&](Eigen::Index k) { return k < np ? panels_[static_cast<std::size_t>(k)].diameter : lid_[static_cast<std::size_t>(k - np)].diameter; };
    double dmax = 0.0;
    for (Eigen::Index k = 0; k < nt; ++k) dmax = std::max(dmax, diameter(k));
    p.reach = 1.001 * far * dmax;
    p.exact_pair = [&, far](int i, int k) {
      const double range = (i >= nb && i < np ? far : options_.far_ratio) * diameter(k) * 1.001;
      return (point(i) - point(k)).squaredNorm() <= range * range;
    };
    Eigen::MatrixXcd v = Eigen::MatrixXcd::Zero(nt, m);
    v.topRows(nb) = vn.topRows(nb);
    solution = Eigen::MatrixXcd::Zero(nt, m);
    if (np > nb) solution.middleRows(nb, np - nb) = 4.0 * core::kPi * vn.middleRows(nb, np - nb);
    keep(detail::SolveCompressed(p, v, solution, tol, omega));
    return;
  }
  // By planes of symmetry: one system per character c on the fundamental part, the entries of
  // SolveSymmetric, D^c_ik = sum_g chi_c(g) D_(i, g k).
  const std::vector<int> elements = detail::GroupElements(sym_.mirror_x, sym_.mirror_y);
  const int order = sym_.order;
  const auto nf = static_cast<Eigen::Index>(sym_.body.size());
  const auto nfl = static_cast<Eigen::Index>(sym_.lid.size());
  const Eigen::Index ntf = nf + nfl;
  auto point = [&](Eigen::Index i) -> const Vec3& {
    return i < nf ? panels_[sym_.body[static_cast<std::size_t>(i)][0]].centroid : lid_[sym_.lid[static_cast<std::size_t>(i - nf)][0]].centroid;
  };
  auto profile = [&](Eigen::Index i) { return i < nf ? wave.Body(sym_.body[static_cast<std::size_t>(i)][0]) : wave.Surface(); };
  const std::vector<Eigen::MatrixXcd> vnc = ProjectOnCharacters(vn);
  std::vector<Eigen::MatrixXcd> by_character;
  for (int c = 0; c < order; ++c) {
    detail::CompressedProblem p;
    for (Eigen::Index i = 0; i < ntf; ++i) p.points.push_back(point(i));
    p.entries = [&, c](const int* rows, int nr, const int* cols, int nc, Complex* oa, Complex* orr, bool smooth) {
      for (int b = 0; b < nc; ++b) {
        const Eigen::Index k = cols[b];
        for (int a = 0; a < nr; ++a) {
          const Eigen::Index i = rows[a];
          Complex va = 0.0, vr = 0.0;
          for (int e = 0; e < order; ++e) {
            const int g = elements[static_cast<std::size_t>(e)];
            const double x = detail::Character(order, c, g);
            if (k < nf) {
              Complex dip, src;
              Influence(point(i), sym_.body[static_cast<std::size_t>(k)][static_cast<std::size_t>(g)], wave, dip, src, profile(i), smooth);
              va -= x * dip;
              vr -= x * src;
            } else if (oa) {
              va -= x * LidInfluence(point(i), sym_.lid[static_cast<std::size_t>(k - nf)][static_cast<std::size_t>(g)], wave, i == k && g == 0, profile(i), smooth);
            }
          }
          if (i == k) va += k < nf ? 2.0 * core::kPi : -4.0 * core::kPi;
          const long at = static_cast<long>(b) * nr + a;
          if (oa) oa[at] = va;
          if (orr) orr[at] = vr;
        }
      }
    };
    // A pair is exact when any image g k of the source panel is within far_ratio diameters of x_i.
    auto image = [&](Eigen::Index k, int g) -> const FlatPanel& {
      return k < nf ? panels_[sym_.body[static_cast<std::size_t>(k)][static_cast<std::size_t>(g)]] : lid_[sym_.lid[static_cast<std::size_t>(k - nf)][static_cast<std::size_t>(g)]];
    };
    p.reach = std::numeric_limits<double>::infinity();
    p.exact_pair = [&](int i, int k) {
      for (int e = 0; e < order; ++e) {
        const FlatPanel& q = image(k, elements[static_cast<std::size_t>(e)]);
        const double range = options_.far_ratio * q.diameter * 1.001;
        if ((point(i) - q.centroid).squaredNorm() <= range * range) return true;
      }
      return false;
    };
    Eigen::MatrixXcd v = Eigen::MatrixXcd::Zero(ntf, m);
    v.topRows(nf) = vnc[static_cast<std::size_t>(c)];
    Eigen::MatrixXcd x = Eigen::MatrixXcd::Zero(ntf, m);
    keep(detail::SolveCompressed(p, v, x, tol, omega));
    by_character.push_back(std::move(x));
  }
  solution = FromCharacters(by_character, m);
}

}  // namespace breach::bem
