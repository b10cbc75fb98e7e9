// One (condition, heel) of the database in the formats users already have (`breach db export`):
// WEC-Sim's BEMIO HDF5, WAMIT's numeric outputs (as OpenFAST HydroDyn reads them) and CSV. The
// normalisations and layouts are those of ../shared/reference/formats/README.md, written out in
// docs/database.md. breach's time convention is WAMIT's, e^{+i omega t}: no conjugation.
#pragma once

#include <string>
#include <vector>

#include "breach/core/dof.h"
#include "breach/database/hydro_db.h"

namespace breach::database {

// What the BEMIO file says of the body beyond the coefficients: its name, the centre of gravity
// (from the mass matrix) and of buoyancy, m relative to the coefficients' reference point,
// earth-aligned, and the displaced volume (m^3).
struct BemioProperties {
  std::string name = "body";
  core::Vec3 cg = core::Vec3::Zero(), cb = core::Vec3::Zero();
  double displaced_volume_m3 = 0.0;
};
BemioProperties BodyPropertiesOf(const DatabaseSlice& s, const std::string& name);

// K_ij(t) (dimensional) at the times t_s, from runtime::ImpulseResponse or another source.
struct RadiationIrf {
  std::vector<double> t_s;
  std::vector<core::Matrix66> k;
};

// One BEMIO HDF5 file (atomic): A / rho, B / (rho omega), C / (rho g), X / (rho g) (re, im, mag,
// phase; excitation, scattering = diffraction, froude-krylov), K / rho with its time base when
// `irf` is given; headings in degrees. InputError naming the path if it cannot be written.
void WriteBemio(const std::string& path, const DatabaseSlice& s, const BemioProperties& body, const RadiationIrf* irf);

// WAMIT's numeric outputs with length scale 1: STEM.1 (PER I J A B, A / rho L^k, B / (rho omega
// L^k), with the PER = -1 (omega = 0) and PER = 0 (infinite omega) rows HydroDyn needs), STEM.3 (PER
// BETA I Mod Pha Re Im, X / (rho g A L^m), phase in degrees), STEM.hst (I J C, C / (rho g L^k)) and
// STEM.4 (the RAOs, when the slice has them; rotations in rad/m, WAMIT's .4 with L = 1). Returns
// the paths written (each atomically).
std::vector<std::string> WriteWamit(const std::string& stem, const DatabaseSlice& s);

// Spreadsheet tables, dimensional SI: STEM-radiation.csv (omega, then A_ij and B_ij for every
// pair), STEM-excitation.csv (omega, heading, then re and im of X_i). Returns the paths written.
std::vector<std::string> WriteCsv(const std::string& stem, const DatabaseSlice& s);

}  // namespace breach::database
