// Shallow water on a compartment's floor in the ship-fixed, accelerating frame
// (docs/theory/sws.md): finite volumes on a Cartesian grid, the HLLC Riemann solver and the
// Weighted Average Flux (WAF) method with a TVD limiter (second order), dimensional splitting
// (X then Y, Y then X on alternate steps), the in-plane accelerations by hydrostatic
// reconstruction (exact for water at rest in a heel), Strang splitting of the Coriolis and
// opening sources, CFL-limited
// sub-steps inside each call of Advance, reflective walls, a positivity-preserving flux limit at
// wet/dry fronts, openings as volume sources. Depends on core only.
//
// Frame: x, y along the floor (a rectangle [x0, x0 + Lx] x [y0, y0 + Ly] at height z0 in the
// ship frame), z normal to it, up. The water feels the effective acceleration
//   f(r, v) = g_s - a_O - alpha x r - omega x (omega x r) - 2 omega x v,
// g_s the gravity vector in ship components, a_O the inertial acceleration of the ship-frame
// origin, omega and alpha the ship's angular velocity and acceleration (ship components), r the
// water's position (cell centre at mid-depth) and v its velocity relative to the ship. Its normal
// part G = -f_z (> 0 while the water is pressed onto the floor) sets the hydrostatic pressure
// rho G (eta - z) in the local depth; the in-plane part drives the flow:
//   h_t + (h u)_x + (h v)_y = q
//   (h u)_t + (h u^2 + G h^2 / 2)_x + (h u v)_y = h f_x
//   (h v)_t + (h u v)_x + (h v^2 + G h^2 / 2)_y = h f_y
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "breach/core/huge_pages.h"
#include "breach/core/mesh.h"

namespace breach::runtime {

// The TVD limiter of the WAF fluxes. kNone: first-order upwind (the HLLC Godunov scheme);
// kNoLimiter: WAF unlimited (second order, oscillates at shocks).
enum class WafLimiter { kNone, kMinbee, kVanLeer, kSuperbee, kNoLimiter };

struct SwsGrid {
  double x0_m = 0.0, y0_m = 0.0, z0_m = 0.0;  // the floor's corner in the ship frame
  double length_x_m = 1.0, length_y_m = 1.0;
  // Cells along x and y: 1 (a channel, no flow across it) or at least 4.
  int nx = 1, ny = 1;
  double dx() const { return length_x_m / nx; }
  double dy() const { return length_y_m / ny; }
};

struct SwsOptions {
  double courant = 0.9;          // of each directional sweep, (0, 1]
  WafLimiter limiter = WafLimiter::kVanLeer;
  double dry_depth_m = 1e-8;     // below this a cell has no velocity
  double thin_depth_m = 1e-5;    // films thinner than this have their velocity desingularised
  double rho_kg_m3 = 1025.0;
};

// The ship's motion as the water in the compartment feels it (ship-frame components).
struct FrameMotion {
  core::Vec3 gravity_m_s2{0.0, 0.0, -9.80665};
  core::Vec3 acceleration_m_s2 = core::Vec3::Zero();
  core::Vec3 angular_velocity_rad_s = core::Vec3::Zero();
  core::Vec3 angular_acceleration_rad_s2 = core::Vec3::Zero();
};

// Water entering (rate > 0) or leaving (< 0) through an opening onto the cells whose centres lie
// in the rectangle [x_lo, x_hi] x [y_lo, y_hi] (ship frame), spread evenly over them; leaving
// water is limited to what those cells hold. The entering water carries the in-plane velocity
// (u, v) relative to the ship.
struct SwsInflow {
  double x_lo_m = 0.0, x_hi_m = 0.0, y_lo_m = 0.0, y_hi_m = 0.0;
  double rate_m3_s = 0.0;
  double u_m_s = 0.0, v_m_s = 0.0;
};

// The floodwater's pressure loads on the ship (floor and walls), ship frame, about the origin.
struct SwsLoads {
  core::Vec3 force_n = core::Vec3::Zero();
  core::Vec3 moment_nm = core::Vec3::Zero();
};

class ShallowWater {
 public:
  // InputError for a grid with 2 or 3 cells along a side, non-positive lengths, a Courant number
  // outside (0, 1] or a non-positive density.
  ShallowWater(SwsGrid grid, SwsOptions options = {});

  // Sets every cell from depth(x, y) (m, >= 0) and velocity u(x, y), v(x, y) at its centre;
  // InputError naming the cell for a negative or non-finite value.
  void SetState(const std::function<double(double, double)>& depth,
                const std::function<double(double, double)>& u = {},
                const std::function<double(double, double)>& v = {});

  // Advances by dt in CFL-limited sub-steps with the frame motion held over the interval and the
  // openings' rates applied throughout. NumericalError, with the time and the cell, if the state
  // becomes non-finite or loses positivity (then the state is that of the last good sub-step).
  void Advance(double dt_s, const FrameMotion& motion, std::span<const SwsInflow> inflow = {});

  double time_s() const { return time_s_; }
  std::uint64_t substeps() const { return substeps_; }
  const SwsGrid& grid() const { return grid_; }
  // Cell (i, j), 0 <= i < nx, 0 <= j < ny: depth (m) and velocity (m/s) relative to the ship.
  double depth(int i, int j) const { return h_[Index(i, j)]; }
  double u(int i, int j) const;
  double v(int i, int j) const;
  double x(int i) const { return grid_.x0_m + (i + 0.5) * grid_.dx(); }
  double y(int j) const { return grid_.y0_m + (j + 0.5) * grid_.dy(); }
  // Water volume in the cells (m^3), and the net volume that entered through openings since
  // SetState: equal to round-off (mass conservation).
  double Volume() const;
  double inflow_volume_m3() const { return inflow_volume_; }
  // The largest stable sub-step of the present state.
  double StableStep() const;
  SwsLoads Loads(const FrameMotion& motion) const;

 private:
  std::size_t Index(int i, int j) const {
    return static_cast<std::size_t>(j + 2) * static_cast<std::size_t>(stride_) + static_cast<std::size_t>(i + 2);
  }
  core::Vec3 Effective(const FrameMotion& m, double x, double y, double h, double u, double v) const;
  // G and the in-plane acceleration of every cell for the present state, the state saved for a
  // repeat of the sub-step, and the largest stable sub-step (StableStep), in one pass.
  double Prepare(const FrameMotion& motion);
  // The fastest waves along x and y of row j (vf: the row's velocity factors), and the sub-step
  // they allow.
  void RowSpeeds(int j, const double* vf, double& sx, double& sy) const;
  double StepFromSpeeds(double sx, double sy) const;
  // Depth and discharges of every cell (with the ghost layers).
  struct Fields {
    double *h, *hu, *hv;
  };
  // One directional sweep of `in` into `out` (distinct), filling the ghost cells of `in` it
  // reads; returns the largest wave Courant number.
  double Sweep(bool along_x, double dt, const Fields& in, const Fields& out);
  void Sources(double dt, const FrameMotion& motion, std::span<const SwsInflow> inflow);
  void Check() const;
  // Whether the grid is large enough for its loops to share out among threads (below, the
  // threads' start-up costs more than the loop).
  bool Parallel() const { return grid_.nx * grid_.ny >= 2048; }

  SwsGrid grid_;
  SwsOptions options_;
  int stride_ = 0, rows_ = 0;
  // With two ghost layers: depth, discharges, G and the in-plane effective acceleration per cell.
  core::HugePageVector<double> h_, hu_, hv_, g_, fx_, fy_;
  core::HugePageVector<double> saved_h_, saved_hu_, saved_hv_;  // the state before the sub-step in progress
  core::HugePageVector<double> tmp_h_, tmp_hu_, tmp_hv_;        // the state between the two sweeps
  double time_s_ = 0.0, inflow_volume_ = 0.0;
  std::uint64_t substeps_ = 0;
};

}  // namespace breach::runtime
