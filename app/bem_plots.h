// Pictures of a `breach bem` sweep (--plot): the coefficients against frequency and, for a case,
// the motion RAOs.
#pragma once

#include <string>
#include <vector>

#include "breach/bem/solver.h"

namespace breach::app {

// `path` (.png): added mass (with its infinite-frequency limit dashed), damping and exciting force
// magnitude at the first heading, translations and rotations apart (3 x 2 panels). With RAOs, a
// second picture next to it, `<stem>-rao.png` (returned; empty without RAOs).
std::string PlotBem(const std::string& path, const std::string& title, const std::vector<bem::FrequencyResult>& results,
                    const std::vector<bem::Matrix6Xcd>& raos, const bem::Matrix6d& a_inf, double heading_rad);

}  // namespace breach::app
