// The case -> one time-domain simulation (breach simulate, breach ttc): the ship's mass and its
// starting equilibrium, the hull for the nonlinear loads, the sea, the flooding model from the
// case's compartments and openings, and the radiation and diffraction from a database file; and
// the run's files (HDF5 time series in the database's netCDF-4 layout, CSV).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "breach/bem/sweep.h"
#include "breach/core/case_file.h"
#include "breach/loading/condition.h"
#include "breach/runtime/simulation.h"

namespace breach::loading {

// What a sweep changes between runs of one case.
struct SimulationOverrides {
  std::optional<double> amplitude_m, period_s, hs_m, tp_s, duration_s, heading_deg;
  std::optional<std::uint64_t> seed;
};

struct SimulationCase {
  std::string name, condition;  // the ship's name; "intact" or "damaged"
  core::SimulationSpec spec;    // as used (defaults filled)
  core::Case case_file;
  std::unique_ptr<runtime::HullPressure> hull;
  std::unique_ptr<runtime::Sea> sea;
  std::unique_ptr<runtime::FloodingModel> flooding;
  runtime::SimulationSetup setup;  // points into the members above
  // What the user should know about the model (no database, merged compartments, clamps...).
  std::vector<std::string> notes;
  std::vector<std::string> compartment_names, opening_names;
  std::string wave_text;  // the sea in words, for reports
  double displacement_kg = 0.0;
  // The database's frequency tables per heel node (when a database is used): what a new sea needs
  // (diffraction at its components; A and B at its frequency for constant radiation).
  struct Tables {
    std::vector<double> omega_rad_s, headings_rad;
    std::vector<std::vector<core::Matrix6Xcd>> diffraction;   // [node][omega]: 6 x headings
    std::vector<std::vector<core::Matrix66>> added_mass, damping;  // [node][omega]
  };
  std::optional<Tables> tables;
};

// Builds the run from a condition loaded from a case with a [simulation] section (a case without
// one takes the section's defaults: 600 s in calm water). InputError naming the case for a
// database that does not belong to it (another hull: mesh hash; another condition), a wave
// heading the database lacks, a regular wave needed by `radiation = "constant"` and missing, a
// damaged condition of a case without a damage.
SimulationCase PrepareSimulation(const LoadingCondition& intact, const SimulationOverrides& overrides = {});

// Radiation and diffraction from a panel-method sweep of the ship at its starting equilibrium
// (one condition and heel, e.g. breach run's intact sweep) instead of a database: A(inf) (or A at
// the highest frequency when the limits were not computed, said in the notes), K(t) from B(w),
// the diffraction at the sea's components.
void UseBemSweep(SimulationCase& sim, const std::vector<double>& headings_rad, const bem::SweepResult& result, const std::string& source);

// The case's sea with a sweep's overrides (amplitude, period; hs, tp, seed; heading), and its
// description in `text`.
std::unique_ptr<runtime::Sea> MakeSea(const SimulationCase& sim, const SimulationOverrides& overrides, std::string* text = nullptr);
// sim.setup for another sea: the diffraction at its components (and, for constant radiation, A and
// B at its frequency) from the database's tables. InputError for a heading the database lacks.
runtime::SimulationSetup SetupWithSea(const SimulationCase& sim, const runtime::Sea& sea);

// The time series as an HDF5 file (netCDF-4 conventions, readable by xarray): dimension `time`
// (s) and, with flooding, `compartment` and `opening`; variables surge, sway, heave (m), roll,
// pitch, yaw (rad) of O, their ship-frame velocities, the wave elevation above O, the water per
// compartment and from the sea (m^3), per opening the outside level, its lowest point (earth z,
// m) and the flow (m^3/s); attributes: outcome, reason, ttc_s, the case text, the conventions.
// Written atomically.
void WriteSimulationH5(const std::string& path, const SimulationCase& sim, const runtime::SimulationResult& result);
// The same as CSV, one row per step (angles in degrees there, as the header says).
void WriteSimulationCsv(const std::string& path, const SimulationCase& sim, const runtime::SimulationResult& result);

}  // namespace breach::loading
