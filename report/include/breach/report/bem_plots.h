// Pictures of a panel-method sweep (breach bem --plot, breach run): the coefficients against
// frequency and, for a body with a mass matrix, the motion RAOs.
#pragma once

#include <string>

#include "breach/bem/sweep.h"

namespace breach::report {

// `path` (.png): added mass (with its infinite-frequency limit dashed), damping and exciting force
// magnitude at the first heading (heading_rad, for the title), translations and rotations apart
// (3 x 2 panels). With RAOs, a second picture next to it, `<stem>-rao.png` (returned; empty
// without RAOs).
std::string PlotBemSweep(const std::string& path, const std::string& title, const bem::SweepResult& sweep,
                         double heading_rad);

}  // namespace breach::report
