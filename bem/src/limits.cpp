#include "breach/bem/limits.h"

#include <lapacke.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "mirror.h"
#include "breach/bem/rankine.h"
#include "breach/core/error.h"
#include "breach/core/units.h"

namespace breach::bem {

using core::Vec3;

core::Matrix66 AddedMassLimit(const core::Mesh& mesh, FrequencyLimit limit, const BemOptions& o, std::optional<SymmetryPlanes> symmetry) {
  o.Validate();
  const auto n = static_cast<Eigen::Index>(mesh.num_panels());
  if (n == 0) throw core::InputError("added mass: the mesh has no panels");
  std::vector<FlatPanel> panels, images;
  const bool finite = std::isfinite(o.depth_m) && limit != FrequencyLimit::kInfiniteFluid;
  // Bottom images (finite depth): for n = +-1 .. +-kImages, the panel shifted by 2nh and its
  // free-surface mirror shifted by 2nh, with their signs; n = +-1 integrated over the panel, the
  // farther ones (at least 2h away) as point sources at their centroids. The truncation leaves
  // terms of relative size (draft / h)^2 / kImages^2 (the pairs n, -n cancel to that order).
  constexpr int kImages = 24;
  struct Image {
    std::size_t panel;
    FlatPanel p;
    double sign;
  };
  std::vector<std::vector<Image>> bottom(finite ? mesh.num_panels() : 0);
  double constant = 0.0;  // the zero-frequency subtraction, sum of 1/(|n| h)
  panels.reserve(mesh.num_panels());
  const double zfs = 0.0;
  for (std::size_t i = 0; i < mesh.num_panels(); ++i) {
    const auto& p = mesh.panels[i];
    Vec3 c[4];
    for (int k = 0; k < p.size(); ++k) c[k] = mesh.vertex(p, k);
    panels.push_back(MakePanel(c, p.size()));
    if (limit != FrequencyLimit::kInfiniteFluid) {
      if (panels.back().centroid.z() > zfs + 1e-9 * panels.back().diameter)
        throw core::InputError("added mass: panel " + std::to_string(i) + " lies above the free surface z = " + std::to_string(zfs) + " m");
      // Mirror image in the free surface, corners reversed so that it stays counter-clockwise.
      Vec3 m[4];
      for (int k = 0; k < p.size(); ++k) {
        m[k] = c[p.size() - 1 - k];
        m[k].z() = 2 * zfs - m[k].z();
      }
      images.push_back(MakePanel(m, p.size()));
      if (finite) {
        if (panels.back().centroid.z() < zfs - o.depth_m)
          throw core::InputError("added mass: panel " + std::to_string(i) + " lies below the sea bed (depth " + std::to_string(o.depth_m) + " m)");
        for (int nn = -kImages; nn <= kImages; ++nn) {
          if (nn == 0) continue;
          const double shift = 2.0 * nn * o.depth_m;
          const double alt = (nn % 2 == 0) ? 1.0 : -1.0;
          Vec3 a[4], b[4];
          for (int k = 0; k < p.size(); ++k) {
            a[k] = c[k] + Vec3(0, 0, shift);
            b[k] = m[k] + Vec3(0, 0, shift);
          }
          const double sa = limit == FrequencyLimit::kZero ? 1.0 : alt, sb = limit == FrequencyLimit::kZero ? 1.0 : -alt;
          bottom[i].push_back({i, MakePanel(a, p.size()), sa});
          bottom[i].push_back({i, MakePanel(b, p.size()), sb});
        }
      }
    }
  }
  const double sign = limit == FrequencyLimit::kZero ? 1.0 : -1.0;
  if (finite && limit == FrequencyLimit::kZero) {
    for (int nn = 1; nn <= kImages; ++nn) constant += 2.0 / (nn * o.depth_m);
    // The constant of the zero-frequency limit: that of the finite-depth Green function as
    // omega -> 0 with its divergent part -(2/h) ln(k0 h) removed. John's series then gives the far
    // field -(2/h) (ln(R / 2h) + gamma); the image sum above has -(2/h) (ln(R / 4h) + gamma), so
    // the difference is -(2/h) ln 2 (checked numerically to 1e-12, docs/theory/bem.md).
    constant += 2.0 / o.depth_m * std::log(2.0);
  }
  // Potential formulation (Green's second identity, x on the body, n into the fluid):
  //   2 pi phi_i - sum_k D_ik phi_k = - sum_k S_ik dphi/dn_k,
  // D_ik the solid angle of panel k (and its images) at x_i, S_ik the source integral. The source
  // matrix is only needed times the six normal velocities: those rows are summed as they are
  // assembled, so the dipole matrices alone are stored.
  Eigen::MatrixXd normals(n, 6);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& p = panels[static_cast<std::size_t>(i)];
    const Vec3 r = p.centroid - o.reference_point_m;
    const Vec3 rot = r.cross(p.normal);
    for (int k = 0; k < 3; ++k) {
      normals(i, k) = p.normal[k];
      normals(i, 3 + k) = rot[k];
    }
  }
  // Planes of symmetry x = 0, y = 0 (the images in the free surface and the bottom keep them): the
  // group elements g (0 identity, 1 mirror y, 2 mirror x, 3 both) map panel k to image(g, k); with
  // the characters chi_c(g) of the group, one system per character on the fundamental part F
  // (y > 0, x > 0 as mirrored), D^c_ik = sum_g chi_c(g) D_(i, g k), r^c_i = (1/|G|) sum_g chi_c(g)
  // r_(g i), and phi_(g k) = sum_c chi_c(g) phi^c_k (as the finite-frequency solver does). The
  // rows r_(g i) come from row i by S_(g i, k) = S_(i, g k).
  const SymmetryPlanes planes = symmetry ? *symmetry : detail::DetectPlanes(panels, {}, o);
  std::optional<std::vector<std::size_t>> partner[2];
  const double tol = detail::MirrorTolerance(panels);
  for (int axis = 0; axis < 2; ++axis)
    if (axis == 0 ? planes.x0 : planes.y0) {
      partner[axis] = detail::MirrorPartners(panels, axis, tol);
      if (!partner[axis])
        throw core::InputError(std::string("added mass: the mesh is not mirrored in the plane ") + (axis == 0 ? "x = 0" : "y = 0") +
                               " that the given symmetry names");
    }
  const bool mx = planes.x0, my = planes.y0;
  const std::vector<int> elements = detail::GroupElements(mx, my);
  const int order = static_cast<int>(elements.size());
  auto image = [&](int g, std::size_t k) {
    if (g == 1) return (*partner[1])[k];
    if (g == 2) return (*partner[0])[k];
    if (g == 3) return (*partner[0])[(*partner[1])[k]];
    return k;
  };
  auto chi = [&](int c, int g) { return detail::Character(order, c, g); };
  std::vector<std::size_t> fundamental;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const Vec3& c = panels[k].centroid;
    if ((my && c.y() < 0.0) || (mx && c.x() < 0.0)) continue;
    fundamental.push_back(k);
  }
  const auto nf = static_cast<Eigen::Index>(fundamental.size());
  if (nf * order != n) throw core::NumericalError("added mass: the planes of symmetry do not split the mesh evenly");
  // owner[k] = (index in F, element g) with k = image(g, F[index]).
  std::vector<std::pair<Eigen::Index, int>> owner(panels.size(), {-1, 0});
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int g : elements) owner[image(g, fundamental[static_cast<std::size_t>(f)])] = {f, g};
  for (const auto& w : owner)
    if (w.first < 0) throw core::NumericalError("added mass: inconsistent planes of symmetry");
  std::vector<Eigen::MatrixXd> dipole(static_cast<std::size_t>(order), Eigen::MatrixXd::Zero(nf, nf));
  std::vector<Eigen::MatrixXd> rhs(static_cast<std::size_t>(order), Eigen::MatrixXd::Zero(nf, 6));
#pragma omp parallel for schedule(dynamic, 8)
  for (Eigen::Index fi = 0; fi < nf; ++fi) {
    const std::size_t i = fundamental[static_cast<std::size_t>(fi)];
    const Vec3& x = panels[i].centroid;
    Eigen::Matrix<double, 4, 6> rows = Eigen::Matrix<double, 4, 6>::Zero();  // r_(g i) per element
    for (Eigen::Index k = 0; k < n; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      SourceInfluence s = SourceIntegral(panels[ku], x, o.far_ratio);
      if (!images.empty()) {
        const SourceInfluence t = SourceIntegral(images[ku], x, o.far_ratio);
        s.s += sign * t.s;
        s.omega += sign * t.omega;
      }
      if (finite) {
        for (const Image& im : bottom[ku]) {
          if (std::abs(im.p.centroid.z() - panels[ku].centroid.z()) < 3.0 * o.depth_m) {
            const SourceInfluence t = SourceIntegral(im.p, x, o.far_ratio);
            s.s += im.sign * t.s;
            s.omega += im.sign * t.omega;
          } else {
            // Point source of strength area at the centroid: integral of 1/r and of d(1/r)/dn_q.
            const Vec3 d = x - im.p.centroid;
            const double r2 = d.squaredNorm(), inv = 1.0 / std::sqrt(r2);
            s.s += im.sign * im.p.area * inv;
            s.omega += im.sign * im.p.area * d.dot(im.p.normal) * inv * inv * inv;
          }
        }
        s.s -= constant * panels[ku].area;
      }
      const auto [kf, gk] = owner[ku];
      for (int c = 0; c < order; ++c) dipole[static_cast<std::size_t>(c)](fi, kf) -= chi(c, gk) * s.omega;
      for (int e = 0; e < order; ++e) {
        const int g = elements[static_cast<std::size_t>(e)];
        rows.row(e) -= s.s * normals.row(static_cast<Eigen::Index>(image(g, ku)));
      }
    }
    for (int c = 0; c < order; ++c) {
      dipole[static_cast<std::size_t>(c)](fi, fi) += 2.0 * core::kPi;
      for (int e = 0; e < order; ++e)
        rhs[static_cast<std::size_t>(c)].row(fi) += chi(c, elements[static_cast<std::size_t>(e)]) / order * rows.row(e);
    }
  }
  // LU through LAPACK (OpenBLAS), with its condition estimate, per character.
  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(n, 6);
  const auto ln = static_cast<lapack_int>(nf);
  std::vector<lapack_int> ipiv(static_cast<std::size_t>(nf));
  for (int c = 0; c < order; ++c) {
    Eigen::MatrixXd& d = dipole[static_cast<std::size_t>(c)];
    Eigen::MatrixXd& r = rhs[static_cast<std::size_t>(c)];
    const double anorm = LAPACKE_dlange(LAPACK_COL_MAJOR, '1', ln, ln, d.data(), ln);
    lapack_int info = LAPACKE_dgetrf(LAPACK_COL_MAJOR, ln, ln, d.data(), ln, ipiv.data());
    double rcond = 0.0;
    if (info == 0) LAPACKE_dgecon(LAPACK_COL_MAJOR, '1', ln, d.data(), ln, anorm, &rcond);
    if (info != 0 || !(rcond > 1e-12))
      throw core::NumericalError("added mass: the influence matrix is singular (rcond " + std::to_string(rcond) + "): check the mesh");
    info = LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', ln, 6, d.data(), ln, ipiv.data(), r.data(), ln);
    if (info != 0) throw core::NumericalError("added mass: the LU solve failed (info " + std::to_string(info) + ")");
    for (Eigen::Index f = 0; f < nf; ++f)
      for (int g : elements) phi.row(static_cast<Eigen::Index>(image(g, fundamental[static_cast<std::size_t>(f)]))) += chi(c, g) * r.row(f);
  }
  Eigen::VectorXd area(n);
  for (Eigen::Index i = 0; i < n; ++i) area[i] = panels[static_cast<std::size_t>(i)].area;
  // A_kj = -rho sum_i phi_j(x_i) n_k,i area_i
  core::Matrix66 a = -o.rho_kg_m3 * normals.transpose() * area.asDiagonal() * phi;
  return a;
}

}  // namespace breach::bem
