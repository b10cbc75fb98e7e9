// Subcommands of the breach CLI. Each Add* registers its options on `app` and sets `run` to the
// function that does the work; the function returns the process exit status.
#pragma once

#include <CLI/CLI.hpp>
#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "breach/bem/sweep.h"
#include "breach/core/mesh.h"
#include "breach/core/progress.h"
#include "breach/loading/condition.h"
#include "breach/loading/damage.h"
#include "breach/loading/resonance.h"
#include "breach/loading/simulation.h"

namespace breach::app {

using Runner = std::function<int()>;

// Exit statuses shared by all subcommands.
inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1;  // a check ran and found errors
inline constexpr int kExitInputError = 2;
inline constexpr int kExitNumericalError = 3;
inline constexpr int kExitInternal = 4;    // a bug: please report it
inline constexpr int kExitIncomplete = 5;  // stopped early on request (bem --time-limit); rerun to continue

// The program as the caches and run records know it: "breach <version> (build <16 hex digits>)",
// the build being FNV-1a over the running executable's bytes. A build of other code (an update
// from the repository without a new version number) then recomputes what the caches hold
// instead of reusing the old code's results; the same build always reuses them.
const std::string& ProgramIdentity();

void AddMeshCommands(CLI::App& app, Runner* run);
// The `mesh` subcommands, registered by AddMeshCommands (check, repair) on its `mesh` group.
void AddMeshEditCommands(CLI::App& mesh, Runner* run);  // transform, convert; calls AddMeshGenerateCommand
void AddMeshGenerateCommand(CLI::App& mesh, Runner* run);
void AddMeshRenderCommand(CLI::App& mesh, Runner* run);
void AddRunCommand(CLI::App& app, Runner* run);
void AddStabilityCommands(CLI::App& app, Runner* run);  // hydrostatics; calls AddGzCommand
void AddGzCommand(CLI::App& app, Runner* run);
void AddHrmCommand(CLI::App& app, Runner* run);
void AddBemCommand(CLI::App& app, Runner* run);
void AddDecayCommands(CLI::App& app, Runner* run);  // decay fit, decay simulate
void AddSimulateCommands(CLI::App& app, Runner* run);  // simulate, ttc
void AddResonanceCommand(CLI::App& app, Runner* run);
// loading::AnalyseResonance with its refinement's solves kept in `cache_path` (JSON, keyed by the
// sweep's key, the tolerance and the solve limit; written atomically): a rerun of the same sweep
// solves nothing. Empty path: no cache.
loading::ResonanceAnalysis AnalyseResonanceCached(const loading::ResonanceSetup& setup, const bem::Sweep& sweep, const bem::SweepResult& result,
                                                  double tolerance, int max_solves, const std::string& cache_path, bool quiet);
// breach db build's work for breach run: the case's [database] into `output` (an .h5), the exit
// status; and breach db plot's: the database's pictures into `dir` (first heading), their paths.
int BuildCaseDatabase(const std::string& case_path, const std::string& output, bool quiet);
std::vector<std::string> PlotCaseDatabase(const std::string& database, const std::string& dir);
// A simulation's setup and result as text on stdout, and its result as JSON (breach simulate,
// breach ttc, breach run).
void PrintSimulationSetup(const loading::SimulationCase& sim);
void PrintSimulationResult(const loading::SimulationCase& sim, const runtime::SimulationResult& result);
nlohmann::json SimulationJson(const loading::SimulationCase& sim, const runtime::SimulationResult& result);
// A TTC sweep (breach ttc --sweep, breach run's TTC map): one run of the case's sea with the
// values of the sweep's axes (amplitude, period, hs, tp, heading; NaN: the case's) and a seed;
// the runs tabulated per cell (runs, capsized, probability of capsize with its Wilson 95 %
// interval, the TTCs; the median TTC where most capsized, else the duration); the map's picture.
runtime::SimulationResult RunSweepCell(const loading::SimulationCase& base, loading::SimulationOverrides overrides,
                                       const std::vector<std::pair<std::string, double>>& values, std::uint64_t seed);
struct TtcRun {
  std::size_t i = 0, j = 0;  // the cell: indices into the first and second axis
  std::size_t seed = 0;      // added to the sweep's first seed
  std::string outcome;       // survived, capsized, unstable, error
  double ttc_s = -1.0;
};
// Runs runs[which[...]] on `threads` threads (the axes' values, seed0 + seed), the progress line
// updated and finished; the first failure's message (empty: none; a failed run's outcome "error").
std::string RunTtcCells(const loading::SimulationCase& base, const loading::SimulationOverrides& overrides,
                        const std::vector<std::pair<std::string, std::vector<double>>>& axes, std::uint64_t seed0, std::vector<TtcRun>& runs,
                        const std::vector<std::size_t>& which, int threads, core::Progress& progress);
struct TtcMap {
  std::array<std::string, 2> names;  // the axes' names ("" when absent)
  std::vector<double> ax0, ax1;      // their values (one NaN when absent)
  std::vector<double> median_ttc_s;  // per cell, ax0-major
  double duration_s = 0.0;
  nlohmann::json cells;  // per cell, as breach ttc --json prints them
};
TtcMap TabulateTtc(const std::vector<std::pair<std::string, std::vector<double>>>& axes, const std::vector<TtcRun>& runs, double duration_s);
void PlotTtcMap(const std::string& path, const loading::SimulationCase& base, const TtcMap& map);
// The runs as CSV, one row each (the axes' values, seed, outcome, TTC), under the heading `what`.
void WriteTtcCsv(const std::string& path, const std::string& what, const TtcMap& map, const std::vector<TtcRun>& runs, std::uint64_t seed0);

// What `breach bem` runs (and `breach run` for its [bem] section): results to `output` (.h5 or
// .json, with its checkpoint), the pictures to `plot` (.png); progress on stderr.
struct BemRequest {
  std::string input, lid, output, formulation = "potential", plot;
  std::vector<double> omega_rad_s, headings_deg{0.0};
  std::vector<core::Vec3> field_points_m;
  std::optional<double> depth_m, time_limit_s;
  std::optional<double> rho_kg_m3, g_m_s2;  // a bare mesh's water (a case gives its own)
  bool no_limits = false;                   // skip A(0) and A(inf)
  bool json = false, quiet = false, no_symmetry = false, restart = false, accept_gaps = false;
  bool table = true;  // print the summary table on stdout
  // "intact" (the default), "damaged" (every shell opening of the case) or "damaged:NAME" (the
  // damage through the shell opening NAME alone): the damaged ship's reshaped hull with its
  // plating as thin walls (loading::DamagedBodyOf).
  std::string condition = "intact";
  // The linear solver: auto, dense or hmatrix (empty: the case's [bem] solver, else auto), and the
  // H-matrix's tolerance (unset: the case's, else 1e-5).
  std::string solver;
  std::optional<double> compression_tolerance;
  double panel_size_m = 0.0;  // damaged: the remeshing panel size (0: from the hull mesh)
  double fine_panel_size_m = 0.0;  // damaged: over the flooded compartments (0: the default rule)
  std::size_t max_panels = 40'000;
  // The panels solved (body, thin walls, lid, tagged "part"), written before the solve (.vtp,
  // .vtk, .gdf, .stl): what the panel method was given, for a look in ParaView.
  std::string write_mesh;
  // A cache of the finished frequencies kept beside the output (`output`.cache, breach run): a
  // rerun of the same sweep (the same key: geometry, panels, water, headings, mass...) solves only
  // the frequencies it does not hold; a cache of another run is replaced.
  bool cache = false;
  // Called with the finished sweep and its results (breach run takes the roll period from them).
  std::function<void(const bem::Sweep&, const bem::SweepResult&)> on_result;
  // Damaged sweeps: called with the damaged body before anything is solved; may change the
  // request's frequencies and field points (breach resonance: the estimates, the free surface).
  std::function<void(const loading::DamagedCondition&, const loading::DamagedBody&, BemRequest&)> on_damaged;
};
// `body`: the case's hull already at its equilibrium (breach run), else prepared from `input`.
void RunBemSweep(const BemRequest& request, const loading::FloatingBody* body = nullptr);
// The damaged ship's sweep (request.condition "damaged...") from a condition already analysed
// (breach run).
void RunDamagedBemSweep(const BemRequest& request, const loading::LoadingCondition& intact, const loading::DamagedCondition& damaged);
// The case's loading condition with the damage `condition` names: "damaged" keeps every opening,
// "damaged:NAME" the shell opening NAME (and the internal and deck openings); InputError naming
// the case for an unknown opening or condition word.
loading::LoadingCondition ConditionWithDamage(const std::string& case_path, const std::string& condition);
void AddDatabaseCommands(CLI::App& app, Runner* run);
// The summary table of a sweep on stdout (A11, A33, A55, B11, B33, B55 per frequency).
void PrintBemTable(const std::string& input, const bem::Sweep& sweep, const bem::SweepResult& result);

// "a,b,c" or "start:stop:count" (count values, both ends included); InputError naming the option.
std::vector<double> ParseList(const std::string& text, const std::string& option);
// "x,y,z/x,y,z/..." (empty text: no point); InputError naming the option.
std::vector<core::Vec3> ParsePoints(const std::string& text, const std::string& option);

// The bundled damaged ro-ro case.
std::string DefaultCasePath();

// Output locations are checked before any work. An output file: its folder must exist and take a
// new file (probed); an output folder: created with its parents, and must take a file. InputError
// naming the option and the folder otherwise ("nothing was computed").
void CheckOutputFile(const std::string& option, const std::string& path);
void PrepareOutputFolder(const std::string& option, const std::string& dir);
// The same as CLI11 validators, run while the command line is parsed (OutputFile for files,
// OutputFolder for folders, which are created then).
CLI::Validator OutputFile();
CLI::Validator OutputFolder();

// Panels, vertices, area, enclosed volume and bounding box of a mesh.
nlohmann::json MeshSummaryJson(const core::Mesh& mesh);
// Prints one JSON object on stdout.
void PrintJson(const nlohmann::json& j);

}  // namespace breach::app
