#include "breach/hrm/damage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/hrm/boolean.h"
#include "breach/meshtool/check.h"
#include "breach/meshtool/generate.h"
#include "breach/meshtool/io.h"

namespace breach::hrm {

using core::InputError;
using core::Mesh;
using core::Vec3;

double SolasDamageLength(double length_m) { return std::min(11.0, 3.0 + 0.03 * length_m); }

namespace {

bool Inside(const Mesh& hull, const Vec3& x) { return meshtool::WindingNumber(hull, x) > 0.5; }

// A box compartment (see Compartment::cutter): the cutter is the box with its faces on the hull's
// extent moved inward by the plating thickness t (or outward when t = 0); the compartment is the
// cutter itself when it lies inside the hull (corners and hull vertices checked), otherwise the
// cutter's intersection with the hull (CGAL).
Mesh CompartmentMesh(const core::BoxSpec& b, const Mesh& hull, double t, const std::string& what, Mesh* cutter) {
  Vec3 lo, hi;
  hull.BoundingBox(&lo, &hi);
  const double size = (hi - lo).norm(), tol = 1e-9 * size, push = 0.01 * size;
  Vec3 clo(b.x_min, b.y_min, b.z_min), chi(b.x_max, b.y_max, b.z_max);
  for (int k = 0; k < 3; ++k)
    if (chi[k] <= lo[k] + t || clo[k] >= hi[k] - t)
      throw InputError(what + " lies outside the hull (its box does not overlap the hull's extent)");
  for (int k = 0; k < 3; ++k) {
    if (clo[k] <= lo[k] + 1e-6 * size) clo[k] = t > 0 ? lo[k] + t : lo[k] - push;
    if (chi[k] >= hi[k] - 1e-6 * size) chi[k] = t > 0 ? hi[k] - t : hi[k] + push;
  }
  *cutter = meshtool::GenerateBox(clo, chi, 1, 1, 1);
  bool corners_inside = true;
  const Vec3 centre = 0.5 * (clo + chi);
  for (const auto& x : cutter->vertices) corners_inside &= Inside(hull, x + 1e3 * tol * (centre - x).normalized());
  bool hull_vertex_inside_box = false;
  for (const auto& x : hull.vertices)
    hull_vertex_inside_box |= (x.array() > clo.array() + tol).all() && (x.array() < chi.array() - tol).all();
  if (corners_inside && !hull_vertex_inside_box) return *cutter;
  Mesh cut = Boolean(hull, *cutter, BooleanOp::kIntersection, what);
  if (cut.panels.empty()) throw InputError(what + " lies outside the hull (its box and the hull do not overlap)");
  return cut;
}

bool BoxesOverlap(const Vec3& alo, const Vec3& ahi, const Vec3& blo, const Vec3& bhi, double tol) {
  for (int k = 0; k < 3; ++k)
    if (ahi[k] < blo[k] - tol || bhi[k] < alo[k] - tol) return false;
  return true;
}

}  // namespace

DamageModel BuildDamageModel(const DamageSpec& c, const Mesh& hull) {
  DamageModel model;
  Vec3 lo, hi;
  hull.BoundingBox(&lo, &hi);
  model.length_m = c.length_m > 0 ? c.length_m : hi.x() - lo.x();
  model.beam_m = c.beam_m > 0 ? c.beam_m : hi.y() - lo.y();
  const double tol = 1e-6 * (hi - lo).norm();
  model.shell_thickness_m = c.shell_thickness_m;
  std::map<std::string, std::size_t> by_name;
  for (std::size_t index = 0; index < c.compartments.size(); ++index) {
    const core::CompartmentSpec& spec = c.compartments[index];
    const std::string what = c.source + ":" + std::to_string(spec.line) + ": compartment '" + spec.name + "'";
    if (by_name.count(spec.name)) throw InputError(what + ": the name is used twice");
    if (!(spec.permeability > 0.0 && spec.permeability <= 1.0))
      throw InputError(what + ": permeability " + std::to_string(spec.permeability) + " is outside (0, 1]");
    Compartment comp;
    comp.name = spec.name;
    comp.permeability = spec.permeability;
    if (spec.box) {
      comp.mesh = CompartmentMesh(*spec.box, hull, model.shell_thickness_m, what, &comp.cutter);
    } else {
      // A closed mesh of the space (e.g. from the GA model): it must lie inside the hull (every
      // vertex inside or on it, checked with a small step towards the space's centroid).
      if (index >= c.compartment_meshes.size() || c.compartment_meshes[index].num_panels() == 0)
        throw InputError(what + ": its mesh " + spec.mesh_path + " was not read (DamageSpec::compartment_meshes)");
      comp.mesh = c.compartment_meshes[index];
      const auto rep = meshtool::CheckMesh(comp.mesh);
      if (!rep.passed() || rep.stats.boundary_edges > 0)
        throw InputError(what + ": its mesh " + spec.mesh_path + " is not a closed, outward surface (see 'breach mesh check')");
      const Vec3 centre = core::Integrate(comp.mesh).volume_centroid;
      for (const auto& x : comp.mesh.vertices)
        if (!Inside(hull, x + 1e-6 * (centre - x)))
          throw InputError(what + ": its mesh reaches outside the hull (vertex (" + std::to_string(x.x()) + ", " + std::to_string(x.y()) +
                           ", " + std::to_string(x.z()) + ") m); clip it to the hull or give a box");
      comp.cutter = comp.mesh;
    }
    const auto report = meshtool::CheckMesh(comp.mesh);
    if (!report.passed() || report.stats.boundary_edges > 0) throw InputError(what + ": its mesh is not a closed, outward surface");
    comp.volume_m3 = core::Integrate(comp.mesh).volume[0];
    if (!(comp.volume_m3 > 0)) throw InputError(what + " lies outside the hull (no volume inside it)");
    by_name[spec.name] = model.compartments.size();
    model.compartments.push_back(std::move(comp));
  }
  for (std::size_t i = 0; i < c.compartments.size(); ++i)
    for (const auto& other : c.compartments[i].connected_to) {
      auto it = by_name.find(other);
      if (it == by_name.end())
        throw InputError(c.source + ":" + std::to_string(c.compartments[i].line) + ": compartment '" + c.compartments[i].name +
                         "': connected_to names an unknown compartment '" + other + "'");
      model.compartments[i].connected.push_back(it->second);
      model.compartments[it->second].connected.push_back(i);
    }

  for (const auto& spec : c.openings) {
    const std::string what = c.source + ":" + std::to_string(spec.line) + ": opening '" + spec.name + "'";
    Opening op;
    op.name = spec.name;
    op.kind = spec.kind;
    op.discharge_coefficient = spec.discharge_coefficient;
    op.polygon_m = spec.polygon_m;
    if (spec.solas_position_x_m) {
      // SOLAS II-1 standard damage: length 3 m + 3 % L (at most 11 m), penetration B/5 from the
      // side, from the baseline upward without limit.
      const double l = SolasDamageLength(model.length_m), pen = model.beam_m / 5.0;
      const double x0 = *spec.solas_position_x_m - l / 2, x1 = *spec.solas_position_x_m + l / 2;
      const double ymin = spec.side == "port" ? hi.y() - pen : lo.y() - 1.0;
      const double ymax = spec.side == "port" ? hi.y() + 1.0 : lo.y() + pen;
      op.box_lo = {x0, ymin, lo.z() - 1.0};
      op.box_hi = {x1, ymax, hi.z() + 1.0};
    } else {
      op.box_lo = op.box_hi = spec.polygon_m.front();
      for (const auto& x : spec.polygon_m) {
        op.box_lo = op.box_lo.cwiseMin(x);
        op.box_hi = op.box_hi.cwiseMax(x);
      }
      const double deck = c.depth_m > 0 ? c.depth_m : hi.z();
      if (op.box_lo.z() > deck + tol)
        throw InputError(what + ": it lies above the deck (lowest point z = " + std::to_string(op.box_lo.z()) + " m, deck at " +
                         std::to_string(deck) + " m)");
    }
    for (const auto& name : spec.connects) {
      auto it = by_name.find(name);
      if (it == by_name.end()) throw InputError(what + ": connects names an unknown compartment '" + name + "'");
    }
    for (std::size_t k = 0; k < model.compartments.size(); ++k) {
      Vec3 clo, chi;
      model.compartments[k].mesh.BoundingBox(&clo, &chi);
      const bool named = std::find(spec.connects.begin(), spec.connects.end(), model.compartments[k].name) != spec.connects.end();
      // A polygon drawn on the shell lies the plating's thickness outside the compartment behind it.
      if (named || BoxesOverlap(op.box_lo, op.box_hi, clo, chi, tol + model.shell_thickness_m)) op.reaches.push_back(k);
    }
    if (op.reaches.empty())
      throw InputError(what + ": it reaches no compartment (extent x " + std::to_string(op.box_lo.x()) + ".." +
                       std::to_string(op.box_hi.x()) + " m, y " + std::to_string(op.box_lo.y()) + ".." + std::to_string(op.box_hi.y()) +
                       " m); check its position and the compartments' extents");
    if (op.kind == "shell") {
      // The hole in the plating: the opening's extent, limited vertically to the compartments it
      // reaches (inside their cutters), extended through the shell; thin extents are widened
      // across the plating.
      // Clamp it to the reached compartments' extent (it is a hole, not a new space), except across
      // the plating: a face of that extent within the plating of the hull's extent reaches out
      // beyond the hull.
      Vec3 olo = op.box_lo, ohi = op.box_hi;
      Vec3 clo_all = Vec3::Constant(std::numeric_limits<double>::infinity()), chi_all = -clo_all;
      for (auto k : op.reaches) {
        Vec3 clo, chi;
        model.compartments[k].cutter.BoundingBox(&clo, &chi);
        clo_all = clo_all.cwiseMin(clo);
        chi_all = chi_all.cwiseMax(chi);
      }
      // Across the shell means along the opening's thinnest extent (y for a SOLAS side damage).
      const double size = (hi - lo).norm(), reach = model.shell_thickness_m + 1e-6 * size;
      int across = 1;
      if (!spec.solas_position_x_m) {
        const Vec3 ext = op.box_hi - op.box_lo;
        ext.minCoeff(&across);
      }
      const bool low_side = op.box_lo[across] <= lo[across] + reach, high_side = op.box_hi[across] >= hi[across] - reach;
      if (clo_all[across] <= lo[across] + reach) clo_all[across] = lo[across] - 0.01 * size;
      if (chi_all[across] >= hi[across] - reach) chi_all[across] = hi[across] + 0.01 * size;
      olo = olo.cwiseMax(clo_all);
      ohi = ohi.cwiseMin(chi_all);
      // An opening drawn on the shell (flat across it) goes through the plating into the space.
      const double through = model.shell_thickness_m + 1e-3 * size;
      if (low_side) ohi[across] = std::max(ohi[across], std::min(chi_all[across], lo[across] + through));
      if (high_side) olo[across] = std::min(olo[across], std::max(clo_all[across], hi[across] - through));
      if ((ohi - olo).minCoeff() > 0) op.cutter = meshtool::GenerateBox(olo, ohi, 1, 1, 1);
    }
    model.openings.push_back(std::move(op));
  }

  // Flooded: reached by a shell opening, then everything connected (connected_to, internal openings).
  std::vector<std::vector<std::size_t>> adj(model.compartments.size());
  for (std::size_t i = 0; i < model.compartments.size(); ++i) adj[i] = model.compartments[i].connected;
  for (const auto& op : model.openings)
    if (op.kind == "internal")
      for (auto a : op.reaches)
        for (auto b : op.reaches)
          if (a != b) adj[a].push_back(b);
  std::vector<std::size_t> stack;
  // Shell openings flood what they reach; a deck opening is a down-flooding point (it floods only
  // when immersed, which the GZ curve's down-flooding angle reports), an internal one only connects.
  for (const auto& op : model.openings)
    if (op.kind == "shell")
      for (auto k : op.reaches) stack.push_back(k);
  while (!stack.empty()) {
    const auto k = stack.back();
    stack.pop_back();
    if (model.compartments[k].flooded) continue;
    model.compartments[k].flooded = true;
    for (auto n : adj[k]) stack.push_back(n);
  }
  return model;
}

std::vector<meshtool::HydrostaticsOptions::LostSpace> LostSpaces(const DamageModel& model) {
  std::vector<meshtool::HydrostaticsOptions::LostSpace> out;
  for (const auto& c : model.compartments)
    if (c.flooded) out.push_back({&c.mesh, c.permeability});
  return out;
}

AddedWeightResult SolveAddedWeight(const Mesh& hull, const DamageModel& model, const meshtool::HydrostaticsOptions& intact,
                                   const meshtool::FloatingPosition& start) {
  if (!intact.mass_kg) throw InputError("the added-weight method needs the ship's mass");
  AddedWeightResult out;
  meshtool::FloatingPosition pos = start;
  meshtool::EquilibriumOptions eo;
  for (int it = 0; it < 500; ++it) {
    // Floodwater below the sea level at the current position, in every flooded compartment.
    double water = 0.0;
    Vec3 moment = Vec3::Zero();
    for (const auto& c : model.compartments) {
      if (!c.flooded) continue;
      meshtool::HydrostaticsOptions wo = intact;
      wo.lost_spaces.clear();
      wo.open_edge_points_m.clear();
      wo.mass_kg.reset();
      try {
        const auto h = meshtool::ComputeHydrostatics(c.mesh, pos, wo);
        water += c.permeability * intact.rho_kg_m3 * h.volume_m3;
        moment += c.permeability * intact.rho_kg_m3 * h.volume_m3 * h.centre_of_buoyancy_m;
      } catch (const core::NumericalError&) {
        // The compartment is clear of the water at this position: no floodwater.
      }
    }
    meshtool::HydrostaticsOptions o = intact;
    o.lost_spaces.clear();
    const double m = *intact.mass_kg;
    o.mass_kg = m + water;
    o.cog_m = (m * intact.cog_m + moment) / (m + water);
    out.equilibrium = meshtool::SolveEquilibrium(hull, o, pos, eo);
    out.floodwater_kg = water;
    out.floodwater_centre_m = water > 0 ? Vec3(moment / water) : Vec3::Zero();
    out.iterations = it + 1;
    const auto& p = out.equilibrium.position;
    const double change = std::abs(p.z_m - pos.z_m) + 10.0 * (std::abs(p.heel_rad - pos.heel_rad) + std::abs(p.trim_rad - pos.trim_rad));
    pos = p;
    eo.trust_start = true;
    if (change < 1e-12) return out;
  }
  throw core::NumericalError("added-weight method: the floating position did not settle in 500 iterations");
}

SurvivalFactor SolasSurvivalFactor(const meshtool::GzCurve& damaged, double theta_e, const std::string& ship_type, double gm_m) {
  if (ship_type != "passenger" && ship_type != "cargo")
    throw InputError("SOLAS survival factor: ship type \"" + ship_type + "\" is neither \"passenger\" nor \"cargo\"");
  SurvivalFactor f;
  f.ship_type = ship_type;
  f.gm_m = gm_m;
  f.equilibrium_heel_deg = core::RadToDeg(std::abs(theta_e));
  f.equilibrium_heel_signed_deg = core::RadToDeg(theta_e);
  // Positive range from the equilibrium heel to where GZ turns negative (or down-flooding),
  // on the side the ship heels to; GZ max over that range. Angles and GZ mirrored to that side.
  const double sign = theta_e < 0 ? -1.0 : 1.0;
  std::vector<std::pair<double, double>> pts;
  for (const auto& p : damaged.points)
    if (p.converged && sign * p.heel_rad >= sign * theta_e - 1e-12) pts.push_back({sign * p.heel_rad, sign * p.gz_m});
  std::sort(pts.begin(), pts.end());
  double end = sign * theta_e;
  f.range_end = "end of the curve";
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    if (pts[i].second >= 0 && pts[i + 1].second < 0) {
      end = pts[i].first + (pts[i + 1].first - pts[i].first) * pts[i].second / (pts[i].second - pts[i + 1].second);
      f.range_end = "GZ vanishes";
      break;
    }
    end = pts[i + 1].first;
  }
  if (const auto& side = sign > 0 ? damaged.criteria.downflooding_angle_rad : damaged.criteria.downflooding_angle_negative_rad) {
    // The down-flooding angle on this side, mirrored as the points are.
    const double df = sign * *side;
    if (df <= sign * theta_e) {
      end = sign * theta_e;  // immersed at the equilibrium already: no range
      f.range_end = "down-flooding point under water at equilibrium";
    } else if (df < end) {
      end = df;
      f.range_end = "down-flooding";
    }
  }
  // GZ max inside [theta_e, end], the end point interpolated.
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (pts[i].first <= end + 1e-12) f.gz_max_m = std::max(f.gz_max_m, pts[i].second);
    if (i + 1 < pts.size() && pts[i].first < end && pts[i + 1].first > end) {
      const double t = (end - pts[i].first) / (pts[i + 1].first - pts[i].first);
      f.gz_max_m = std::max(f.gz_max_m, pts[i].second + t * (pts[i + 1].second - pts[i].second));
    }
  }
  f.range_deg = std::max(0.0, core::RadToDeg(end - sign * theta_e));
  f.range_end_deg = core::RadToDeg(sign * end);
  const bool passenger = ship_type == "passenger";
  f.theta_min_deg = passenger ? 7.0 : 25.0;
  f.theta_max_deg = passenger ? 15.0 : 30.0;
  const double tmin = f.theta_min_deg, tmax = f.theta_max_deg;
  f.k = f.equilibrium_heel_deg <= tmin ? 1.0 : f.equilibrium_heel_deg >= tmax ? 0.0 : std::sqrt((tmax - f.equilibrium_heel_deg) / (tmax - tmin));
  const double gz = std::clamp(f.gz_max_m, 0.0, 0.12), range = std::clamp(f.range_deg, 0.0, 16.0);
  f.s = f.k * std::pow((gz / 0.12) * (range / 16.0), 0.25);
  return f;
}

Mesh ReshapeHull(const Mesh& hull, const DamageModel& model) {
  // The flooded spaces as one solid, then the hull minus it.
  std::vector<const Compartment*> flooded;
  for (const auto& c : model.compartments)
    if (c.flooded) flooded.push_back(&c);
  if (flooded.empty()) throw InputError("no compartment is open to the sea: nothing to reshape");
  Mesh space = flooded.front()->cutter;
  for (std::size_t i = 1; i < flooded.size(); ++i)
    space = Boolean(space, flooded[i]->cutter, BooleanOp::kUnion, "flooded space '" + flooded[i]->name + "'");
  for (const auto& op : model.openings)
    if (!op.cutter.panels.empty()) space = Boolean(space, op.cutter, BooleanOp::kUnion, "opening '" + op.name + "'");
  Mesh out = Boolean(hull, space, BooleanOp::kDifference, "reshaped hull");
  // The exact result rounded to doubles can leave a sliver whose corners coincide, and beside it
  // two copies of a vertex closer than 1e-6 of the hull's size (a compartment face meeting a
  // curved shell at a grazing angle): dropped and merged, the surface stays closed.
  meshtool::RepairOptions tidy;
  tidy.orient = false;
  meshtool::RepairMesh(out, tidy);
  // Tags: a panel whose fluid side (a small step along its normal) is inside the flooded space is
  // a compartment wall; the others are shell (deck when facing up at the top). Shell panels that
  // share a vertex with a wall panel form the opening rim.
  Vec3 lo, hi;
  hull.BoundingBox(&lo, &hi);
  const double eps = 1e-6 * (hi - lo).norm();
  out.tags.assign(out.num_panels(), kTagShell);
  std::vector<std::uint8_t> wall_vertex(out.num_vertices(), 0);
  for (std::size_t i = 0; i < out.num_panels(); ++i) {
    const auto g = out.Geometry(i);
    if (meshtool::WindingNumber(space, g.centroid + eps * g.normal) > 0.5) {
      out.tags[i] = kTagCompartmentWall;
      for (int k = 0; k < 3; ++k) wall_vertex[static_cast<std::size_t>(out.panels[i].v[k])] = 1;
    } else if (g.normal.z() > 0.9 && g.centroid.z() > hi.z() - eps) {
      out.tags[i] = kTagDeck;
    }
  }
  for (std::size_t i = 0; i < out.num_panels(); ++i) {
    if (out.tags[i] == kTagCompartmentWall) continue;
    for (int k = 0; k < 3; ++k)
      if (wall_vertex[static_cast<std::size_t>(out.panels[i].v[k])]) out.tags[i] = kTagOpeningRim;
  }
  return out;
}

ThinReshapedHull ReshapeHullThin(const Mesh& hull, const DamageModel& model) {
  std::vector<const Compartment*> flooded;
  for (const auto& c : model.compartments)
    if (c.flooded) flooded.push_back(&c);
  if (flooded.empty()) throw InputError("no compartment is open to the sea: nothing to reshape");
  Vec3 lo, hi;
  hull.BoundingBox(&lo, &hi);
  const double size = (hi - lo).norm(), reach = model.shell_thickness_m + 1e-6 * size;
  // A box cutter's faces kept inside the plating (within the shell thickness of the hull's extent)
  // go out beyond the hull, as with zero thickness: the space then reaches the hull's surface,
  // whose panels inside it become the plating. A compartment given by a mesh is its own cutter.
  auto widened = [&](const Mesh& cutter) {
    if (cutter.num_vertices() != 8 || cutter.num_panels() != 6) return cutter;
    Vec3 clo, chi;
    cutter.BoundingBox(&clo, &chi);
    for (int k = 0; k < 3; ++k) {
      if (clo[k] <= lo[k] + reach) clo[k] = lo[k] - 0.01 * size;
      if (chi[k] >= hi[k] - reach) chi[k] = hi[k] + 0.01 * size;
    }
    return meshtool::GenerateBox(clo, chi, 1, 1, 1);
  };
  Mesh space = widened(flooded.front()->cutter);
  for (std::size_t i = 1; i < flooded.size(); ++i)
    space = Boolean(space, widened(flooded[i]->cutter), BooleanOp::kUnion, "flooded space '" + flooded[i]->name + "'");
  ThinReshapedHull out;
  out.body = Boolean(hull, space, BooleanOp::kDifference, "reshaped hull");
  const double eps = 1e-6 * size;
  out.body.tags.assign(out.body.num_panels(), kTagShell);
  for (std::size_t i = 0; i < out.body.num_panels(); ++i) {
    const auto g = out.body.Geometry(i);
    if (meshtool::WindingNumber(space, g.centroid + eps * g.normal) > 0.5) out.body.tags[i] = kTagCompartmentWall;
    else if (g.normal.z() > 0.9 && g.centroid.z() > hi.z() - eps) out.body.tags[i] = kTagDeck;
  }
  // The spaces' solid within the hull, less the openings; its faces on the hull's surface (a step
  // out along the normal leaves the hull) are the plating.
  Mesh inside = Boolean(hull, space, BooleanOp::kIntersection, "flooded space within the hull");
  for (const auto& op : model.openings)
    if (!op.cutter.panels.empty()) inside = Boolean(inside, op.cutter, BooleanOp::kDifference, "opening '" + op.name + "'");
  out.plating.vertices = inside.vertices;
  for (std::size_t i = 0; i < inside.num_panels(); ++i) {
    const auto g = inside.Geometry(i);
    if (meshtool::WindingNumber(hull, g.centroid + eps * g.normal) < 0.5) out.plating.panels.push_back(inside.panels[i]);
  }
  core::MergeVertices(out.plating, 0.0);  // drops the unused vertices
  out.plating.tags.assign(out.plating.num_panels(), kTagShell);
  return out;
}

}  // namespace breach::hrm
