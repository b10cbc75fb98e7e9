#include "damage.h"

#include <cmath>
#include <cstdio>

#include "breach/core/error.h"
#include "breach/core/units.h"

namespace breach::app {

using core::DegToRad;
using core::RadToDeg;
using core::Vec3;

namespace {

// Height of a ship-frame point above the waterplane of a floating position (negative = immersed).
double Freeboard(const meshtool::FloatingPosition& p, const meshtool::HydrostaticsOptions& o, const Vec3& x) {
  const core::Mat3 r = meshtool::AttitudeRotation(p);
  const double h = (r * (Vec3(o.pivot_m.x(), o.pivot_m.y(), p.z_m) - o.reference_point_m)).z();
  return (r * (x - o.reference_point_m)).z() - h;
}

}  // namespace

DamagedCondition AnalyseDamage(const core::Case& c, const StabilitySetup& intact) {
  if (c.compartments.empty() || c.openings.empty())
    throw core::InputError("the damaged condition needs [[compartment]] and [[opening]] entries", {c.path, 0, 0, -1});
  DamagedCondition d;
  d.model = hrm::BuildDamageModel(c, intact.hull);
  d.options = intact.options;
  d.options.lost_spaces = hrm::LostSpaces(d.model);
  meshtool::FloatingPosition start;
  start.z_m = intact.draft_guess_m;
  d.lost_buoyancy = meshtool::SolveEquilibrium(intact.hull, d.options, start);
  d.added_weight = hrm::SolveAddedWeight(intact.hull, d.model, intact.options, start);
  meshtool::GzOptions g;
  for (int deg = -10; deg <= 80; ++deg) g.heel_rad.push_back(DegToRad(deg));
  g.downflooding_points_m = intact.downflooding_points;
  for (const auto& op : d.model.openings)
    if (op.kind == "deck") g.downflooding_points_m.insert(g.downflooding_points_m.end(), op.polygon_m.begin(), op.polygon_m.end());
  d.gz = meshtool::ComputeGzCurve(intact.hull, d.options, g);
  d.survival = hrm::SolasSurvivalFactor(d.gz, d.lost_buoyancy.position.heel_rad);

  Vec3 lo, hi;
  intact.hull.BoundingBox(&lo, &hi);
  const double deck = c.ship.depth_m > 0 ? c.ship.depth_m : hi.z();
  d.freeboard_deck_edge_m = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 100; ++i) {
    const double x = lo.x() + (hi.x() - lo.x()) * i / 100.0;
    for (double y : {lo.y(), hi.y()}) d.freeboard_deck_edge_m = std::min(d.freeboard_deck_edge_m, Freeboard(d.lost_buoyancy.position, d.options, {x, y, deck}));
  }
  const hrm::Opening* shell = &d.model.openings.front();
  for (const auto& o : d.model.openings)
    if (o.kind == "shell") {
      shell = &o;
      break;
    }
  const auto& op = *shell;
  const double top = std::min(op.box_hi.z(), deck);
  const Vec3 at(0.5 * (op.box_lo.x() + op.box_hi.x()), std::abs(op.box_lo.y()) > std::abs(op.box_hi.y()) ? lo.y() : hi.y(), top);
  d.freeboard_opening_m = Freeboard(d.lost_buoyancy.position, d.options, at);
  return d;
}

nlohmann::json DamageJson(const DamagedCondition& d) {
  nlohmann::json comps = nlohmann::json::array();
  for (const auto& c : d.model.compartments)
    comps.push_back({{"name", c.name}, {"volume_m3", c.volume_m3}, {"permeability", c.permeability}, {"flooded", c.flooded}});
  const auto& lb = d.lost_buoyancy.position;
  const auto& aw = d.added_weight.equilibrium.position;
  return {{"compartments", comps},
          {"lost_buoyancy", {{"z_m", lb.z_m}, {"heel_deg", RadToDeg(lb.heel_rad)}, {"trim_deg", RadToDeg(lb.trim_rad)},
                             {"gm_t_m", d.lost_buoyancy.hydrostatics.gm_t_m.value_or(0.0)}}},
          {"added_weight", {{"z_m", aw.z_m}, {"heel_deg", RadToDeg(aw.heel_rad)}, {"trim_deg", RadToDeg(aw.trim_rad)},
                            {"floodwater_t", d.added_weight.floodwater_kg / 1000.0}, {"iterations", d.added_weight.iterations}}},
          {"freeboard_deck_edge_m", d.freeboard_deck_edge_m},
          {"freeboard_opening_m", d.freeboard_opening_m},
          {"gz", GzJson(d.gz)},
          {"solas_survival", {{"s", d.survival.s}, {"k", d.survival.k}, {"gz_max_m", d.survival.gz_max_m},
                              {"range_deg", d.survival.range_deg}, {"equilibrium_heel_deg", d.survival.equilibrium_heel_deg}}}};
}

void PrintDamage(const DamagedCondition& d) {
  std::printf("damaged condition (Hull Reshaped Method, lost buoyancy):\n");
  for (const auto& c : d.model.compartments)
    std::printf("  compartment %-28s %9.1f m^3  mu %.2f  %s\n", c.name.c_str(), c.volume_m3, c.permeability, c.flooded ? "FLOODED" : "intact");
  const auto& lb = d.lost_buoyancy.position;
  const auto& aw = d.added_weight.equilibrium.position;
  std::printf("  equilibrium, lost buoyancy: z %.4f m, heel %.4f deg, trim %.4f deg, GM_T %.4f m\n", lb.z_m, RadToDeg(lb.heel_rad),
              RadToDeg(lb.trim_rad), d.lost_buoyancy.hydrostatics.gm_t_m.value_or(0.0));
  std::printf("  equilibrium, added weight:  z %.4f m, heel %.4f deg, trim %.4f deg, floodwater %.1f t (%d iterations)\n", aw.z_m,
              RadToDeg(aw.heel_rad), RadToDeg(aw.trim_rad), d.added_weight.floodwater_kg / 1000.0, d.added_weight.iterations);
  std::printf("  residual freeboard: deck edge %.3f m, at the opening %.3f m\n", d.freeboard_deck_edge_m, d.freeboard_opening_m);
  std::printf("  damaged GZ: GZmax %.4f m at %.2f deg\n", d.gz.criteria.gz_max_m, RadToDeg(d.gz.criteria.angle_gz_max_rad));
  std::printf("  SOLAS II-1 Reg. 7-2 survival factor s = %.4f (K %.3f, GZmax %.3f m, range %.2f deg, heel %.2f deg)\n", d.survival.s,
              d.survival.k, d.survival.gz_max_m, d.survival.range_deg, d.survival.equilibrium_heel_deg);
}

}  // namespace breach::app
