// Shared by `breach hydrostatics`, `breach gz` and `breach run`: loading a case into hydrostatics
// options, and reporting (text, JSON, CSV, plot).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "breach/core/case_file.h"
#include "breach/core/mesh.h"
#include "breach/meshtool/hydrostatics.h"

namespace breach::app {

struct StabilitySetup {
  std::string name;
  core::Mesh hull;
  meshtool::HullInfo info;
  meshtool::HydrostaticsOptions options;
  double draft_guess_m = 0.0;
  std::vector<core::Vec3> downflooding_points;
  std::optional<core::Case> case_file;  // when loaded from a case file
};

// From a case file (mass, centre of gravity, environment) or a bare mesh (rho = 1025, no mass).
// Validates the hull and the loading condition.
StabilitySetup LoadStability(const std::string& path);

nlohmann::json HydrostaticsJson(const meshtool::Hydrostatics& hs);
void PrintHydrostatics(const meshtool::Hydrostatics& hs);
nlohmann::json GzJson(const meshtool::GzCurve& curve);
void PrintGz(const meshtool::GzCurve& curve);
void WriteGzCsv(const std::string& path, const meshtool::GzCurve& curve);
// One or more curves on one plot; the first one's criteria are shaded and annotated.
void PlotGz(const std::string& path, const std::vector<std::pair<std::string, const meshtool::GzCurve*>>& curves,
            const std::string& title);

}  // namespace breach::app
