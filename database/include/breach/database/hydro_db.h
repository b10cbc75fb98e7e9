// The hydrodynamic database file (docs/database.md): conditions x heel x omega x heading in one
// HDF5 file with netCDF-4 conventions (dimension scales, a units attribute on every variable, a
// trailing `complex` = [re, im] dimension for complex arrays), readable by xarray without our code.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "breach/bem/sweep.h"
#include "breach/core/dof.h"

namespace breach::database {

// One (condition, heel): the floating position, the body's matrices and its sweep.
struct DatabaseEntry {
  std::size_t condition = 0, heel = 0;  // indices into DatabaseAxes
  double z_m = 0.0, trim_rad = 0.0;     // equilibrium: ship-frame waterplane height at the pivot, trim
  core::Matrix66 mass = core::Matrix66::Zero(), stiffness = core::Matrix66::Zero();
  std::size_t body_panels = 0, thin_panels = 0, lid_panels = 0;
  // The centre of buoyancy (m, earth-aligned, from the reference point) and the displaced volume.
  core::Vec3 centre_of_buoyancy_m = core::Vec3::Zero();
  double displaced_volume_m3 = 0.0;
  bem::SweepResult result;
  // The field points of the sweep (result.frequencies[w].field, points x headings), earth-aligned
  // at this entry's floating position, and the free-surface area each stands for (0: a point of
  // the user's; a damaged entry's flooded compartments' free surface: its panels' areas).
  std::vector<core::Vec3> field_points_m;
  std::vector<double> field_point_areas_m2;
  // The radiation impulse response K(t) at t = 0, dt, ... (DatabaseAxes::irf_dt_s; empty: none),
  // M(k, j) as the other matrices, and its state-space realisation per DOF pair (K_ij(m dt) ~
  // c A^(m-1) b, m >= 1), with the consistency figures of docs/database.md.
  std::vector<core::Matrix66> irf;
  struct StateSpacePair {
    int i = 0, j = 0;  // force DOF i, motion DOF j
    Eigen::MatrixXd a;
    Eigen::VectorXd b, c;
    double r2 = 0.0;
  };
  std::vector<StateSpacePair> state_space;
  double ogilvie_added_mass_error = 0.0, ogilvie_damping_error = 0.0, state_space_response_error = 0.0;  // complete, frequencies in DatabaseAxes::omega_rad_s order
};

struct DatabaseAxes {
  std::vector<std::string> conditions;  // "intact", "damaged", "damaged:NAME"
  std::vector<double> heel_rad, omega_rad_s, headings_rad;
  // Per omega: empty for the user's frequencies, else why refinement added it (empty vector: none
  // added).
  std::vector<std::string> omega_added_reason;
  double irf_dt_s = 0.0;  // K(t)'s step (0: no K in the file); every entry's irf of one length
  // The GZ curve of each condition (the damaged ones by lost buoyancy) at gz_heel_rad, free in
  // sinkage and trim (meshtool::ComputeGzCurve); NaN where no equilibrium was found. Empty: none
  // in the file.
  std::vector<double> gz_heel_rad;
  std::vector<std::vector<double>> gz_m;  // [condition][gz heel]
};

struct DatabaseProvenance {
  std::string program, case_path, case_text, mesh_hash;
  double rho_kg_m3 = 1025.0, g_m_s2 = 9.80665, depth_m = 0.0;  // depth: infinity for deep water
};

// Writes the database atomically (a temporary file renamed into place). Every (condition, heel)
// pair must have its entry, each sweep complete on the axes' frequencies and headings:
// InputError naming what is missing otherwise.
void WriteDatabase(const std::string& path, const DatabaseAxes& axes, const std::vector<DatabaseEntry>& entries, const DatabaseProvenance& provenance);

// What a database file holds (`breach db info`): its axes, provenance and per (condition, heel)
// the equilibrium, the problem's size and how many frequencies fail their sanity figures.
// InputError naming the file when it is not an HDF5 file or not a breach database (no schema),
// or a variable is missing or of the wrong shape.
struct DatabaseSummary {
  std::string schema, program, case_path, mesh_hash;
  double rho_kg_m3 = 0.0, g_m_s2 = 0.0, depth_m = 0.0;  // depth -1: deep water
  DatabaseAxes axes;
  std::vector<double> z_m, trim_rad, body_panels, thin_panels, lid_panels, sanity_failures;  // [condition][heel] flattened
  std::size_t omega_added = 0;  // frequencies the refinement added
  // K(t)'s consistency per [condition][heel] (empty when the file has no K): Ogilvie's A and B
  // errors and the state-space response error, each of its peak.
  std::vector<double> irf_added_mass_error, irf_damping_error, state_space_error;
};
DatabaseSummary ReadDatabaseSummary(const std::string& path);

// One (condition, heel) of a database file, dimensional, in breach's conventions: what the
// exporters (database/export.h) and the pictures take. `rao` is empty when the file has none.
struct DatabaseSlice {
  std::string file, condition, program, case_path;
  double heel_rad = 0.0, z_m = 0.0, trim_rad = 0.0;
  double rho_kg_m3 = 0.0, g_m_s2 = 0.0, depth_m = 0.0;  // depth: infinity for deep water
  std::vector<double> omega_rad_s, headings_rad;
  std::vector<core::Matrix66> added_mass, damping;     // per omega; M(k, j): force k, motion j
  core::Matrix66 added_mass_zero = core::Matrix66::Zero(), added_mass_infinite = core::Matrix66::Zero();
  core::Matrix66 mass = core::Matrix66::Zero(), stiffness = core::Matrix66::Zero();
  core::Vec3 centre_of_buoyancy_m = core::Vec3::Zero();
  double displaced_volume_m3 = 0.0;
  std::vector<core::Matrix6Xcd> excitation, froude_krylov, diffraction, rao;  // per omega: 6 x headings
  std::vector<double> irf_t_s;             // K(t)'s times, empty when the file has none
  std::vector<core::Matrix66> irf;         // K(t), M(k, j)
};
// InputError naming the file for what ReadDatabaseSummary refuses, a condition not in the file
// (listing those that are), a heel index out of range, or a variable of the wrong shape.
DatabaseSlice ReadDatabaseSlice(const std::string& path, const std::string& condition, std::size_t heel_index);

}  // namespace breach::database
