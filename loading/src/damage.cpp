#include "breach/loading/damage.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/hrm/lid.h"
#include "breach/meshtool/io.h"

namespace breach::loading {

using core::Vec3;

namespace {

// Height of a ship-frame point above the waterplane of a floating position (negative = immersed).
double Freeboard(const meshtool::FloatingPosition& p, const meshtool::HydrostaticsOptions& o, const Vec3& x) {
  const core::Mat3 r = meshtool::AttitudeRotation(p);
  const double h = (r * (Vec3(o.pivot_m.x(), o.pivot_m.y(), p.z_m) - o.reference_point_m)).z();
  return (r * (x - o.reference_point_m)).z() - h;
}

}  // namespace

hrm::DamageSpec DamageSpecOf(const core::Case& c) {
  hrm::DamageSpec s;
  s.source = c.path;
  s.length_m = c.ship.length_m;
  s.beam_m = c.ship.beam_m;
  s.depth_m = c.ship.depth_m;
  s.shell_thickness_m = c.ship.shell_thickness_m;
  s.compartments = c.compartments;
  s.openings = c.openings;
  for (const auto& comp : c.compartments)
    s.compartment_meshes.push_back(comp.box ? core::Mesh{} : meshtool::ReadMesh(comp.mesh_path));
  return s;
}

DamagedCondition AnalyseDamage(const LoadingCondition& intact) {
  if (!intact.case_file) throw core::InputError("the damaged condition needs a case file", {intact.name, 0, 0, -1});
  const core::Case& c = *intact.case_file;
  if (c.compartments.empty() || c.openings.empty())
    throw core::InputError("the damaged condition needs [[compartment]] and [[opening]] entries", {c.path, 0, 0, -1});
  DamagedCondition d;
  d.model = hrm::BuildDamageModel(DamageSpecOf(c), intact.hull);
  d.options = intact.options;
  d.options.lost_spaces = hrm::LostSpaces(d.model);
  meshtool::FloatingPosition start;
  start.z_m = intact.draft_guess_m;
  d.lost_buoyancy = meshtool::SolveEquilibrium(intact.hull, d.options, start);
  d.added_weight = hrm::SolveAddedWeight(intact.hull, d.model, intact.options, start);
  meshtool::GzOptions g = ReportGzOptions(intact);
  for (const auto& op : d.model.openings)
    if (op.kind == "deck")
      g.downflooding_points_m.insert(g.downflooding_points_m.end(), op.polygon_m.begin(), op.polygon_m.end());
  d.gz = meshtool::ComputeGzCurve(intact.hull, d.options, g);
  d.survival = hrm::SolasSurvivalFactor(d.gz, d.lost_buoyancy.position.heel_rad);

  Vec3 lo, hi;
  intact.hull.BoundingBox(&lo, &hi);
  const double deck = c.ship.depth_m > 0 ? c.ship.depth_m : hi.z();
  d.freeboard_deck_edge_m = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 100; ++i) {
    const double x = lo.x() + (hi.x() - lo.x()) * i / 100.0;
    for (double y : {lo.y(), hi.y()})
      d.freeboard_deck_edge_m =
          std::min(d.freeboard_deck_edge_m, Freeboard(d.lost_buoyancy.position, d.options, {x, y, deck}));
  }
  const hrm::Opening* shell = &d.model.openings.front();
  for (const auto& o : d.model.openings)
    if (o.kind == "shell") {
      shell = &o;
      break;
    }
  const auto& op = *shell;
  const double top = std::min(op.box_hi.z(), deck);
  const Vec3 at(0.5 * (op.box_lo.x() + op.box_hi.x()),
                std::abs(op.box_lo.y()) > std::abs(op.box_hi.y()) ? lo.y() : hi.y(), top);
  d.freeboard_opening_m = Freeboard(d.lost_buoyancy.position, d.options, at);
  return d;
}

DamagedWaterplanes WaterplanesOf(const DamagedCondition& d, const LoadingCondition& intact) {
  // Panels of about a twentieth of the waterplane's size; the free surface four times finer (it
  // carries the sloshing and piston modes).
  const auto& position = d.lost_buoyancy.position;
  const double panel = 0.05 * std::sqrt(std::max(1.0, d.lost_buoyancy.hydrostatics.waterplane_area_m2));
  DamagedWaterplanes out;
  out.lid = hrm::TriangulateWaterplane(d.lost_buoyancy.hydrostatics.waterline_segments, position,
                                       d.options.reference_point_m, panel);
  std::vector<std::array<core::Vec3, 2>> free_segments;
  for (const auto& comp : d.model.compartments) {
    if (!comp.flooded) continue;
    meshtool::HydrostaticsOptions o = intact.options;
    o.lost_spaces.clear();
    o.open_edge_points_m.clear();
    o.mass_kg.reset();
    try {
      const auto h = meshtool::ComputeHydrostatics(comp.mesh, position, o);
      free_segments.insert(free_segments.end(), h.waterline_segments.begin(), h.waterline_segments.end());
    } catch (const core::NumericalError&) {
      // This compartment is clear of the water: no free surface in it.
    }
  }
  if (!free_segments.empty())
    out.free_surface = hrm::TriangulateWaterplane(free_segments, position, d.options.reference_point_m, 0.25 * panel);
  return out;
}

}  // namespace breach::loading
