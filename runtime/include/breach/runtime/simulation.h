// The damaged ship in six degrees of freedom in waves (docs/theory/runtime.md "Six degrees of
// freedom"): the rigid body's Newton-Euler equations in the ship-fixed frame about the reference
// point O, the Euler angles' kinematics, the nonlinear Froude-Krylov and hydrostatic loads on the
// instantaneous wetted hull, Cummins' radiation (A_inf and the memory, interpolated at the current
// heel), the database's diffraction, viscous roll damping, and the floodwater as rigid lumps
// whose mass, centre and inertia change with the flooding, the inflow's momentum included.
//
// State: the earth position of O and the Euler angles (heel, trim, yaw; R = Rz Ry Rx as
// docs/conventions.md), the ship-frame velocity of O and the angular velocity, the water in each
// compartment and the water that came in from the sea.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "breach/core/dof.h"
#include "breach/core/frames.h"
#include "breach/runtime/flooding.h"
#include "breach/runtime/hull_loads.h"
#include "breach/runtime/linear_motion.h"
#include "breach/runtime/roll.h"
#include "breach/runtime/multimodal.h"
#include "breach/runtime/shallow_water.h"
#include "breach/runtime/waves.h"

namespace breach::runtime {

using Vector6cd = Eigen::Matrix<std::complex<double>, 6, 1>;

// Radiation and diffraction from a hydrodynamic database, at its heel nodes (one node: constant).
// Every matrix is in the heeled earth-aligned frame of the database (axes of Ry(trim) Rx(heel)
// with the ship's yaw taken out) about O, M(k, j) force k, motion j.
struct HydroInput {
  std::vector<double> heel_rad;                      // ascending; one node: the same at any heel
  std::vector<core::Matrix66> added_mass_infinite;   // per node
  // Per node: K(t) at t = 0, dt, 2 dt, ... (irf_dt_s); empty: no memory.
  std::vector<std::vector<core::Matrix66>> irf;
  double irf_dt_s = 0.0;
  // The memory by a state-space realisation per node (O(1) per step, database/FitStateSpace) or,
  // false, by the direct convolution over the whole past (the reference).
  bool state_space = true;
  // Per node, per wave component of the sea: the diffraction force per metre of amplitude at the
  // component's frequency and heading (e^{+i omega t}, phase relative to the crest at O). Empty:
  // no diffraction.
  std::vector<std::vector<Vector6cd>> diffraction;
  // Instead of Cummins' equation, for a regular wave: constant A(omega) and B(omega) per node (A
  // in added_mass_infinite, B here), the memory off. Empty: Cummins.
  std::vector<core::Matrix66> constant_damping;
};

// Which solver moves a tank's water: the shallow-water solver (shallow_water.h, any filling, bores
// and dry patches), the multimodal method (multimodal.h, standing waves across the tank, h/B >=
// kMultimodalMinDepthRatio), or its linear limit.
enum class TankModel { kShallowWater, kMultimodal, kLinearSloshing };

// Water that moves on a compartment's floor (a partly filled tank, water on a deck) by one of the
// floodwater solvers, coupled to the ship (docs/theory/runtime.md "Floodwater by the shallow-water
// solver"): at each step the solver is advanced over the step in the ship's motion at its start
// (gravity in ship components, the acceleration of the ship-frame origin, the angular velocity
// and acceleration from the last step's change), and its floor and wall pressures load the ship
// over the next step. Its water is not part of `mass_kg`: the pressures carry its weight and
// inertia.
struct SwsTank {
  std::string name;
  SwsGrid grid;          // the floor (and the shallow-water solver's cells)
  SwsOptions options;
  double depth_m = 0.0;  // initial depth, at rest on the floor
  TankModel model = TankModel::kShallowWater;
  ModalOptions modal;    // the multimodal solver's (its model and density follow `model`, `options`)
};

// A flooded compartment whose water a floodwater solver moves instead of the rigid lump
// (docs/theory/runtime.md "Floodwater of flooded compartments"): the compartment's floor is the
// rectangle of `grid`; its water (permeability mu: the solver holds V / mu at density mu rho)
// comes in and goes out through the flooding model's openings (their flows from the level that
// holds the water), each feeding the cells behind it with the jet's velocity (shallow-water
// solver) or the depth (multimodal); its pressures load the ship. With `automatic` the solver
// follows the filling: the shallow-water solver below depth / breadth = kMultimodalMinDepthRatio,
// the multimodal method above it once the surface is calm (0.005 hysteresis, the free surface's
// transverse profile carried across), back when the modes cannot carry the waves; the result
// lists each switch.
struct FloodwaterSolver {
  std::size_t compartment = 0;  // index in the flooding model
  TankModel model = TankModel::kShallowWater;
  bool automatic = false;
  SwsGrid grid;
  SwsOptions options;
  ModalOptions modal;
};

struct SimulationSetup {
  // The ship: mass, centre of gravity and radii of gyration about it (ship frame), O.
  double mass_kg = 0.0;
  core::Vec3 cog_ship_m = core::Vec3::Zero(), radii_of_gyration_m = core::Vec3::Zero(), reference_ship_m = core::Vec3::Zero();
  const HullPressure* hull = nullptr;
  const Sea* sea = nullptr;
  std::optional<HydroInput> hydro;
  // Viscous roll damping B1 p + B2 p |p| (N m s/rad, N m s^2/rad^2), in the roll equation.
  double roll_b1_nms = 0.0, roll_b2_nms2 = 0.0;
  // Flooding (null: none) and the water in each compartment at t = 0, m^3.
  const FloodingModel* flooding = nullptr;
  std::vector<double> water0_m3;
  std::vector<SwsTank> tanks;
  std::vector<FloodwaterSolver> floodwater;  // compartments of `flooding` moved by a solver
  // Initial position: O's earth coordinates and the Euler angles (rad), ship-frame velocities.
  Vector6 position0 = Vector6::Zero(), velocity0 = Vector6::Zero();
  std::array<bool, 6> active{true, true, true, true, true, true};
  double dt_s = 0.1, t_end_s = 600.0;
  Integrator integrator = Integrator::kRk4;  // kDopri5: adaptive within each step of dt
  double tolerance = 1e-8;                   // for kDopri5
  // Capsize (after IMO MSC.141(76)): |roll| beyond capsize_roll_rad, or the mean heel over the
  // last mean_heel_window_s beyond mean_heel_rad. stop_at_capsize ends the run there.
  double capsize_roll_rad = 30.0 * 3.14159265358979323846 / 180.0;
  double mean_heel_rad = 20.0 * 3.14159265358979323846 / 180.0;
  double mean_heel_window_s = 180.0;
  bool stop_at_capsize = true;
  // Called after each step with t and the fraction done (progress lines).
  std::function<void(double, double)> on_step;
  // InputError naming the field.
  void Validate() const;
};

struct SimulationSeries {
  std::vector<double> t_s;
  std::vector<Vector6> position;   // O's earth x, y, z (m) and heel, trim, yaw (rad)
  std::vector<Vector6> velocity;   // ship-frame u, v, w (m/s), p, q, r (rad/s)
  std::vector<std::vector<double>> water_m3;  // per step, per compartment
  std::vector<double> from_sea_m3;            // water that came in from the sea
  std::vector<double> wave_at_o_m;            // incident elevation above O
  // Per step, per opening: the outside level at its centroid and its lowest point's height, earth z.
  std::vector<std::vector<double>> opening_outside_m, opening_bottom_m;
  std::vector<std::vector<double>> opening_flow_m3_s;
  std::vector<std::vector<double>> tank_volume_m3;  // per step, per tank (conserved)
  std::vector<std::vector<double>> floodwater_volume_m3;  // per step, per floodwater solver: its water (m^3, permeability applied)
  std::vector<std::vector<double>> air_gauge_pa;    // per step, per compartment: its air's gauge pressure (0: not trapped)
};

struct SimulationResult {
  SimulationSeries series;
  std::string outcome;    // "survived", "capsized" or "unstable"
  std::string reason;     // which criterion, or the diagnosis of an unstable run
  double ttc_s = -1.0;    // time of capsize (criterion met), -1 when it survived
  // Per opening: the time its lowest point first went under the outside level (-1: never).
  std::vector<double> opening_immersed_s;
  // The floodwater solvers' switches ("t = ... s: room: shallow-water solver -> multimodal ...").
  std::vector<std::string> floodwater_events;
  // Wall-clock per load over the run, s.
  double time_pressure_s = 0.0, time_radiation_s = 0.0, time_flooding_s = 0.0, time_total_s = 0.0;
  double time_setup_s = 0.0;  // of time_total_s: the state-space fits of K(t) and the step check
  std::size_t steps = 0, rhs_evaluations = 0;
  double worst_conservation = 0.0;  // |sum of the compartments' water - inflow from the sea| / the capacity
  // The highest natural frequency estimated at the start (heave, roll, pitch from the loads'
  // finite-difference stiffness and the mass), rad/s; dt was checked against it.
  double omega_max_rad_s = 0.0;
};

// InputError for a setup that Validate refuses or a step too large for RK4 at the highest natural
// frequency (omega dt > 2, naming the DOF and the largest step). A state that becomes non-finite
// or a ship that leaves the water ends the run as "unstable", the series kept to the last good
// step. A conservation error beyond 1e-9 of the capacity stops it likewise.
SimulationResult Simulate(const SimulationSetup& setup);

// The earth_from_ship transform of a position (O's earth coordinates, Euler angles).
core::RigidTransform PoseOf(const Vector6& position, const core::Vec3& reference_ship_m);

}  // namespace breach::runtime
