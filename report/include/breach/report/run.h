// The main job's report (`breach run`): the pictures of a hull from named views, and the summary
// of a case's run as one JSON object or as text on stdout.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "breach/bem/sweep.h"
#include "breach/loading/condition.h"
#include "breach/loading/damage.h"
#include "breach/meshtool/check.h"

namespace breach::report {

// PNG pictures of `mesh` from each named view (meshtool::SetNamedView), as `<prefix><view>.png` in
// `folder`, with the waterplane z (mesh frame) drawn when given, each titled "<title>, <view>
// view" with the axes, a scale bar and the key of the tags (the Hull Reshaped Method's names);
// returns the paths.
std::vector<std::string> RenderViews(const core::Mesh& mesh, const std::vector<std::string>& views,
                                     std::optional<double> waterplane_z, bool colour_by_tag, const std::string& folder,
                                     const std::string& prefix, const std::string& title);

// The roll natural period T = 2 pi sqrt((I44 + A44(w)) / C44) at w = 2 pi / T (C44 with heave
// free, C44 - C34^2 / C33 = rho g V GM_T: a damaged ship's off-centre waterplane couples them), A44 linear
// between the frequencies solved (fixed-point iteration; at the nearest end outside them, `inside`
// false), from a sweep's mass matrix (radius of gyration), stiffness (GM) and added mass. None
// without mass and stiffness or with fewer than two frequencies; C44 <= 0 gives no period (`why`).
struct RollPeriod {
  double period_s = 0.0, omega_rad_s = 0.0, i44 = 0.0, a44 = 0.0, c44 = 0.0;
  bool inside = true;
  std::string why;  // non-empty: no period (not stable in roll)
};
std::optional<RollPeriod> RollNaturalPeriod(const bem::SweepSpec& spec, const bem::SweepResult& result);
// "roll natural period 12.34 s (...)" or why there is none.
std::string RollPeriodText(const RollPeriod& r);

// What `breach run` found and wrote.
struct RunSummary {
  std::string case_path;
  const loading::LoadingCondition* condition = nullptr;  // with its case file
  const meshtool::CheckReport* check = nullptr;
  const loading::IntactCondition* intact = nullptr;
  const loading::DamagedCondition* damage = nullptr;  // null when the case declares no damage
  std::vector<std::string> pictures;
  std::string paraview, damaged_paraview, gz_table, bem, bem_damaged, database;  // file paths (empty: not written)
  std::optional<RollPeriod> roll_intact, roll_damaged;  // from the sweeps, when they ran
  // The flooded compartments' resonances (report::ResonanceJson), when the damaged sweep ran.
  nlohmann::json resonance;
  // The time-domain simulation's result (breach simulate's JSON), when the case has [simulation].
  nlohmann::json simulation;
  std::string simulation_file;
  // The TTC map (breach run's sweep of the sea's height and period): its axes, seeds, duration
  // and cells (as breach ttc --json), when the case has [simulation].
  nlohmann::json ttc_map;
  // A stage that failed: its name and error (the report says so; the stages before it stand).
  std::string failed_stage, failed_error;
  // The stages before the time domain taken from the last run in the same folder (breach run's
  // run-stages.json, when the case outside [simulation], the files it names and the program are
  // unchanged): what SummaryJson and RunJson gave for them then. check, intact and damage are
  // then null; the documents take those parts from here and add the time domain's.
  nlohmann::json earlier_summary, earlier_run;
};
nlohmann::json RunJson(const RunSummary& run);
void PrintRun(const RunSummary& run);
// The key figures of a summary.json (SummaryJson), a few lines on stdout under `heading`: the
// intact and damaged conditions, the resonances, the time domain.
void PrintSummaryFigures(const nlohmann::json& summary, const std::string& heading);

}  // namespace breach::report
