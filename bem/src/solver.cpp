#include "breach/bem/solver.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <map>
#include <optional>
#include <string>

#define lapack_complex_float std::complex<float>
#define lapack_complex_double std::complex<double>
#include <lapacke.h>

#include <Eigen/LU>

#include "mirror.h"
#include "compressed.h"
#include "solver_internal.h"
#include "breach/bem/green_deep.h"
#include "breach/bem/quadrature.h"
#include "breach/core/error.h"
#include "breach/core/large_matrix.h"
#include "breach/core/units.h"

namespace breach::bem {

using core::Vec3;

namespace detail {

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double FactorAndSolve(core::LargeComplexMatrix& a, Eigen::MatrixXcd& b, double omega, double& factor_s, double& solve_s) {
  const auto t_lu = std::chrono::steady_clock::now();
  const auto ln = static_cast<lapack_int>(a.rows());
  const double anorm = LAPACKE_zlange(LAPACK_COL_MAJOR, '1', ln, ln, a.data(), ln);
  std::vector<lapack_int> ipiv(static_cast<std::size_t>(a.rows()));
  lapack_int info = LAPACKE_zgetrf(LAPACK_COL_MAJOR, ln, ln, a.data(), ln, ipiv.data());
  double rcond = 0.0;
  if (info == 0) LAPACKE_zgecon(LAPACK_COL_MAJOR, '1', ln, a.data(), ln, anorm, &rcond);
  factor_s += Seconds(t_lu);
  if (info != 0 || !(rcond > 1e-10))
    throw core::NumericalError("bem: the influence matrix at omega = " + std::to_string(omega) + " rad/s is singular or ill-conditioned (rcond " +
                               std::to_string(rcond) + "); an irregular frequency (try the lid) or a bad mesh (breach mesh check)");
  const auto t_solve = std::chrono::steady_clock::now();
  info = LAPACKE_zgetrs(LAPACK_COL_MAJOR, 'N', ln, static_cast<lapack_int>(b.cols()), a.data(), ln, ipiv.data(), b.data(), ln);
  if (info != 0) throw core::NumericalError("bem: the LU solve failed at omega = " + std::to_string(omega) + " rad/s (info " + std::to_string(info) + ")");
  solve_s += Seconds(t_solve);
  return rcond;
}

}  // namespace detail

std::size_t EstimateMemoryBytes(std::size_t n, std::size_t headings, Formulation formulation, LinearSolver solver, double tolerance) {
  // D (N x N complex, factorised in place), right-hand sides and solutions, one thread-local
  // copy of the right-hand sides per thread (2 here), panel data; the source formulation also
  // keeps S (N x N complex). The H-matrix: its operators and LU (compressed.h).
  const std::size_t m = 6 + headings;
  const std::size_t vectors = 16 * n * m * 4 + 512 * n;
  const bool compressed = formulation == Formulation::kPotential &&
                          (solver == LinearSolver::kHMatrix || (solver == LinearSolver::kAuto && n >= kAutoHMatrixUnknowns));
  if (compressed) return detail::EstimateCompressedBytes(n, tolerance) + vectors;
  return (formulation == Formulation::kSource ? 32 : 16) * n * n + vectors;
}

void CheckMemoryFits(std::size_t n, const BemOptions& o, double available) {
  const bool dense = o.formulation == Formulation::kSource || o.solver == LinearSolver::kDense;
  const double gib = 1024.0 * 1024.0 * 1024.0;
  const double need = static_cast<double>(EstimateMemoryBytes(n, o.headings_rad.size(), o.formulation, o.solver, o.compression_tolerance));
  if (!(available > 0.0) || need <= 0.9 * available) return;
  const bool compressed = !dense && (o.solver == LinearSolver::kHMatrix || n >= kAutoHMatrixUnknowns);
  char buf[400];
  std::snprintf(buf, sizeof buf, "bem: %zu unknowns need an estimated %.3g GiB with the %s but only %.3g GiB are available: coarsen the mesh%s", n,
                need / gib, compressed ? "H-matrix solver (even compressed)" : "dense solver", available / gib,
                compressed ? " or loosen --compression-tolerance" : " or use --solver hmatrix");
  throw core::InputError(buf);
}

const char* FormulationName(Formulation f) { return f == Formulation::kSource ? "source" : "potential"; }

void BemOptions::Validate() const {
  auto fail = [](const std::string& field, const std::string& bound, double found) {
    throw core::InputError("bem options: " + field + " must be " + bound + ", found " + std::to_string(found));
  };
  if (!(rho_kg_m3 > 0.0) || !std::isfinite(rho_kg_m3)) fail("rho_kg_m3", "positive and finite", rho_kg_m3);
  if (!(gravity_m_s2 > 0.0) || !std::isfinite(gravity_m_s2)) fail("gravity_m_s2", "positive and finite", gravity_m_s2);
  if (!(depth_m > 0.0)) fail("depth_m (the water depth)", "positive (infinity for deep water)", depth_m);
  if (!(far_ratio >= 1.0) || !std::isfinite(far_ratio)) fail("far_ratio", "at least 1 and finite", far_ratio);
  if (!reference_point_m.allFinite()) throw core::InputError("bem options: reference_point_m must be finite");
  if (headings_rad.empty()) throw core::InputError("bem options: headings_rad is empty (give at least one heading)");
  for (double h : headings_rad)
    if (!std::isfinite(h)) fail("headings_rad", "finite", h);
  if (!(compression_tolerance > 0.0 && compression_tolerance <= 1e-2))
    fail("compression_tolerance (the H-matrix's relative accuracy)", "in (0, 1e-2]", compression_tolerance);
  if (solver == LinearSolver::kHMatrix && formulation == Formulation::kSource)
    throw core::InputError("bem options: the H-matrix solver works with the potential formulation only (the source formulation is dense)");
}

BemSolver::BemSolver(const core::Mesh& mesh, BemOptions options, const core::Mesh& lid, std::optional<SymmetryPlanes> symmetry, const core::Mesh& thin)
    : options_(std::move(options)) {
  options_.Validate();
  if (mesh.num_panels() == 0 && thin.num_panels() == 0) throw core::InputError("bem: the mesh has no panels");
  for (const core::Mesh* m : {&mesh, &lid, &thin})
    for (std::size_t v = 0; v < m->num_vertices(); ++v)
      if (!m->vertices[v].allFinite())
        throw core::InputError(std::string("bem: vertex ") + std::to_string(v) + " of the " + (m == &mesh ? "wetted surface" : m == &lid ? "lid" : "thin walls") +
                               " has non-finite coordinates (NaN or infinity)");
  if (thin.num_panels() > 0) {
    if (options_.formulation == Formulation::kSource)
      throw core::InputError("bem: thin-wall panels need the potential formulation (the source formulation has no dipole panels)");
    if (symmetry && symmetry->any()) throw core::InputError("bem: planes of symmetry are not used with thin-wall panels (give none)");
    symmetry = SymmetryPlanes{};
  }
  const double depth = options_.depth_m;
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
  if (options_.formulation == Formulation::kSource && lid.num_panels() > 0)
    throw core::InputError("bem: the source formulation has no irregular-frequency removal: give no lid (--lid none)");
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
  // The wetted surface must enclose the displaced volume with the waterplane (which adds nothing to
  // these integrals): the divergence theorem gives it three times, integral of x n_x, y n_y and
  // z n_z over the panels (exact for flat panels). Inward normals make it negative; a hole below
  // the waterline makes the three disagree (a gap of zero width, e.g. a T-junction, does not).
  // A body of thin walls alone encloses nothing.
  if (!panels_.empty()) {
    double v[3] = {0.0, 0.0, 0.0}, area = 0.0, extent = 0.0;
    for (const FlatPanel& p : panels_) {
      for (int k = 0; k < 3; ++k) v[k] += p.centroid[k] * p.normal[k] * p.area;
      area += p.area;
      extent = std::max(extent, p.centroid.norm() + p.diameter);
    }
    if (!(v[2] > 0.0))
      throw core::InputError("bem: the wetted surface's normals point into the body (displaced volume " + std::to_string(v[2]) +
                             " m^3); give normals out of the body into the water (breach mesh repair orients them)");
    const double tol = 1e-6 * area * extent;
    if (std::abs(v[0] - v[2]) > tol || std::abs(v[1] - v[2]) > tol) {
      const std::string volumes = "volume from x n_x, y n_y, z n_z: " + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " + std::to_string(v[2]) + " m^3";
      const auto holes = detail::UncoveredBoundaryEdges(mesh, panels_);
      if (!holes.empty()) {
        double widest = 0.0;
        for (const auto& h : holes) widest = std::max(widest, h.gap);
        char where[200];
        std::snprintf(where, sizeof where, "%zu free edge(s) below the waterline border no other panel (gaps up to %.3g m), the first at (%.4g, %.4g, %.4g) m on panel %zu",
                      holes.size(), widest, holes.front().midpoint.x(), holes.front().midpoint.y(), holes.front().midpoint.z(), holes.front().panel);
        // A zero-thickness plate (strake, fin) has free edges too, but no gap solves it: it is
        // wetted on both sides, which one sheet of source-and-dipole panels cannot represent.
        std::vector<std::size_t> edge_panels;
        for (const auto& h : holes) edge_panels.push_back(h.panel);
        std::sort(edge_panels.begin(), edge_panels.end());
        edge_panels.erase(std::unique(edge_panels.begin(), edge_panels.end()), edge_panels.end());
        const auto sheets = detail::TwoSidedPanels(mesh, edge_panels);
        double sheet_area = 0.0;
        for (std::size_t k : sheets) sheet_area += panels_[k].area;
        std::string sheet_note;
        if (!sheets.empty() && sheet_area <= 0.01 * area) {
          // A few stray panels where members meet (six where HAMS's OC4 pontoons end on the base
          // columns, as tests/test_bem_nemoh.cpp assembles that mesh): told, and solved as meshed.
          char buf[200];
          std::snprintf(buf, sizeof buf, "; %zu panel(s) along the free edges are wetted on both sides (%.3g m^2, %.2g %% of the wetted surface: too little to matter), solved as meshed",
                        sheets.size(), sheet_area, 100.0 * sheet_area / area);
          sheet_note = buf;
        } else if (!sheets.empty()) {
          std::string list;
          for (std::size_t k = 0; k < sheets.size() && k < 8; ++k) list += (k ? ", " : "") + std::to_string(sheets[k]);
          if (sheets.size() > 8) list += " and " + std::to_string(sheets.size() - 8) + " more";
          const auto g = mesh.Geometry(sheets.front());
          char at[120];
          std::snprintf(at, sizeof at, " (the first at (%.4g, %.4g, %.4g) m)", g.centroid.x(), g.centroid.y(), g.centroid.z());
          char share[120];
          std::snprintf(share, sizeof share, ", %.3g m^2 along its free edges alone, %.2g %% of the wetted surface,", sheet_area, 100.0 * sheet_area / area);
          throw core::InputError("bem: panels " + list + at + share +
                                 " are wetted on both sides: a zero-thickness plate (a strake, fin or bilge keel) meshed as one "
                                 "sheet, which this panel method cannot solve as a body surface (with or without --accept-gaps; "
                                 "thin walls are modelled only as a damaged hull's plating). Give the plate its thickness (a "
                                 "closed surface) or leave it out");
        }
        if (!options_.accept_gaps)
          throw core::InputError("bem: the wetted surface is not closed below the waterline (" + volumes + "): " + where +
                                 ": a hole or missing panels (breach mesh check lists the boundary edges; --accept-gaps solves it as meshed)");
        mesh_note_ = std::string("the wetted surface is not closed below the waterline, solved as meshed (gaps accepted): ") + where + "; " + volumes + sheet_note;
      } else {
        // Every free edge lies on another panel: components that abut or overlap without being
        // joined (e.g. a brace ending on a column's wall). Solved as meshed, the patch a brace
        // covers stays wetted, as in the codes that accept such meshes; the caller is told.
        char note[256];
        std::snprintf(note, sizeof note, "the wetted surface is made of components that abut or overlap without shared edges (volumes %.6g, %.6g, %.6g m^3 differ by %.2g %%)",
                      v[0], v[1], v[2], 100.0 * std::max(std::abs(v[0] - v[2]), std::abs(v[1] - v[2])) / std::abs(v[2]));
        mesh_note_ = note;
      }
    }
  }
  generalized_normals_.resize(static_cast<Eigen::Index>(panels_.size()), 6);
  double r2_area = 0.0, total_area = 0.0;
  for (std::size_t i = 0; i < panels_.size(); ++i) {
    const FlatPanel& p = panels_[i];
    const Vec3 r = p.centroid - options_.reference_point_m;
    r2_area += r.squaredNorm() * p.area;
    total_area += p.area;
    const Vec3 rot = r.cross(p.normal);
    for (int k = 0; k < 3; ++k) {
      generalized_normals_(static_cast<Eigen::Index>(i), k) = p.normal[k];
      generalized_normals_(static_cast<Eigen::Index>(i), 3 + k) = rot[k];
    }
  }
  length_scale_m_ = total_area > 0.0 && r2_area > 0.0 ? std::sqrt(r2_area / total_area) : 1.0;
  num_body_ = panels_.size();
  // Thin walls after the body: their panels, images and generalised normals in the same arrays.
  for (std::size_t i = 0; i < thin.num_panels(); ++i) {
    const auto& p = thin.panels[i];
    Vec3 c[4], m[4];
    double zmax = -1e300, zmin = 1e300;
    for (int k = 0; k < p.size(); ++k) {
      c[k] = thin.vertex(p, k);
      zmax = std::max(zmax, c[k].z());
      zmin = std::min(zmin, c[k].z());
    }
    const FlatPanel fp = MakePanel(c, p.size());
    if (!(fp.area > 0.0)) throw core::InputError("bem: thin-wall panel " + std::to_string(i) + " has zero area");
    if (zmax > 1e-6 * fp.diameter || fp.centroid.z() > -1e-9 * fp.diameter)
      throw core::InputError("bem: thin-wall panel " + std::to_string(i) + " reaches above the free surface z = 0 (highest corner z = " + std::to_string(zmax) + " m)");
    if (std::isfinite(depth) && zmin < -depth * (1.0 + 1e-9))
      throw core::InputError("bem: thin-wall panel " + std::to_string(i) + " reaches below the sea bed (corner z = " + std::to_string(zmin) + " m, depth " +
                             std::to_string(depth) + " m)");
    panels_.push_back(fp);
    for (int k = 0; k < p.size(); ++k) {
      m[k] = c[p.size() - 1 - k];
      m[k].z() = -m[k].z();
    }
    images_.push_back(MakePanel(m, p.size()));
    if (std::isfinite(depth)) {
      for (int k = 0; k < p.size(); ++k) {
        m[k] = c[p.size() - 1 - k];
        m[k].z() = -2.0 * depth - m[k].z();
      }
      bottom_images_.push_back(MakePanel(m, p.size()));
    }
  }
  if (num_body_ == 0) {  // thin walls alone: their radius of gyration
    double r2 = 0.0, a = 0.0;
    for (const FlatPanel& p : panels_) {
      r2 += (p.centroid - options_.reference_point_m).squaredNorm() * p.area;
      a += p.area;
    }
    length_scale_m_ = a > 0.0 && r2 > 0.0 ? std::sqrt(r2 / a) : 1.0;
  }
  if (panels_.size() > num_body_) {
    generalized_normals_.conservativeResize(static_cast<Eigen::Index>(panels_.size()), 6);
    for (std::size_t i = num_body_; i < panels_.size(); ++i) {
      const FlatPanel& p = panels_[i];
      const Vec3 rot = (p.centroid - options_.reference_point_m).cross(p.normal);
      for (int k = 0; k < 3; ++k) {
        generalized_normals_(static_cast<Eigen::Index>(i), k) = p.normal[k];
        generalized_normals_(static_cast<Eigen::Index>(i), 3 + k) = rot[k];
      }
    }
  }
  BuildSymmetry(symmetry ? *symmetry : detail::DetectPlanes(panels_, lid_, options_));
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
  EvaluateWith(x, Body(i), q, Body(k), w, dw_dr, dw_dzeta, dw_dz);
}

void BemSolver::WaveTerm::EvaluateWith(const Vec3& x, const FiniteDepthGreen::Profile* px, const Vec3& q, const FiniteDepthGreen::Profile* pq,
                                        Complex& w, Complex& dw_dr, Complex& dw_dzeta, Complex& dw_dz) const {
  if (!finite || px == nullptr || pq == nullptr) return Evaluate(x, q, w, dw_dr, dw_dzeta, dw_dz);
  const double dx = q.x() - x.x(), dy = q.y() - x.y();
  const FiniteDepthWavePart p = finite->Evaluate(std::sqrt(dx * dx + dy * dy), x.z(), q.z(), *px, *pq);
  w = p.w;
  dw_dr = p.dw_dr;
  dw_dzeta = p.dw_dzeta;
  dw_dz = p.dw_dz;
}

std::unique_ptr<FiniteDepthGreen> BemSolver::MakeTable(const WaveCondition& wave, const std::vector<Vec3>& extra) const {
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
  // The thin rows difference the wave term over 1e-4 of a panel's diameter about its centroid.
  double pad = 0.0;
  for (std::size_t k = num_body_; k < panels_.size(); ++k) pad = std::max(pad, 2e-4 * panels_[k].diameter);
  for (const FlatPanel& p : lid_)
    if (panels_.size() > num_body_) pad = std::max(pad, 2e-4 * p.diameter);
  const double r_max = std::hypot(xmax - xmin, ymax - ymin) + pad;
  zmin = std::max(zmin - pad, -options_.depth_m);
  return std::make_unique<FiniteDepthGreen>(wave.nu_per_m, options_.depth_m, r_max, std::min(zmin, -1e-6 * options_.depth_m), true, wave.k0_per_m);
}

SourceInfluence BemSolver::RankineWithImages(const Vec3& x, std::size_t k, bool smooth) const {
  const double far = smooth ? 0.0 : options_.far_ratio;
  SourceInfluence r = SourceIntegral(panels_[k], x, far);
  auto add = [&](const FlatPanel& image) {
    const SourceInfluence t = SourceIntegral(image, x, far);
    r.s += t.s;
    r.grad += t.grad;
    r.omega += t.omega;
  };
  add(images_[k]);
  if (!bottom_images_.empty()) add(bottom_images_[k]);
  return r;
}

void BemSolver::RankineInfluence(const Vec3& x, std::size_t k, double& dipole, double& source, bool smooth) const {
  const SourceInfluence r = RankineWithImages(x, k, smooth);
  dipole = r.omega;
  source = r.s;
}

void BemSolver::RankinePair(const Vec3& xa, std::size_t kb, const Vec3& xb, std::size_t ka, double& dip_ab, double& src_ab, double& dip_ba,
                            double& src_ba) const {
  dip_ab = src_ab = dip_ba = src_ba = 0.0;
  const double fr2 = options_.far_ratio * options_.far_ratio;
  // One direction: the monopole with the shared distance when far, else the exact integral.
  auto add = [&](const FlatPanel& p, const Vec3& x, const Vec3& r, bool far, double inv, double& src, double& dip) {
    if (far) {
      src += p.area * inv;
      dip += p.area * r.dot(p.normal) * inv * inv * inv;
    } else {
      const SourceInfluence t = SourceIntegral(p, x, options_.far_ratio);
      src += t.s;
      dip += t.omega;
    }
  };
  auto one = [&](const FlatPanel& pb, const FlatPanel& pa) {
    // (xa, pb) and (xb, pa): exact integrals within far_ratio diameters, else monopoles.
    const Vec3 rab = xa - pb.centroid, rba = xb - pa.centroid;
    const double d2 = rab.squaredNorm();
    const bool far_ab = d2 > fr2 * pb.diameter * pb.diameter, far_ba = d2 > fr2 * pa.diameter * pa.diameter;
    const double inv = (far_ab || far_ba) ? 1.0 / std::sqrt(d2) : 0.0;
    add(pb, xa, rab, far_ab, inv, src_ab, dip_ab);
    add(pa, xb, rba, far_ba, inv, src_ba, dip_ba);
  };
  one(panels_[kb], panels_[ka]);
  one(images_[kb], images_[ka]);
  if (!bottom_images_.empty()) one(bottom_images_[kb], bottom_images_[ka]);
}

void BemSolver::Influence(const Vec3& x, std::size_t k, const WaveTerm& wave, Complex& dipole, Complex& source,
                          const FiniteDepthGreen::Profile* px, bool smooth) const {
  const FlatPanel& p = panels_[k];
  double rd, rs;
  RankineInfluence(x, k, rd, rs, smooth);
  // Wave term W at the centroid q of panel k (one point).
  // Tried: 3 x 3 Gauss points on panels within two diameters. It moved test02's values by up to
  // 2 % but made the small pitch and roll damping of test01 worse (-3.5 % against +0.8 %) and could
  // turn it negative: the gradient of W has a 1/rho part at the image of x, which sits just above
  // the waterline panels, and needs singularity subtraction rather than more points.
  const Vec3& q = p.centroid;
  Complex w, dw_dr, dw_dv, dw_dz;
  wave.EvaluateWith(x, px, q, wave.Body(k), w, dw_dr, dw_dv, dw_dz);
  const double dx = q.x() - x.x(), dy = q.y() - x.y();
  const double r = std::sqrt(dx * dx + dy * dy);
  // grad_q W . n = dW/dR (q_h - x_h) . n_h / R + dW/dzeta n_z
  const double radial = r > 0.0 ? (dx * p.normal.x() + dy * p.normal.y()) / r : 0.0;
  dipole = rd + p.area * (dw_dr * radial + dw_dv * p.normal.z());
  source = rs + p.area * w;
}

Complex BemSolver::LidInfluence(const Vec3& x, std::size_t l, const WaveTerm& wave, bool self, const FiniteDepthGreen::Profile* px, bool smooth) const {
  const FlatPanel& p = lid_[l];
  // Rankine part: the panel and its image coincide (2/r on zeta = 0); in finite depth the bottom
  // image (at distance >= 2h + z from x, smooth) joins the wave term.
  const double rankine = 2.0 * SourceIntegral(p, x, smooth ? 0.0 : options_.far_ratio).s;
  const double depth = options_.depth_m;
  auto value = [&](const Vec3& q) {
    Complex w, dr, dzeta, dz;
    wave.EvaluateWith(x, px, q, wave.Surface(), w, dr, dzeta, dz);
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

void BemSolver::BoundaryData(const WaveCondition& wc, Eigen::MatrixXcd& vn, Eigen::MatrixXcd* phi_inc, Eigen::MatrixXcd* dphi_inc) const {
  // Normal velocities: the six radiation modes, then -dphi_I/dn per heading; the incident
  // potential and its normal derivative at the centroids.
  const double g = options_.gravity_m_s2, k = wc.k0_per_m, omega = wc.omega_rad_s;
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
      detail::Incident(omega, k, g, options_.depth_m, options_.headings_rad[static_cast<std::size_t>(h)], p.centroid, phi, grad);
      const Complex dn = grad.x() * p.normal.x() + grad.y() * p.normal.y() + grad.z() * p.normal.z();
      if (phi_inc) (*phi_inc)(i, h) = phi;
      if (dphi_inc) (*dphi_inc)(i, h) = dn;
      vn(i, 6 + h) = -dn;
    }
  }
}


void BemSolver::SolveSystem(double omega, const WaveTerm& wave, const Eigen::MatrixXcd& vn, Eigen::MatrixXcd& rhs, FrequencyResult& out) const {
  const auto t_start = std::chrono::steady_clock::now();
  const auto n = static_cast<Eigen::Index>(panels_.size());
  const Eigen::Index m = vn.cols();
  // Assembly by columns (panel k's influence on every collocation point), the right-hand side
  // rhs = S vn accumulated per thread. With a lid, rows and columns n.. belong to its panels:
  //   body rows:  2 pi phi_i - sum D phi - sum_L K G phi' = -sum S vn
  //   lid rows:  -4 pi phi'_i - sum D phi - sum_L K G phi' = -sum S vn.
  const auto nl = static_cast<Eigen::Index>(lid_.size());
  const Eigen::Index nt = n + nl;
  auto point = [&](Eigen::Index i) -> const Vec3& {
    return i < n ? panels_[static_cast<std::size_t>(i)].centroid : lid_[static_cast<std::size_t>(i - n)].centroid;
  };
  core::LargeComplexMatrix dmat(nt, nt);
  rhs = Eigen::MatrixXcd::Zero(nt, m);
  // Body-body pairs: the wave term W(x_i, q_k) is symmetric and both points are centroids, so one
  // evaluation serves (i, k) and (k, i) (its derivatives projected on either panel's normal). A
  // thread owns a block of kBlock columns and the same rows left of the diagonal; it runs over the
  // rows i outside and the block's columns inside, so that both (i, k) and (k, i) are written in
  // short contiguous runs of a column. The source integrals go to the right-hand side as
  // contiguous rank-one updates per column.
  constexpr Eigen::Index kBlock = 16;
  const Eigen::Index nblocks = (n + kBlock - 1) / kBlock;
#pragma omp parallel
  {
    Eigen::MatrixXcd local = Eigen::MatrixXcd::Zero(nt, m);
    Eigen::MatrixXcd scol(nt, kBlock), srow(n, kBlock);  // S(i, k) for the block's columns; S(k, i) as srow(i, k - k0)
#pragma omp for schedule(dynamic, 1) nowait
    for (Eigen::Index b = 0; b < nblocks; ++b) {
      const Eigen::Index k0 = b * kBlock, k1 = std::min(n, k0 + kBlock);
      for (Eigen::Index i = 0; i < k1; ++i) {
        const auto is = static_cast<std::size_t>(i);
        const FlatPanel& pi = panels_[is];
        for (Eigen::Index kc = std::max(i, k0); kc < k1; ++kc) {
          const auto ks = static_cast<std::size_t>(kc);
          const FlatPanel& pk = panels_[ks];
          Complex w, dw_dr, dw_dzeta, dw_dz;
          wave.EvaluatePanels(pi.centroid, is, pk.centroid, ks, w, dw_dr, dw_dzeta, dw_dz);
          const double dx = pk.centroid.x() - pi.centroid.x(), dy = pk.centroid.y() - pi.centroid.y();
          const double r = std::sqrt(dx * dx + dy * dy), inv_r = r > 0.0 ? 1.0 / r : 0.0;
          double rd, rs, rd2, rs2;
          RankinePair(pi.centroid, ks, pk.centroid, is, rd, rs, rd2, rs2);
          // (i, k): source q = centroid k, normal n_k; radial direction from x_i to q_k.
          const double radial_k = (dx * pk.normal.x() + dy * pk.normal.y()) * inv_r;
          dmat(i, kc) = (i == kc ? 2.0 * core::kPi : 0.0) - (rd + pk.area * (dw_dr * radial_k + dw_dzeta * pk.normal.z()));
          scol(i, kc - k0) = rs + pk.area * w;
          if (i != kc) {
            // (k, i): source centroid i, field centroid k; its source depth is z_i (dw_dz above).
            const double radial_i = -(dx * pi.normal.x() + dy * pi.normal.y()) * inv_r;
            dmat(kc, i) = -(rd2 + pi.area * (dw_dr * radial_i + dw_dz * pi.normal.z()));
            srow(i, kc - k0) = rs2 + pi.area * w;
          }
        }
      }
      for (Eigen::Index kc = k0; kc < k1; ++kc) {
        const auto ks = static_cast<std::size_t>(kc);
        for (Eigen::Index i = n; i < nt; ++i) {
          Complex dip, src;
          Influence(point(i), ks, wave, dip, src, wave.Surface());  // lid rows: points on z = 0
          dmat(i, kc) = -dip;
          scol(i, kc - k0) = src;
        }
        // Column kc of S (rows 0..kc and the lid rows) times vn(kc, :), and row kc of S
        // (columns 0..kc-1) times vn(0..kc-1, :).
        const auto c = kc - k0;
        for (Eigen::Index j = 0; j < m; ++j) {
          const Complex v = vn(kc, j);
          local.col(j).head(kc + 1) -= scol.col(c).head(kc + 1) * v;
          if (nl > 0) local.col(j).tail(nl) -= scol.col(c).tail(nl) * v;
          if (kc > 0) local(kc, j) -= srow.col(c).head(kc).cwiseProduct(vn.col(j).head(kc)).sum();
        }
      }
    }
#pragma omp for schedule(dynamic, 8)
    for (Eigen::Index kc = n; kc < nt; ++kc)
      for (Eigen::Index i = 0; i < nt; ++i)
        dmat(i, kc) = (i == kc ? -4.0 * core::kPi : 0.0) -
                      LidInfluence(point(i), static_cast<std::size_t>(kc - n), wave, i == kc, i < n ? wave.Body(static_cast<std::size_t>(i)) : wave.Surface());
#pragma omp critical
    rhs += local;
  }
  out.assembly_s = detail::Seconds(t_start);
  out.rcond = detail::FactorAndSolve(dmat, rhs, omega, out.factor_s, out.solve_s);
}

void BemSolver::SolveSource(double omega, const WaveTerm& wave, const Eigen::MatrixXcd& vn, Eigen::MatrixXcd& solution, FrequencyResult& out) const {
  // M sigma = vn with M_ik = -2 pi delta_ik + integral over panel k (and its images) of dG/dn_x at
  // centroid i; then phi_i = sum_k S_ik sigma_k, S_ik = integral over panel k of G. The Rankine
  // parts exactly (their gradient in the field point), the wave term at the centroid of panel k.
  const auto t_start = std::chrono::steady_clock::now();
  const auto n = static_cast<Eigen::Index>(panels_.size());
  core::LargeComplexMatrix m(n, n), s(n, n);
#pragma omp parallel for schedule(dynamic, 8)
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const FlatPanel& pk = panels_[ks];
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto is = static_cast<std::size_t>(i);
      const FlatPanel& pi = panels_[is];
      const Vec3& x = pi.centroid;
      const SourceInfluence r = RankineWithImages(x, ks);
      Complex w, dw_dr, dw_dzeta, dw_dz;
      wave.EvaluatePanels(x, is, pk.centroid, ks, w, dw_dr, dw_dzeta, dw_dz);
      const double dx = x.x() - pk.centroid.x(), dy = x.y() - pk.centroid.y(), rh = std::sqrt(dx * dx + dy * dy);
      const double radial = rh > 0.0 ? (dx * pi.normal.x() + dy * pi.normal.y()) / rh : 0.0;  // grad_x R . n_i
      m(i, k) = (i == k ? -2.0 * core::kPi : 0.0) + r.grad.dot(pi.normal) + pk.area * (dw_dr * radial + dw_dz * pi.normal.z());
      s(i, k) = r.s + pk.area * w;
    }
  }
  out.assembly_s = detail::Seconds(t_start);
  Eigen::MatrixXcd sigma = vn;
  out.rcond = detail::FactorAndSolve(m, sigma, omega, out.factor_s, out.solve_s);
  const auto t_phi = std::chrono::steady_clock::now();
  solution = s.map() * sigma;
  out.solve_s += detail::Seconds(t_phi);
}

void BemSolver::FarField(const WaveCondition& wc, const Eigen::MatrixXcd& phi_rad, FrequencyResult& out) const {
  // Haskind's excitation X_k(b) = i omega rho integral (phi_I n_k - phi_k dphi_I/dn) dS on M
  // headings b_m = 2 pi m / M; the trapezoidal rule on the circle converges spectrally once M
  // exceeds twice k times the largest horizontal distance of the body from the origin (the
  // highest Fourier order of X(b)).
  const double omega = wc.omega_rad_s, k = wc.k0_per_m, g = options_.gravity_m_s2, rho = options_.rho_kg_m3;
  const double h = options_.depth_m;
  const auto n = static_cast<Eigen::Index>(panels_.size());
  double reach = 0.0;
  for (const FlatPanel& p : panels_) reach = std::max(reach, std::hypot(p.centroid.x(), p.centroid.y()));
  const auto m = static_cast<Eigen::Index>(4 * (static_cast<long>(std::ceil(0.5 * k * reach)) + 12));
  Eigen::MatrixXcd phi_i(n, m), dn_i(n, m);
  for (Eigen::Index i = 0; i < n; ++i) {
    const FlatPanel& p = panels_[static_cast<std::size_t>(i)];
    for (Eigen::Index b = 0; b < m; ++b) {
      Complex phi;
      Eigen::Vector3cd grad;
      detail::Incident(omega, k, g, h, 2.0 * core::kPi * static_cast<double>(b) / static_cast<double>(m), p.centroid, phi, grad);
      phi_i(i, b) = static_cast<std::size_t>(i) < num_body_ ? phi * p.area : Complex(0.0);  // thin walls: continuous phi_I
      dn_i(i, b) = (grad.x() * p.normal.x() + grad.y() * p.normal.y() + grad.z() * p.normal.z()) * p.area;
    }
  }
  const Complex iwr(0.0, omega * rho);
  const Eigen::MatrixXcd x = iwr * (generalized_normals_.transpose().cast<Complex>() * phi_i - phi_rad.transpose() * dn_i);  // 6 x M
  // Group velocity c_g = (omega / 2k) (1 + 2kh / sinh 2kh); deep water omega / 2k.
  const double two_kh = 2.0 * k * h;
  const double cg = omega / (2.0 * k) * (1.0 + (std::isfinite(h) && two_kh < 700.0 ? two_kh / std::sinh(two_kh) : 0.0));
  const double factor = k / (8.0 * core::kPi * rho * g * cg) * (2.0 * core::kPi / static_cast<double>(m));
  out.damping_far_field = factor * (x * x.adjoint()).real();
  for (int j = 0; j < 6; ++j) out.haskind_peak[j] = x.row(j).cwiseAbs().maxCoeff();
}

FrequencyResult BemSolver::Solve(double omega) const {
  if (!(omega > 0.0) || !std::isfinite(omega))
    throw core::InputError("bem: the frequency must be positive and finite (got omega = " + std::to_string(omega) +
                           " rad/s); the limits 0 and infinity are computed by AddedMassLimit");
  const auto t_start = std::chrono::steady_clock::now();
  const WaveCondition wc = WaveCondition::At(omega, options_.gravity_m_s2, options_.depth_m);
  const double nu = wc.nu_per_m, rho = options_.rho_kg_m3;
  const auto n = static_cast<Eigen::Index>(panels_.size());
  const std::unique_ptr<FiniteDepthGreen> table = MakeTable(wc, {});
  WaveTerm wave{nu, table.get(), {}, {}, false};
  if (table) {
    for (const FlatPanel& p : panels_) wave.profile.push_back(table->DepthProfile(p.centroid.z()));
    wave.surface = table->DepthProfile(0.0);
    wave.has_surface = true;
  }
  const auto nh = static_cast<Eigen::Index>(options_.headings_rad.size());
  Eigen::MatrixXcd vn, phi_inc, dphi_inc;
  BoundaryData(wc, vn, &phi_inc, &dphi_inc);
  FrequencyResult out;
  out.omega_rad_s = omega;
  out.wavenumber_per_m = wc.k0_per_m;
  const double setup_s = detail::Seconds(t_start);  // the finite-depth table and the boundary data
  Eigen::MatrixXcd rhs;
  // The incident potential is continuous through a thin wall: no Froude-Krylov force on it (the
  // Haskind and far-field integrals keep its dphi_I/dn times the jump).
  const auto nthin = static_cast<Eigen::Index>(panels_.size() - num_body_);
  if (nthin > 0) phi_inc.bottomRows(nthin).setZero();
  if (options_.formulation == Formulation::kSource) SolveSource(omega, wave, vn, rhs, out);
  else if (UseCompressed()) SolveCompressed(omega, wave, vn, rhs, out);
  else if (nthin > 0) SolveWithThin(omega, wave, vn, rhs, out);
  else if (sym_.order > 1) SolveSymmetric(omega, wave, vn, rhs, out);
  else SolveSystem(omega, wave, vn, rhs, out);
  out.assembly_s += setup_s;
  const auto t_solve = std::chrono::steady_clock::now();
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
  FarField(wc, phi.leftCols(6), out);
  out.solve_s += detail::Seconds(t_solve);
  if (options_.keep_potentials) out.potentials = rhs;  // body rows, then the lid's auxiliary unknowns
  return out;
}

}  // namespace breach::bem
