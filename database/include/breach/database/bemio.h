// Reading a BEMIO HDF5 file (WEC-Sim's and HydroChrono's hydrodynamic data; layout in
// ../shared/reference/formats/README.md and docs/formats.md): one body, one condition, no heel
// axis. The values are stored normalised (A / rho, B / (rho w), C / (rho g), K / rho); they come
// back dimensional, in breach's DOF order and units.
#pragma once

#include <string>
#include <vector>

#include "breach/core/dof.h"

namespace breach::database {

struct BemioBody {
  std::string file, code;                       // the producing code (bem_data/code)
  double rho_kg_m3 = 0.0, g_m_s2 = 0.0;
  std::vector<double> omega_rad_s;              // ascending
  std::vector<core::Matrix66> added_mass, damping;  // per frequency: kg..., kg/s...
  core::Matrix66 added_mass_infinite = core::Matrix66::Zero();
  core::Matrix66 stiffness = core::Matrix66::Zero();  // N/m, N, N m by DOF pair
  // BEMIO's own radiation impulse response (dimensional, K(t) in kg/s^2...), empty when absent.
  std::vector<double> irf_t_s;
  std::vector<core::Matrix66> irf;
  // The wave headings (simulation_parameters/wave_dir; absent: one heading taken as 0 deg, and
  // headings_given false) and per frequency the excitation per metre of wave amplitude, 6 x
  // headings (e^{+i omega t}, N/m and N m/m): the total, and its scattering (diffraction) part
  // when the file has excitation/scattering (empty otherwise).
  std::vector<double> headings_rad;
  bool headings_given = false;
  std::vector<core::Matrix6Xcd> excitation, scattering;
};

// Whether the file has BEMIO's layout (body1/hydro_coeffs/added_mass/all). InputError for a file
// that is not HDF5.
bool IsBemioFile(const std::string& path);

// InputError naming the file and the dataset for a missing dataset, a body other than one with
// six DOFs, a shape that does not match the frequency list, or frequencies that do not ascend.
BemioBody ReadBemio(const std::string& path);

}  // namespace breach::database
