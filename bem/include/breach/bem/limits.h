// Added mass in the frequency limits, which need only the Rankine part of the Green function:
//   infinite fluid      G = 1/r
//   zero frequency      G = 1/r + 1/r'   (rigid free surface, dphi/dz = 0 on z = z_fs)
//   infinite frequency  G = 1/r - 1/r'   (phi = 0 on z = z_fs)
// with r' the distance to the image in the free surface. In depth h the rigid bottom adds the
// images at zeta + 2nh and -zeta + 2nh (z_fs = 0), n != 0:
//   infinite frequency  G = sum over n of (-1)^n (1/r_n - 1/r'_n)        (converges)
//   zero frequency      G = 1/r + 1/r' + sum over n != 0 of (1/r_n + 1/r'_n - 1/(|n| h)) - (2/h) ln 2,
// the last the flow between two rigid walls, whose far field -(2/h) ln R fixes no constant by
// itself (it changes A33 and others of a body with net flux): the one taken is the limit of the
// finite-depth Green function as omega -> 0 without its divergent -(2/h) ln(k0 h), which is WAMIT's
// (the hemisphere's A33 within 1.1 %). Potential formulation (Green's second
// identity), constant phi on flat panels, collocation at centroids (docs/theory/bem.md):
//   2 pi phi_i - sum_k D_ik phi_k = - sum_k S_ik n_j,k,
//   A_kj = -rho integral of phi_j n_k dS   (kg, kg m, kg m^2), DOF order surge..yaw about the
// reference point. The mesh is the wetted surface (normals into the fluid), below z_fs.
#pragma once

#include <optional>

#include "breach/bem/solver.h"
#include "breach/bem/symmetry.h"
#include "breach/core/dof.h"
#include "breach/core/mesh.h"

namespace breach::bem {

enum class FrequencyLimit { kInfiniteFluid, kZero, kInfinite };

// From `options`: rho_kg_m3, reference_point_m, far_ratio (panel integrals exact within this many
// panel diameters, monopole beyond), depth_m (finite depth adds the images in the rigid bottom
// z = -h and their images in turn, docs/theory/bem.md "frequency limits") and use_symmetry. The
// free surface is z = 0. `symmetry`: the planes to split the problem by (one system per symmetry
// class, each of a half or a quarter of the panels), from DetectSymmetry; detected on the mesh
// when not given.
// `thin`: zero-thickness surfaces wetted on both sides (plates, thin walls; docs/theory/bem.md
// "thin walls"), whose unknown is the jump of the potential across them, mu = phi on the normal's
// side minus phi on the other; their orientation is free. With thin panels `wetted` may be empty
// and no planes of symmetry are used.
// Throws InputError for options that fail Validate(), an empty mesh, a panel above the free
// surface or below the sea bed, a mesh not mirrored in the given planes, planes given with thin
// panels, a thin panel of zero area; NumericalError for a singular system.
core::Matrix66 AddedMassLimit(const core::Mesh& wetted, FrequencyLimit limit, const BemOptions& options,
                              std::optional<SymmetryPlanes> symmetry = std::nullopt, const core::Mesh& thin = core::Mesh{});

}  // namespace breach::bem
