// Shared by `breach hydrostatics`, `breach gz` and `breach run`: loading a case into hydrostatics
// options, and reporting (text, JSON, CSV, plot).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "breach/core/case_file.h"
#include "breach/core/dof.h"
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

// A body for the panel method: its wetted surface (earth-aligned, waterplane z = 0), the
// reference point in that frame and, for a case, its environment, mass and hydrostatic stiffness.
struct FloatingBody {
  meshtool::WettedSurface wet;
  core::Vec3 reference_point_m = core::Vec3::Zero();
  double rho_kg_m3 = 1025.0, g_m_s2 = 9.80665;
  std::optional<double> depth_m;  // the case's water depth (none: infinite or not given)
  std::optional<core::Matrix66> mass, stiffness;
};
// A case's hull at a free-floating intact equilibrium `eq` (FloatingBodyOfCase: solved from the
// design draft), with the rigid-body mass about the reference point (the waterplane point above
// the pivot) and the stiffness there.
FloatingBody FloatingBodyAt(const StabilitySetup& setup, const meshtool::Equilibrium& eq);
FloatingBody FloatingBodyOfCase(const std::string& path);
// A mesh as it lies: its z = 0 is the waterplane; no mass.
FloatingBody FloatingBodyOfMesh(const std::string& path);

nlohmann::json HydrostaticsJson(const meshtool::Hydrostatics& hs);
void PrintHydrostatics(const meshtool::Hydrostatics& hs);
nlohmann::json GzJson(const meshtool::GzCurve& curve);
void PrintGz(const meshtool::GzCurve& curve);
void WriteGzCsv(const std::string& path, const meshtool::GzCurve& curve);
// One or more curves on one plot; the first one's criteria are shaded and annotated.
void PlotGz(const std::string& path, const std::vector<std::pair<std::string, const meshtool::GzCurve*>>& curves,
            const std::string& title);

}  // namespace breach::app
