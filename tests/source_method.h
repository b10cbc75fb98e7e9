// A second panel method for the tests: constant-strength *source* distribution (Hess & Smith 1964),
// deep water, collocation at panel centroids, the wave part of the Green function at the source
// panel's centroid, no lid and no symmetry -- the scheme of NEMOH, Aquaplus and HydroStar, whereas
// bem/ solves for the potential (Green's identity). Written apart from bem/'s solver: it shares only
// the verified kernels (the exact Rankine panel integral bem::SourceIntegral and the deep-water wave
// term bem::FastDeepWaveFunction), not the formulation, assembly, solve or force integration.
//
//   phi(x) = sum_j sigma_j  integral over panel j of G(x, q) dS_q,   G = 1/r + 1/r1 + W   (e^{+i omega t})
//   dphi/dn at centroid i:  -2 pi sigma_i + sum_j sigma_j  integral of dG/dn_x  =  v_n,i
// Radiation (v_n = n_k, r x n for rotations about the reference point) and diffraction
// (v_n = -dphi_I/dn, phi_I = (i g / omega) e^{k z} e^{-i k (x cos beta + y sin beta)}); then
//   A_kl = -rho Re sum_i phi_l,i n_k,i a_i,   B_kl = rho omega Im sum_i phi_l,i n_k,i a_i,
//   X_k  = i omega rho sum_i (phi_I + phi_D)_i n_k,i a_i     (per metre of wave amplitude).
// It exists to show what a source code computes on a given mesh (tests/test_bem_source.cpp).
#pragma once
#include <complex>
#include <vector>

#include <Eigen/Core>

#include "breach/core/frames.h"
#include "breach/core/mesh.h"

namespace breach::test {

struct SourceMethodResult {
  Eigen::Matrix<double, 6, 6> added_mass, damping;
  Eigen::Matrix<std::complex<double>, 6, Eigen::Dynamic> excitation;  // one column per heading
  // sum_i sigma_i a_i of the heave radiation problem: for exact sources it tends to Awp / (4 pi)
  // as omega -> 0 (the flux n_z through the body leaves through the far field).
  std::complex<double> heave_source_sum;
};

// The wetted surface (normals out of the body, all panels below z = 0), deep water.
SourceMethodResult SolveSourceMethod(const core::Mesh& wetted, double omega, double rho, double gravity, const std::vector<double>& headings_rad,
                                     const core::Vec3& reference_point);

}  // namespace breach::test
