#include "breach/bem/limits.h"

#include <Eigen/LU>
#include <cmath>
#include <vector>

#include "breach/bem/rankine.h"
#include "breach/core/error.h"
#include "breach/core/units.h"

namespace breach::bem {

using core::Vec3;

Eigen::Matrix<double, 6, 6> AddedMassLimit(const core::Mesh& mesh, FrequencyLimit limit, const LimitOptions& o) {
  const auto n = static_cast<Eigen::Index>(mesh.num_panels());
  if (n == 0) throw core::InputError("added mass: the mesh has no panels");
  std::vector<FlatPanel> panels, images;
  panels.reserve(mesh.num_panels());
  const double zfs = o.free_surface_z_m;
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
    }
  }
  const double sign = limit == FrequencyLimit::kZero ? 1.0 : -1.0;
  // Potential formulation (Green's second identity, x on the body, n into the fluid):
  //   2 pi phi_i - sum_k D_ik phi_k = - sum_k S_ik dphi/dn_k,
  // D_ik the solid angle of panel k (and its image) at x_i, S_ik the source integral.
  Eigen::MatrixXd dipole(n, n), source(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3& x = panels[static_cast<std::size_t>(i)].centroid;
    for (Eigen::Index k = 0; k < n; ++k) {
      SourceInfluence s = SourceIntegral(panels[static_cast<std::size_t>(k)], x, o.far_ratio);
      if (!images.empty()) {
        const SourceInfluence t = SourceIntegral(images[static_cast<std::size_t>(k)], x, o.far_ratio);
        s.s += sign * t.s;
        s.omega += sign * t.omega;
      }
      dipole(i, k) = -s.omega;
      source(i, k) = -s.s;
    }
    dipole(i, i) += 2.0 * core::kPi;
  }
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
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(dipole);
  const double rcond = lu.rcond();
  if (!(rcond > 1e-12)) throw core::NumericalError("added mass: the influence matrix is singular (rcond " + std::to_string(rcond) + "): check the mesh");
  const Eigen::MatrixXd phi = lu.solve(source * normals);
  Eigen::VectorXd area(n);
  for (Eigen::Index i = 0; i < n; ++i) area[i] = panels[static_cast<std::size_t>(i)].area;
  // A_kj = -rho sum_i phi_j(x_i) n_k,i area_i
  Eigen::Matrix<double, 6, 6> a = -o.rho_kg_m3 * normals.transpose() * area.asDiagonal() * phi;
  return a;
}

}  // namespace breach::bem
