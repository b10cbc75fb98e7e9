// Sloshing in a rectangular tank by the multimodal method (docs/theory/multimodal.md): the water
// of a tank (or flooded compartment) deep enough for standing waves, in the ship-fixed frame, in
// the tank's transverse plane, forced by the ship's sway, heave and roll.
//
// System: the general modal system of Faltinsen, Rognebakke, Lukovsky & Timokha (J. Fluid Mech.
// 407, 2000, sections 2-3) from the Bateman-Luke variational principle, truncated at N natural
// modes and kept whole (no asymptotic ordering of the modal amplitudes): the free surface
// zeta = sum_i beta_i(t) cos(k_i xi), k_i = i pi / B, xi = y - y_min across the tank; the velocity
// potential v_O . r + p Psi + sum_n R_n(t) cos(k_n xi) cosh(k_n (z + h)) / cosh(k_n h), Psi the
// Stokes-Joukowski potential of roll. Every integral over the instantaneous water (the modal
// matrices J, A and the projections of the free-surface conditions) is evaluated by Gauss
// quadrature on the instantaneous free surface, so the system holds every order in beta that N
// modes can represent (third-order standing waves, Tadjbakhsh & Keller's frequency shift, are
// checked in tests/test_multimodal.cpp). kLinear keeps the same modes and linearises about the
// water at rest: linear sloshing, mode by mode, its loads the analytic ones.
//
// Along the ship (x) the water moves with the tank: no longitudinal sloshing (a 2-D model in the
// transverse plane, as Kong 2009 uses it for roll). Depends on core only.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "breach/core/mesh.h"
#include "breach/runtime/shallow_water.h"

namespace breach::runtime {

enum class SloshingModel { kNonlinear, kLinear };

// The filling from which the multimodal method takes over from the shallow-water solver when the
// choice is automatic: depth / breadth >= 0.24, the lower bound of the finite-depth regime in
// Faltinsen & Timokha (Sloshing, 2009, ch. 8), where standing waves of one dominant mode describe
// resonant sloshing; below it (intermediate depth and shallow water) many modes resonate together
// and bores and hydraulic jumps form, which the shallow-water solver captures.
constexpr double kMultimodalMinDepthRatio = 0.24;

// The tank: its floor [x_min, x_min + length_x] x [y_min, y_min + breadth] at height z_floor
// (ship frame), water depth at rest.
struct ModalTank {
  double x_min_m = 0.0, y_min_m = 0.0, z_floor_m = 0.0;
  double length_x_m = 1.0, breadth_m = 1.0;
  double depth_m = 0.5;
};

struct ModalOptions {
  SloshingModel model = SloshingModel::kNonlinear;
  int modes = 8;              // N natural modes, 1 to 32
  int quadrature_points = 0;  // Gauss points across the tank (0: 4 N + 24)
  double damping_ratio = 0.0; // each mode's linear damping, a fraction of critical, [0, 1)
  double rho_kg_m3 = 1025.0;
  // Sub-steps of Advance: RK4 with sigma_N dt <= this (sigma_N the highest mode's frequency).
  double max_phase_per_step = 0.25;
};

class Multimodal {
 public:
  // InputError for non-positive sizes or depth, modes outside 1-32, a damping ratio outside
  // [0, 1), a non-positive density.
  Multimodal(ModalTank tank, ModalOptions options = {});

  // The modal amplitudes beta_i (m, i = 1..N) and the potential's R_n (m^2/s); missing entries
  // are zero. InputError for more than N values, non-finite ones, or a free surface that would
  // reach the floor.
  void SetState(std::span<const double> beta, std::span<const double> potential = {});

  // A new depth at rest (water come in or gone out), the modal amplitudes kept. InputError for a
  // depth <= 0 or one the present waves would reach the floor of.
  void SetDepth(double depth_m);

  // Advances by dt in RK4 sub-steps with the frame motion held over the interval. NumericalError
  // naming the time if the free surface reaches the floor (the tank dries: the shallow-water
  // solver's regime), the modal system becomes singular (waves beyond what N modes can carry)
  // or the state becomes non-finite; the state is then that of the last good sub-step.
  void Advance(double dt_s, const FrameMotion& motion);

  // The water's pressure on the floor and the walls (ship frame, about the ship-frame origin):
  // the modal pressure (Bernoulli in the tank frame, the free surface at zero pressure on
  // average) integrated over the wetted floor and side walls, times the tank's length; along x
  // the weight and inertia of water that moves with the tank.
  SwsLoads Loads(const FrameMotion& motion) const;

  double time_s() const { return time_s_; }
  std::uint64_t substeps() const { return substeps_; }
  int modes() const { return n_; }
  const ModalTank& tank() const { return tank_; }
  const ModalOptions& options() const { return options_; }
  std::span<const double> beta() const { return {state_.data(), static_cast<std::size_t>(n_)}; }
  std::span<const double> potential() const { return {state_.data() + n_, static_cast<std::size_t>(n_)}; }
  // The free surface's height above the level at rest at the ship-frame y inside the tank.
  double Elevation(double y_m) const;
  // Water volume (m^3): the modes keep it exactly.
  double Volume() const { return tank_.length_x_m * tank_.breadth_m * tank_.depth_m; }
  // Kinetic plus potential energy of the water relative to the tank at rest in gravity g (J),
  // conserved by the undamped system in a tank at rest.
  double Energy(double g_m_s2) const;
  // The linear natural frequency of mode n (1-based) in gravity g: g k tanh(k h), k = n pi / B.
  double NaturalFrequency(int n, double g_m_s2) const;

 private:
  struct Plane;  // the frame motion in the tank's plane
  Plane PlaneOf(const FrameMotion& m) const;
  void Prepare();  // the depth-dependent tables
  // d(state)/dt; also the surface pressure's mean term for Loads when asked.
  void Rhs(const std::vector<double>& y, const Plane& p, std::vector<double>& dy) const;
  void Check(const std::vector<double>& y) const;
  // Psi and its gradient at tank coordinates (X across from the centre, Z above the rest level).
  // terms: at most this many of its series (the loads' wall and floor points, where it converges
  // slowly and enters only through the roll terms: 128 leave errors below 1e-5 of B^2).
  void Psi(double xi, double z, double* psi, double* psi_x, double* psi_z, std::size_t terms = static_cast<std::size_t>(-1)) const;

  ModalTank tank_;
  ModalOptions options_;
  int n_ = 0, nq_ = 0;
  std::vector<double> k_;             // k_n, n = 1..N (index n - 1)
  std::vector<double> xq_, wq_;       // Gauss points (xi) and weights across the tank
  std::vector<double> cos_, sin_;     // cos(k_n xi_q), sin(k_n xi_q), [q * N + n - 1]
  std::vector<double> psi_a_, psi_k_; // Psi's series: coefficients and wave numbers (odd m)
  // The linear model's projections on mode n: of Psi_z - X and of X and Psi on z = 0.
  std::vector<double> lin_b_, lin_x_, lin_psi_;
  std::vector<double> state_;         // beta (N), R (N)
  double time_s_ = 0.0;
  std::uint64_t substeps_ = 0;
};

}  // namespace breach::runtime
