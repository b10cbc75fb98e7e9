// The damaged condition of a case (used by `breach hrm` and `breach run`): the damage model
// (Hull Reshaped Method), lost-buoyancy and added-weight equilibria, the damaged GZ curve, residual
// freeboards and the SOLAS survival factor.
#pragma once

#include "breach/hrm/damage.h"
#include "breach/loading/condition.h"

namespace breach::loading {

// A case's compartments and openings for hrm, with the meshes of compartments given by mesh
// files read here (InputError naming a file that cannot be read).
hrm::DamageSpec DamageSpecOf(const core::Case& c);

struct DamagedCondition {
  hrm::DamageModel model;
  meshtool::HydrostaticsOptions options;  // the intact options plus the lost spaces
  meshtool::Equilibrium lost_buoyancy;
  hrm::AddedWeightResult added_weight;
  meshtool::GzCurve gz;  // -10 to 80 deg, deck openings as down-flooding points
  hrm::SurvivalFactor survival;
  double freeboard_deck_edge_m = 0.0;  // lowest bulkhead-deck edge point above the water
  double freeboard_opening_m = 0.0;    // top of the opening (or the deck edge above a SOLAS damage)
};

// Needs a condition loaded from a case with compartments and openings (InputError otherwise).
DamagedCondition AnalyseDamage(const LoadingCondition& intact);

// Waterplane panels at the damaged (lost-buoyancy) equilibrium, ship frame: the intact remainder's
// lid (irregular-frequency removal; never over a flooded space) and the flooded compartments'
// free surface (real free surface, for resonance analysis; empty when none is wet).
struct DamagedWaterplanes {
  core::Mesh lid, free_surface;
};
DamagedWaterplanes WaterplanesOf(const DamagedCondition& d, const LoadingCondition& intact);

}  // namespace breach::loading
