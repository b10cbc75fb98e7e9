// Subcommands of the breach CLI. Each Add* registers its options on `app` and sets `run` to the
// function that does the work; the function returns the process exit status.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "breach/core/case_file.h"
#include "breach/core/mesh.h"
#include "breach/meshtool/check.h"

namespace breach::app {

using Runner = std::function<int()>;

// Exit statuses shared by all subcommands.
inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1;  // a check ran and found errors
inline constexpr int kExitInputError = 2;
inline constexpr int kExitNumericalError = 3;
inline constexpr int kExitInternal = 4;    // a bug: please report it
inline constexpr int kExitIncomplete = 5;  // stopped early on request (bem --time-limit); rerun to continue

void AddMeshCommands(CLI::App& app, Runner* run);
void AddRunCommand(CLI::App& app, Runner* run);
void AddStabilityCommands(CLI::App& app, Runner* run);
void AddHrmCommand(CLI::App& app, Runner* run);
void AddBemCommand(CLI::App& app, Runner* run);

// The sweep `breach bem` runs, for `breach run`: results to `output` (.h5 or .json, with its
// checkpoint), the pictures to `plot` (.png); progress on stderr, nothing on stdout.
struct BemSweep {
  std::string input, lid = "auto", output, plot;
  std::vector<double> omega_rad_s, headings_deg;
};
void RunBemSweep(const BemSweep& sweep);

// Loads a mesh file, or the mesh of a case file (*.toml) with its scale applied.
core::Mesh LoadMeshOrCase(const std::string& path, std::optional<core::Case>* case_out = nullptr);
// The bundled damaged ro-ro case.
std::string DefaultCasePath();

nlohmann::json ToJson(const meshtool::CheckReport& report);
void PrintCheckReport(const meshtool::CheckReport& report, const std::string& name);
// Prints one JSON object on stdout.
void PrintJson(const nlohmann::json& j);

}  // namespace breach::app
