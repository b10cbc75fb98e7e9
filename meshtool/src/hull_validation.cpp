// Is a mesh fit for hydrostatics, and a loading condition for this hull (closed or open hull, CG inside).
#include "breach/meshtool/hydrostatics.h"

#include <cmath>

#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/meshtool/check.h"
#include "topology.h"

namespace breach::meshtool {

using core::InputError;
using core::Mesh;
using core::Vec3;

HullInfo ValidateHullForHydrostatics(const Mesh& hull, const std::string& name, bool open_deck) {
  const auto report = CheckMesh(hull);
  HullInfo info;
  Vec3 lo, hi;
  hull.BoundingBox(&lo, &hi);
  info.baseline_z_m = lo.z();
  for (const auto& f : report.findings) {
    if (f.severity != Severity::kError) continue;
    if (f.code == "boundary_edges" && open_deck) {
      info.kind = HullKind::kOpenDeck;
      continue;
    }
    if (f.code == "boundary_edges")
      throw InputError("the hull is not closed: " + f.message +
                       ". Hydrostatics needs a closed hull, or a wetted surface that ends at one waterline; "
                       "close the deck or run 'breach mesh check' for the edges",
                       {name, 0, 0, -1});
    throw InputError("the hull mesh is not valid for hydrostatics: [" + f.code + "] " + f.message +
                         " (see 'breach mesh check', 'breach mesh repair')",
                     {name, 0, 0, -1});
  }
  // A flat open deck and a waterline cut look alike (one horizontal boundary at the top): the
  // user's declaration decides.
  if (open_deck && report.stats.boundary_edges > 0) info.kind = HullKind::kOpenDeck;
  if (info.kind == HullKind::kOpenDeck) {
    // Every vertex on a boundary edge (an edge used by one panel) is a point of the open edge.
    const auto edges = detail::BuildEdgeMap(hull);
    std::vector<std::uint8_t> on_edge(hull.num_vertices(), 0);
    for (std::size_t e = 0; e < edges.num_edges(); ++e)
      if (edges.group_size(e) == 1) {
        const auto key = edges.use(e, 0).key;
        on_edge[static_cast<std::size_t>(detail::EdgeMap::First(key))] = 1;
        on_edge[static_cast<std::size_t>(detail::EdgeMap::Second(key))] = 1;
      }
    for (std::size_t v = 0; v < on_edge.size(); ++v)
      if (on_edge[v]) info.open_edge_points_m.push_back(hull.vertices[v]);
  } else if (report.stats.open_at_waterline) {
    info.kind = HullKind::kWaterlineCut;
    info.waterline_z_m = report.stats.waterline_z;
  } else {
    info.total_volume_m3 = core::Integrate(hull).volume[0];
  }
  return info;
}

double WindingNumber(const Mesh& hull, const Vec3& x) {
  // Sum of the solid angles of the triangles seen from x (Van Oosterom & Strackee 1983), / 4 pi.
  double omega = 0.0;
  auto tri = [&](const Vec3& a0, const Vec3& b0, const Vec3& c0) {
    const Vec3 a = a0 - x, b = b0 - x, c = c0 - x;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    omega += 2.0 * std::atan2(num, den);
  };
  for (const auto& p : hull.panels) {
    tri(hull.vertex(p, 0), hull.vertex(p, 1), hull.vertex(p, 2));
    if (!p.is_triangle()) tri(hull.vertex(p, 0), hull.vertex(p, 2), hull.vertex(p, 3));
  }
  return omega / (4.0 * core::kPi);
}

void ValidateLoadingCondition(const Mesh& hull, const HullInfo& info, const HydrostaticsOptions& o, const std::string& name) {
  if (!o.mass_kg) return;
  if (info.kind != HullKind::kClosed) return;
  const double v0 = *o.mass_kg / o.rho_kg_m3;
  if (v0 > info.total_volume_m3)
    throw InputError("the ship sinks: its displacement " + std::to_string(v0) + " m^3 (" + std::to_string(*o.mass_kg / 1000.0) +
                         " t) exceeds the hull's total volume " + std::to_string(info.total_volume_m3) +
                         " m^3; reserve buoyancy " + std::to_string(info.total_volume_m3 - v0) + " m^3",
                     {name, 0, 0, -1});
  if (!o.cog_m.allFinite())
    throw InputError("the centre of gravity must be finite, found (" + std::to_string(o.cog_m.x()) + ", " +
                         std::to_string(o.cog_m.y()) + ", " + std::to_string(o.cog_m.z()) + ") m",
                     {name, 0, 0, -1});
  // Above the deck is legitimate (deck cargo, a high KG); outside the hull's plan or below its
  // keel is a centre of gravity given in another frame.
  Vec3 lo, hi;
  hull.BoundingBox(&lo, &hi);
  const Vec3& g = o.cog_m;
  const bool in_plan = g.x() >= lo.x() && g.x() <= hi.x() && g.y() >= lo.y() && g.y() <= hi.y();
  if (!in_plan || g.z() < lo.z())
    throw InputError("the centre of gravity (" + std::to_string(g.x()) + ", " + std::to_string(g.y()) + ", " +
                         std::to_string(g.z()) + ") m lies outside the hull (x " + std::to_string(lo.x()) + " to " +
                         std::to_string(hi.x()) + ", y " + std::to_string(lo.y()) + " to " + std::to_string(hi.y()) +
                         " m, keel at z = " + std::to_string(lo.z()) +
                         " m; above the deck is allowed): check its frame (docs/conventions.md)",
                     {name, 0, 0, -1});
}


}  // namespace breach::meshtool
