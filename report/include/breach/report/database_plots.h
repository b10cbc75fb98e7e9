// Pictures of a hydrodynamic database (`breach db plot`): each coefficient against frequency with
// one curve per condition and heel, and the radiation impulse responses against time.
#pragma once

#include <string>
#include <vector>

#include "breach/database/hydro_db.h"

namespace breach::report {

// In `dir`: added-mass.png, damping.png (diagonal terms, 3 x 2 panels), excitation.png and
// rao.png (|X_j| and |RAO_j| at the slices' heading `heading_index`; rotations of the RAO in
// deg/m), irf.png (K_jj(t), when the slices have it). Returns the paths written. InputError for
// no slice or a heading index out of range.
std::vector<std::string> PlotDatabase(const std::string& dir, const std::vector<database::DatabaseSlice>& slices, std::size_t heading_index);

}  // namespace breach::report
