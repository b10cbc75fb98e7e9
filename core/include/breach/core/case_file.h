// The TOML case file: one ship and its analyses. docs/case-file.md documents every key.
//
// LoadCase() reads and validates a case file. Any syntax error, unknown key, wrong type or value
// out of range throws InputError naming the file, line, column and key path. Relative paths are
// resolved against the case file's folder.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "breach/core/frames.h"

namespace breach::core {

struct ShipSpec {
  std::string name;
  std::string mesh_path;                 // absolute, or as given when already absolute
  double mesh_scale = 1.0;               // multiplies mesh coordinates on import
  std::optional<double> mass_kg;         // exactly one of mass_kg and displacement_m3 is set
  std::optional<double> displacement_m3;
  Vec3 cog_m = Vec3::Zero();             // centre of gravity, ship frame
  Vec3 radii_of_gyration_m = Vec3::Zero();  // kxx, kyy, kzz about the centre of gravity
  Vec3 reference_point_m = Vec3::Zero();    // origin of motions and moments
  std::optional<double> draft_m;         // design draft (waterplane z in the ship frame)
  double heel_deg = 0.0;                 // initial attitude
  double trim_deg = 0.0;
  double shell_thickness_m = 0.02;       // plating kept between a compartment and the sea (HRM)
  std::string type = "passenger";        // "passenger" or "cargo": SOLAS II-1 Reg. 7-2's heel limits
  bool open_deck = false;                // the mesh is open along its deck edge (kept dry)
  std::vector<Vec3> downflooding_points_m;  // openings whose immersion ends the GZ curve's useful range
  double length_m = 0.0;                 // particulars for reports (0 = unknown)
  double beam_m = 0.0;
  double depth_m = 0.0;
};

struct EnvironmentSpec {
  double rho_kg_m3 = 1025.0;
  double g_m_s2 = 9.80665;
  std::optional<double> water_depth_m;  // nullopt = infinite depth
};

struct BoxSpec {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0, z_min = 0, z_max = 0;
};

struct CompartmentSpec {
  std::string name;
  std::string mesh_path;        // either a closed mesh ...
  std::optional<BoxSpec> box;   // ... or a box clipped to the hull
  double permeability = 0.95;
  std::vector<std::string> connected_to;
  // The time domain: the air above the floodwater compressed while no opening lets it out
  // ("none", "isothermal" or "adiabatic"), through a vent of this area (m^2; 0: none).
  std::string air = "none";
  double vent_area_m2 = 0.0;
  // The time domain: its floodwater as the rigid lump ("lump") or moved by a solver ("sws",
  // "multimodal", "linear", or "auto" by the filling), on its floor of `cells` (sws) or `modes`.
  std::string floodwater = "lump";
  std::vector<int> cells;     // [nx, ny]; empty: about 0.5 m cells
  int modes = 8;
  double damping_ratio = 0.0;
  int line = 0;  // where the entry starts in the case file
};

// [[tank]] (docs/case-file.md): water moving on a rectangular floor, by the shallow-water solver
// in the time domain (an anti-roll tank, water on a deck).
struct TankSpec {
  std::string name;
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0, floor_z = 0.0;  // ship frame, m
  double depth_m = 0.0;  // water at rest
  int cells_x = 1, cells_y = 1;
  // "auto" (by the filling depth / breadth), "sws", "multimodal" or "linear".
  std::string model = "auto";
  int modes = 8;              // multimodal and linear: the natural modes kept
  double damping_ratio = 0.0; // multimodal and linear: each mode's, a fraction of critical
  int line = 0;
};

struct OpeningSpec {
  std::string name;
  std::string kind = "shell";             // "shell", "internal" or "deck"
  std::vector<Vec3> polygon_m;            // polygon in ship coordinates, or
  std::optional<double> solas_position_x_m;  // SOLAS standard damage centred at this x
  std::string side = "starboard";         // for the SOLAS damage: "port" or "starboard"
  double discharge_coefficient = 0.6;
  std::vector<std::string> connects;      // compartments joined by the opening
  int line = 0;  // where the entry starts in the case file
};

struct BemSpec {
  std::vector<double> omega_rad_s;
  std::vector<double> headings_deg;
  std::string lid = "auto";  // "auto" or "none"
  // The damaged condition's remeshing (breach bem --condition damaged, breach run): the panel
  // size (0: from the hull mesh) and the finer one over the flooded compartments (0: the same).
  double damaged_panel_size_m = 0.0;
  double damaged_fine_panel_size_m = 0.0;
  // The linear solver ("auto", "dense" or "hmatrix") and the H-matrix's tolerance (bem/solver.h).
  std::string solver = "auto";
  double compression_tolerance = 1e-6;  // bem::kDefaultCompressionTolerance
};

// [database] (docs/case-file.md): the hydrodynamic database's axes.
struct DatabaseSpec {
  std::vector<double> heel_deg{0.0};    // heel angles, deg (starboard down positive)
  std::vector<double> omega_rad_s;      // empty: the [bem] list
  std::vector<double> headings_deg;     // empty: the [bem] list, else 0
  // "intact", "damaged" (the case's damage), "damaged:NAME" (through the shell opening NAME alone).
  std::vector<std::string> conditions;  // empty: intact, and damaged when the case has a damage
  double panel_size_m = 0.0;            // damaged conditions' remeshing (0: [bem] damaged_panel_size_m)
  double fine_panel_size_m = 0.0;       // over the flooded compartments (0: [bem] damaged_fine_panel_size_m)
  // Frequencies added where a diagonal damping or a roll RAO is peaked (database/refine.h).
  bool refine = true;
  double refine_tolerance = 0.02;       // of the peak
  std::size_t refine_max_added = 48;
  // The radiation impulse response K(t) and its state-space realisation: to this time, at this step
  // (0: pi / (4 omega_max), at most 0.25 s).
  double irf_duration_s = 60.0;
  double irf_step_s = 0.0;
  // Points (m, earth-aligned at each entry's floating position, waterplane z = 0) where every
  // entry records the pressure and, on z = 0, the wave elevation; damaged entries add the flooded
  // compartments' free surface of their own.
  std::vector<Vec3> field_points_m;
  int line = 0;
};

// [simulation] (docs/case-file.md): one time-domain simulation of the case (breach simulate,
// breach ttc).
struct SimulationSpec {
  double duration_s = 600.0;
  double time_step_s = 0.0;              // 0: the database's K(t) step, else 0.05 s
  std::string integrator = "rk4";        // "rk4" or "dopri5"
  double tolerance = 1e-8;               // dopri5's
  std::vector<std::string> dofs;         // empty: all six
  std::string condition;                 // "intact" or "damaged"; empty: damaged when the case has a damage
  std::string start = "intact";          // "intact": the damage opens at t = 0; "flooded": at the damaged equilibrium
  double initial_heel_deg = 0.0, initial_heave_m = 0.0;  // offsets from the starting equilibrium
  // Waves: "regular", "irregular" or "calm"; empty: regular when wave_amplitude_m > 0, else calm.
  std::string wave;
  double wave_period_s = 10.0, wave_amplitude_m = 0.0, wave_heading_deg = 90.0;
  std::string spectrum = "jonswap";      // "jonswap" or "pierson-moskowitz"
  double hs_m = 0.0, tp_s = 0.0, gamma = 3.3;
  std::uint64_t seed = 1;
  std::size_t wave_components = 0;       // 0: from the duration
  // Hydrodynamics: a database file (relative to the case) and its condition; radiation "memory"
  // (Cummins) or "constant" (A and B at the regular wave's frequency); none without a database.
  std::string database, database_condition = "intact", radiation = "memory";
  // A BEMIO or WAMIT database: the ship-frame point its coefficients and phases refer to (none: the
  // reference point).
  std::optional<Vec3> database_origin_m;
  double roll_b1_nms = 0.0, roll_b2_nms2 = 0.0;
  double capsize_roll_deg = 30.0, capsize_mean_heel_deg = 20.0, capsize_mean_heel_window_s = 180.0;
  std::string pressure_mesh;             // a coarser hull for the nonlinear loads (empty: the ship's mesh)
  int pressure_subdivision = 0;
  // breach run's TTC map: a sweep over the wave's amplitude and period (regular waves) or Hs and
  // Tp (irregular) around the case's sea; empty lists: the case's value times 0.5, 1, 1.5, 2 and
  // times 0.8, 1, 1.2. Seeds per cell (irregular; 0: 3). Off with ttc_map = false.
  bool ttc_map = true;
  std::vector<double> ttc_map_amplitudes_m, ttc_map_periods_s, ttc_map_hs_m, ttc_map_tp_s;
  std::size_t ttc_map_seeds = 0;
  int line = 0;
};

struct Case {
  std::string path;       // the case file itself
  std::string directory;  // its folder (relative paths resolve here)
  ShipSpec ship;
  EnvironmentSpec environment;
  std::vector<CompartmentSpec> compartments;
  std::vector<OpeningSpec> openings;
  std::vector<TankSpec> tanks;
  std::optional<BemSpec> bem;
  std::optional<DatabaseSpec> database;
  std::optional<SimulationSpec> simulation;
};

Case LoadCase(const std::string& path);
// Same, from text already in memory; `path` names it in messages and anchors relative paths.
Case ParseCase(const std::string& text, const std::string& path);

}  // namespace breach::core
