// Radiation in the time domain by Cummins' equation (docs/theory/runtime.md):
//   (M + A_inf) x'' + integral_0^t K(t - s) x'(s) ds + C x = F(t),
//   K_ij(t) = (2 / pi) integral_0^inf B_ij(w) cos(w t) dw,
// the memory by direct convolution (the reference form) or by a state-space realisation of K
// (O(1) per step).
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <utility>
#include <vector>

#include "breach/runtime/linear_motion.h"

namespace breach::runtime {

// K at the times t from B at ascending frequencies omega: B linear between them and zero beyond
// the last (the integral of each piece of (B_a + s (w - w_a)) cos(w t) taken exactly, so large t
// are as accurate as small ones), B(0) = 0 below the first. InputError for fewer than two
// frequencies, frequencies that do not ascend, or a size mismatch.
std::vector<core::Matrix66> ImpulseResponse(const std::vector<double>& omega_rad_s, const std::vector<core::Matrix66>& damping,
                                            const std::vector<double>& t_s);

// A discrete state-space realisation of the sampled K at the step dt, one per DOF pair (i, j)
// whose K is not negligible: K_ij(m dt) ~ c A^(m-1) b for m >= 1 (Kung's / the eigensystem
// realisation algorithm: SVD of the Hankel matrix of the samples, truncated at the smallest order
// whose samples meet the fit), so that the memory sum of the past is the output of a recursion.
struct StateSpaceMemory {
  struct Pair {
    int i = 0, j = 0;
    Eigen::MatrixXd a;
    Eigen::VectorXd b, c;
    double r2 = 0.0;  // 1 - sum (K - K_fit)^2 / sum K^2 over the samples
  };
  std::vector<Pair> pairs;
  // Pairs (i, j) with a K worth fitting that no order up to max_order fitted (only when the fit
  // was asked not to throw): the convolution must serve them.
  std::vector<std::pair<int, int>> unfitted;
  int max_order() const;
};
// InputError for fewer than 8 samples; NumericalError naming the pair if no order up to
// max_order meets r2_min (or, with throw_if_unfitted false, the pair listed in `unfitted`).
StateSpaceMemory FitStateSpace(const std::vector<core::Matrix66>& irf, double r2_min = 0.999, int max_order = 30, bool throw_if_unfitted = true);

// Ogilvie's relations from K sampled at t_s = 0, dt, 2 dt, ... (trapezoidal rule to the last
// sample): B(w) = int K(t) cos(w t) dt and A(w) = A_inf - (1/w) int K(t) sin(w t) dt, against the
// A and B given at omega. Errors are of each diagonal DOF's largest |A_jj| (|B_jj|) over the
// frequencies, the worst over omega and the DOFs whose B is not negligible (1e-6 of the largest).
struct OgilvieCheck {
  double added_mass_error = 0.0, damping_error = 0.0;
  int added_mass_dof = -1, damping_dof = -1;      // 0..5
  double added_mass_omega = 0.0, damping_omega = 0.0;  // where the worst is
};
OgilvieCheck CheckOgilvie(const std::vector<double>& omega_rad_s, const std::vector<core::Matrix66>& added_mass, const std::vector<core::Matrix66>& damping,
                          const core::Matrix66& added_mass_infinite, double dt_s, const std::vector<core::Matrix66>& irf);

// The state-space memory against the direct sum sum_m K(m dt) v((n - m) dt) dt for a test
// velocity (a sine at omega_rad_s growing in over a quarter of the record, on every DOF): the
// largest difference over the record and the pairs, of the largest direct response.
double StateSpaceResponseError(const StateSpaceMemory& ss, const std::vector<core::Matrix66>& irf, double dt_s, double omega_rad_s);

struct CumminsModel {
  core::Matrix66 mass = core::Matrix66::Zero();       // M + A_inf
  core::Matrix66 stiffness = core::Matrix66::Zero();  // C
  // K sampled at t = 0, dt, 2 dt, ... (beyond the last sample the memory is taken as zero).
  std::vector<core::Matrix66> irf;
  double dt_s = 0.0;
  std::array<bool, 6> active{true, true, true, true, true, true};
  std::function<Vector6(double)> force;  // F(t), N and N m; empty: no external force
  // When set (from FitStateSpace on `irf`, same dt), the memory of the past comes from it in O(1)
  // per step instead of the convolution over the whole history; K(0) is still irf[0].
  const StateSpaceMemory* state_space = nullptr;
};

// From x(0) = x0, x'(0) = v0 to t_end in steps of dt: Newmark's average-acceleration scheme
// (second order, unconditionally stable for the linear system) with the memory integral by the
// trapezoidal rule over the whole past, its newest term implicit. InputError for a mass block of
// the free DOFs that is not positive definite or dt that is not positive; NumericalError naming
// the time if the motion becomes non-finite.
MotionSeries SimulateCummins(const CumminsModel& model, const Vector6& x0, const Vector6& v0, double t_end_s);

}  // namespace breach::runtime
