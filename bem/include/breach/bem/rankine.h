// Rankine part of the panel method: exact integrals of 1/r and of its gradient over one flat
// polygonal panel (Hess & Smith 1964; Newman 1986, J. Eng. Math. 20), with a monopole far field.
#pragma once

#include <array>

#include "breach/core/frames.h"

namespace breach::bem {

// A flat polygon (3 or 4 corners, counter-clockwise about `normal`), with its geometry cached.
struct FlatPanel {
  std::array<core::Vec3, 4> corner{};
  int n = 0;
  core::Vec3 centroid = core::Vec3::Zero();
  core::Vec3 normal = core::Vec3::Zero();  // unit
  double area = 0.0;
  double diameter = 0.0;
};

FlatPanel MakePanel(const core::Vec3* corners, int n);

// Source potential and its gradient at x for unit source density on the panel:
//   s = integral over the panel of 1/|x - q| dS_q,   grad = the gradient of s with respect to x.
// Exact for every x (on the panel's plane the normal component is the principal value 0 and the
// caller adds the -2 pi jump). Beyond far_ratio panel diameters from the centroid the monopole
// A / r is used instead (relative error below about (d/r)^2 / 10 = 6e-4 at the default 4).
// omega = integral over the panel of d/dn_q (1/|x - q|) dS_q, the solid angle the panel subtends
// at x (> 0 on the normal's side, 0 on the panel's plane: the caller adds the 2 pi jump): the
// influence of a unit dipole density (potential formulation).
struct SourceInfluence {
  double s = 0.0;
  core::Vec3 grad = core::Vec3::Zero();
  double omega = 0.0;
};
SourceInfluence SourceIntegral(const FlatPanel& p, const core::Vec3& x, double far_ratio = 4.0);

// The gradient with respect to x of the dipole integral omega above: the velocity a panel of unit
// dipole density induces at x, equal to that of a vortex ring along its edges (Biot-Savart, exact
// for straight edges):
//   grad omega = - sum over edges a -> b of (u_a x u_b)(|u_a| + |u_b|) / (|u_a| |u_b| (|u_a| |u_b| + u_a . u_b)),
// u = x - corner. Finite on the panel itself (there its normal component is the finite part of the
// hypersingular integral, the thin-wall equation's self term) and undefined on an edge (zero is
// returned there). Beyond far_ratio diameters the point dipole area (n / r^3 - 3 (n . r) r / r^5).
core::Vec3 DipoleGradient(const FlatPanel& p, const core::Vec3& x, double far_ratio = 4.0);

}  // namespace breach::bem
