// Reading WAMIT's numeric outputs (.1 added mass and damping, .3 diffraction excitation; layout in
// ../shared/reference/formats/README.md and docs/formats.md): one body, one condition, no heel
// axis, the first column the wave period (WAMIT's default), the length scale 1. The values come
// back dimensional with the given rho and g, in breach's DOF order, e^{+i omega t} (WAMIT's).
#pragma once

#include <string>
#include <vector>

#include "breach/core/dof.h"

namespace breach::database {

struct WamitBody {
  std::string file;                                 // the .1 file
  std::vector<double> omega_rad_s;                  // ascending (from the periods)
  std::vector<core::Matrix66> added_mass, damping;  // per frequency
  core::Matrix66 added_mass_infinite = core::Matrix66::Zero();
  bool has_infinite = false;                        // a PER = 0 block
  // From the .3 file when it exists beside the .1 (else empty): headings ascending in [0, 2 pi)
  // and per frequency the total excitation per metre of amplitude, 6 x headings.
  std::vector<double> headings_rad;
  std::vector<core::Matrix6Xcd> excitation;
  std::string excitation_file;
  // From the .hst beside it when it exists (else hydrostatics_file is empty): C (N/m, N, N m).
  core::Matrix66 stiffness = core::Matrix66::Zero();
  std::string hydrostatics_file;
};

// path: the .1 file (the .3 and .hst beside it, same stem, are read when present). InputError naming the
// file and line for a line that is not PER I J A [B] (or PER BETA I Mod Pha Re Im), a DOF outside
// 1-6, a period of the .3 the .1 lacks, or fewer than two frequencies.
WamitBody ReadWamit(const std::string& path, double rho_kg_m3, double g_m_s2);

}  // namespace breach::database
