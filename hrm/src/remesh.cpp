// Isotropic remeshing for the panel method (CGAL; its own translation unit, 100-200 s to compile).
#include "breach/hrm/remesh.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <cstdio>
#include <iterator>
#include <utility>
#include <string>
#include <vector>

#include "breach/core/error.h"
#include "breach/core/format.h"

namespace breach::hrm {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

// Rounded to the nearest multiple of kQuantum (zero stays zero: the waterline keeps z = 0).
core::Vec3 QuantisedPoint(const core::Vec3& x) {
  core::Vec3 q;
  for (int k = 0; k < 3; ++k) q[k] = std::nearbyint(x[k] / kRemeshQuantumM) * kRemeshQuantumM;
  return q;
}

bool Inside(const RemeshRegion& r, const core::Vec3& x) {
  return x.x() >= r.lo.x() && x.x() <= r.hi.x() && x.y() >= r.lo.y() && x.y() <= r.hi.y() && x.z() >= r.lo.z() && x.z() <= r.hi.z();
}

// Two skins of one wall kept by the remesher closer than a tenth of the panel size: panels whose
// normals are opposite within 5 deg, each facing the other (its centroid in front of the other
// panel and over it) across less than `max_gap`. A wedge's faces meet at a larger angle; the
// double bottom a panel or so thick is only a warning of the mesh check. Returns the closest
// gap and where (infinite gap: none).
struct ThinWall {
  double gap = std::numeric_limits<double>::infinity();
  core::Vec3 at = core::Vec3::Zero();
  std::size_t panels = 0;
};

ThinWall FindThinWall(const core::Mesh& m, double max_gap, double cell) {
  ThinWall out;
  std::vector<core::PanelGeometry> geo(m.num_panels());
  for (std::size_t i = 0; i < m.num_panels(); ++i) geo[i] = m.Geometry(i);
  auto key = [&](const core::Vec3& c) {
    return std::array<long, 3>{static_cast<long>(std::floor(c.x() / cell)), static_cast<long>(std::floor(c.y() / cell)), static_cast<long>(std::floor(c.z() / cell))};
  };
  std::map<std::array<long, 3>, std::vector<std::size_t>> grid;
  for (std::size_t i = 0; i < geo.size(); ++i)
    if (geo[i].area > 0.0) grid[key(geo[i].centroid)].push_back(i);
  const double parallel = std::cos(5.0 * 3.14159265358979323846 / 180.0);
  for (std::size_t i = 0; i < geo.size(); ++i) {
    const auto& gi = geo[i];
    if (!(gi.area > 0.0)) continue;
    const auto c = key(gi.centroid);
    bool found = false;
    for (long dx = -1; dx <= 1 && !found; ++dx)
      for (long dy = -1; dy <= 1 && !found; ++dy)
        for (long dz = -1; dz <= 1 && !found; ++dz) {
          const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (std::size_t j : it->second) {
            const auto& gj = geo[j];
            if (j == i || gi.normal.dot(gj.normal) > -parallel) continue;
            const core::Vec3 d = gj.centroid - gi.centroid;
            const double gap = std::abs(gi.normal.dot(d));
            if (gap >= max_gap || (d - gi.normal.dot(d) * gi.normal).norm() > 0.5 * std::max(gi.diameter, gj.diameter)) continue;
            found = true;
            if (gap < out.gap) {
              out.gap = gap;
              out.at = gi.centroid;
            }
            break;
          }
        }
    if (found) ++out.panels;
  }
  return out;
}

}  // namespace

core::Mesh RemeshForPanels(const core::Mesh& m, double target, const std::string& what, double sharp_angle_deg, std::size_t max_panels,
                           const std::vector<RemeshRegion>& finer) {
  if (!(target > 0.0) || !std::isfinite(target))
    throw core::InputError(what + ": the remeshing panel size must be positive and finite (got " + std::to_string(target) + " m)");
  if (m.num_panels() == 0) return m;
  // The panel count the target gives, estimated before remeshing: area / (sqrt(3)/4 target^2).
  double estimate = 0.0;
  for (std::size_t i = 0; i < m.num_panels(); ++i) {
    const auto g = m.Geometry(i);
    double t = target;
    for (const auto& r : finer) {
      if (!(r.target_edge_m > 0.0) || !std::isfinite(r.target_edge_m))
        throw core::InputError(what + ": a refined region's panel size must be positive and finite (got " + std::to_string(r.target_edge_m) + " m)");
      if (Inside(r, g.centroid)) t = std::min(t, r.target_edge_m);
    }
    estimate += g.area / (0.4330127 * t * t);
  }
  if (estimate > static_cast<double>(max_panels))
    throw core::InputError(what + ": remeshing to " + std::to_string(target) + " m panels would give about " + std::to_string(static_cast<long long>(estimate)) +
                           " panels, more than the cap of " + std::to_string(max_panels) + " (raise --max-panels or the panel size)");
  // The remesher's choices (which edge to split, collapse or flip) are discontinuous in its input:
  // a change of two units in the last place of the coordinates changes a ro-ro's 1691 panels into
  // 1671-1685 (tests/test_bem_damaged.cpp). Such changes come from the machine (libm's and
  // OpenBLAS's code paths differ between processors), so the input is first rounded to a grid of
  // kQuantum: the same panels from the same geometry on every machine. Its order follows too (so
  // do the remesher's): it is put in the geometry's own order first (core::SortCanonically), since
  // the producers of our meshes (CGAL's corefinement) do not always number the same result alike.
  core::Mesh input = m;
  for (auto& x : input.vertices) x = QuantisedPoint(x);
  core::SortCanonically(input);
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> v;
  v.reserve(input.num_vertices());
  for (const auto& q : input.vertices) v.push_back(sm.add_vertex(Kernel::Point_3(q.x(), q.y(), q.z())));
  auto tri = [&](std::int32_t a, std::int32_t b, std::int32_t c) {
    if (sm.add_face(v[static_cast<std::size_t>(a)], v[static_cast<std::size_t>(b)], v[static_cast<std::size_t>(c)]) == SurfaceMesh::null_face())
      throw core::InputError(what + ": the mesh is not a manifold surface (a panel cannot be added for remeshing)");
  };
  for (const auto& p : input.panels) {
    tri(p.v[0], p.v[1], p.v[2]);
    if (!p.is_triangle()) tri(p.v[0], p.v[2], p.v[3]);
  }
  // Isolated vertices (unused by panels) would stay in the output: drop them first.
  for (auto vi : sm.vertices())
    if (sm.is_isolated(vi)) sm.remove_vertex(vi);
  sm.collect_garbage();
  auto ecm = sm.add_property_map<SurfaceMesh::Edge_index, bool>("e:constrained", false).first;
  auto vcm = sm.add_property_map<SurfaceMesh::Vertex_index, bool>("v:constrained", false).first;
  PMP::detect_sharp_edges(sm, sharp_angle_deg, ecm);
  for (auto e : sm.edges())
    if (sm.is_border(e)) put(ecm, e, true);
  // Corners: where the constrained polylines end, branch or turn sharply, nothing moves.
  for (auto vi : sm.vertices()) {
    int count = 0;
    std::vector<Kernel::Vector_3> dirs;
    for (auto h : CGAL::halfedges_around_target(sm.halfedge(vi), sm))
      if (get(ecm, sm.edge(h))) {
        ++count;
        dirs.push_back(sm.point(sm.source(h)) - sm.point(vi));
      }
    bool corner = count != 0 && count != 2;
    if (count == 2) {
      const double c = dirs[0] * dirs[1] / std::sqrt(dirs[0].squared_length() * dirs[1].squared_length());
      corner = c > -std::cos(sharp_angle_deg * 3.14159265358979323846 / 180.0);  // a turn of more than the sharp angle
    }
    if (corner) put(vcm, vi, true);
  }
  // Three passes over `patch` to edges near `edge`, the constraints kept as above.
  auto remesh = [&](const auto& patch, double edge) {
    PMP::isotropic_remeshing(patch, edge, sm,
                             CGAL::parameters::number_of_iterations(3)
                                 .edge_is_constrained_map(ecm)
                                 .vertex_is_constrained_map(vcm)
                                 .protect_constraints(false)
                                 .relax_constraints(true)
                                 .number_of_relaxation_steps(2));
    sm.collect_garbage();
  };
  auto centroid = [&](SurfaceMesh::Face_index f) {
    Kernel::Vector_3 c(0, 0, 0);
    for (auto vi : CGAL::vertices_around_face(sm.halfedge(f), sm)) c = c + (sm.point(vi) - CGAL::ORIGIN);
    c = c / 3.0;
    return core::Vec3(c.x(), c.y(), c.z());
  };
  remesh(faces(sm), target);
  for (RemeshRegion r : finer) {
    if (!(r.target_edge_m < target)) continue;
    r.lo = QuantisedPoint(r.lo);
    r.hi = QuantisedPoint(r.hi);
    std::vector<SurfaceMesh::Face_index> patch;
    for (auto f : sm.faces())
      if (Inside(r, centroid(f))) patch.push_back(f);
    if (!patch.empty()) remesh(patch, r.target_edge_m);
  }
  // A wall or a double bottom thinner than the panels: the remesher's vertices, projected back on
  // the surface, land on the wall's other skin and the two cross. Refuse it, with a place.
  std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> crossing;
  PMP::self_intersections(faces(sm), sm, std::back_inserter(crossing));
  if (!crossing.empty()) {
    const core::Vec3 c = centroid(crossing.front().first);
    char where[96];
    std::snprintf(where, sizeof where, "(%.3g, %.3g, %.3g) m", c.x(), c.y(), c.z());
    throw core::InputError(what + ": remeshed to " + core::FormatNumber(target) + " m panels" + (finer.empty() ? "" : " (finer near the damage)") +
                           ", the surface crosses itself in " + std::to_string(crossing.size()) + " pairs of panels, the first near " + where +
                           ": a wall or a double bottom thinner than the remesher can keep at this size. Give smaller panels there, or "
                           "move the compartment's boundary onto the shell (it is then plating, modelled as a thin wall) or clear of it");
  }
  core::Mesh out;
  std::vector<std::int32_t> index(sm.number_of_vertices(), -1);
  for (auto vi : sm.vertices()) {
    index[vi.idx()] = static_cast<std::int32_t>(out.vertices.size());
    const auto& p = sm.point(vi);
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : sm.faces()) {
    std::array<std::int32_t, 3> t{};
    int k = 0;
    for (auto vi : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (k < 3) t[static_cast<std::size_t>(k)] = index[vi.idx()];
      ++k;
    }
    if (k == 3) out.panels.push_back(core::Panel::Triangle(t[0], t[1], t[2]));
  }
  double smallest = target;
  for (const auto& r : finer) smallest = std::min(smallest, r.target_edge_m);
  const ThinWall wall = FindThinWall(out, 0.1 * smallest, 2.0 * target);
  if (wall.panels > 0) {
    char where[160];
    std::snprintf(where, sizeof where, "%zu panels face the other skin of their wall, %.3g m away at the closest (near (%.3g, %.3g, %.3g) m)", wall.panels, wall.gap,
                  wall.at.x(), wall.at.y(), wall.at.z());
    throw core::InputError(what + ": remeshed to " + core::FormatNumber(smallest) + " m panels, " + where +
                           ": a wall thinner than the remesher can keep at this size (constant panels need to be smaller than the gap). "
                           "Move the compartment's boundary onto the shell (it is then plating, a thin wall of the panel method) or clear of "
                           "it, or give panels smaller than the gap there");
  }
  return out;
}

}  // namespace breach::hrm
