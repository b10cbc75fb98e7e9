// Added mass in the frequency limits, which need only the Rankine part of the Green function:
//   infinite fluid      G = 1/r
//   zero frequency      G = 1/r + 1/r'   (rigid free surface, dphi/dz = 0 on z = z_fs)
//   infinite frequency  G = 1/r - 1/r'   (phi = 0 on z = z_fs)
// with r' the distance to the image in the free surface. Potential formulation (Green's second
// identity), constant phi on flat panels, collocation at centroids (docs/theory/bem.md):
//   2 pi phi_i - sum_k D_ik phi_k = - sum_k S_ik n_j,k,
//   A_kj = -rho integral of phi_j n_k dS   (kg, kg m, kg m^2), DOF order surge..yaw about the
// reference point. The mesh is the wetted surface (normals into the fluid), below z_fs.
#pragma once

#include <Eigen/Core>

#include "breach/core/mesh.h"

namespace breach::bem {

enum class FrequencyLimit { kInfiniteFluid, kZero, kInfinite };

struct LimitOptions {
  double rho_kg_m3 = 1025.0;
  core::Vec3 reference_point_m = core::Vec3::Zero();
  double free_surface_z_m = 0.0;
  double far_ratio = 4.0;  // panel integrals exact within this many panel diameters, monopole beyond
};

// Throws InputError for an empty mesh or a panel above the free surface; NumericalError for a
// singular system.
Eigen::Matrix<double, 6, 6> AddedMassLimit(const core::Mesh& wetted, FrequencyLimit limit, const LimitOptions& options);

}  // namespace breach::bem
