// Pictures of a time-domain simulation (breach simulate, breach ttc): the time histories Kong
// shows in his Figure 7.51 (the wave at the opening and the opening's height, heave, roll,
// floodwater volume), and the TTC map of a sweep.
#pragma once

#include <string>
#include <vector>

#include "breach/loading/simulation.h"

namespace breach::report {

// Four tiles (2 x 2): outside level at each opening with its lowest point (or the wave above O
// without openings), heave of O, roll with the capsize limit, floodwater per compartment. PNG.
void PlotSimulation(const std::string& path, const loading::SimulationCase& sim, const runtime::SimulationResult& result);

}  // namespace breach::report
