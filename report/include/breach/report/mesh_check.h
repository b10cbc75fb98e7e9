// The report of a mesh check: one JSON object (statistics and findings with their panels, vertices
// and edges) and the same as text on stdout.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "breach/meshtool/check.h"

namespace breach::report {

nlohmann::json CheckJson(const meshtool::CheckReport& report);
void PrintCheckReport(const meshtool::CheckReport& report, const std::string& name);

}  // namespace breach::report
