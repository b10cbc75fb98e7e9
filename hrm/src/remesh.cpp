// Isotropic remeshing for the panel method (CGAL; its own translation unit, 100-200 s to compile).
#include "breach/hrm/remesh.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <string>
#include <vector>

#include "breach/core/error.h"

namespace breach::hrm {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

}  // namespace

core::Mesh RemeshForPanels(const core::Mesh& m, double target, const std::string& what, double sharp_angle_deg, std::size_t max_panels) {
  if (!(target > 0.0) || !std::isfinite(target))
    throw core::InputError(what + ": the remeshing panel size must be positive and finite (got " + std::to_string(target) + " m)");
  if (m.num_panels() == 0) return m;
  // The panel count the target gives, estimated before remeshing: area / (sqrt(3)/4 target^2).
  double area = 0.0;
  for (std::size_t i = 0; i < m.num_panels(); ++i) area += m.Geometry(i).area;
  const double estimate = area / (0.4330127 * target * target);
  if (estimate > static_cast<double>(max_panels))
    throw core::InputError(what + ": remeshing to " + std::to_string(target) + " m panels would give about " + std::to_string(static_cast<long long>(estimate)) +
                           " panels, more than the cap of " + std::to_string(max_panels) + " (raise --max-panels or the panel size)");
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> v;
  v.reserve(m.num_vertices());
  for (const auto& x : m.vertices) v.push_back(sm.add_vertex(Kernel::Point_3(x.x(), x.y(), x.z())));
  auto tri = [&](std::int32_t a, std::int32_t b, std::int32_t c) {
    if (sm.add_face(v[static_cast<std::size_t>(a)], v[static_cast<std::size_t>(b)], v[static_cast<std::size_t>(c)]) == SurfaceMesh::null_face())
      throw core::InputError(what + ": the mesh is not a manifold surface (a panel cannot be added for remeshing)");
  };
  for (const auto& p : m.panels) {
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
  PMP::isotropic_remeshing(faces(sm), target, sm,
                           CGAL::parameters::number_of_iterations(3)
                               .edge_is_constrained_map(ecm)
                               .vertex_is_constrained_map(vcm)
                               .protect_constraints(false)
                               .relax_constraints(true)
                               .number_of_relaxation_steps(2));
  sm.collect_garbage();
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
  return out;
}

}  // namespace breach::hrm
