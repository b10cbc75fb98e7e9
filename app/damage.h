// The damaged condition of a case: damage model, lost-buoyancy and added-weight equilibria, damaged
// GZ curve, residual freeboards and the SOLAS survival factor (used by `breach hrm` and `breach run`).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "breach/hrm/damage.h"
#include "stability.h"

namespace breach::app {

struct DamagedCondition {
  hrm::DamageModel model;
  meshtool::HydrostaticsOptions options;  // the intact options plus the lost spaces
  meshtool::Equilibrium lost_buoyancy;
  hrm::AddedWeightResult added_weight;
  meshtool::GzCurve gz;
  hrm::SurvivalFactor survival;
  double freeboard_deck_edge_m = 0.0;      // lowest bulkhead-deck edge point above the water
  double freeboard_opening_m = 0.0;        // top of the opening (or the deck edge above a SOLAS damage)
};

// Needs a case with compartments and openings; `intact` from LoadStability.
DamagedCondition AnalyseDamage(const core::Case& c, const StabilitySetup& intact);
nlohmann::json DamageJson(const DamagedCondition& d);
void PrintDamage(const DamagedCondition& d);

}  // namespace breach::app
