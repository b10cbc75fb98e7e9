// The only translation unit that includes CGAL (80-100 s to compile; keep it alone).
#include "breach/hrm/boolean.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include "breach/core/error.h"

namespace breach::hrm {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

SurfaceMesh ToCgal(const core::Mesh& m, const std::string& what) {
  SurfaceMesh out;
  std::vector<SurfaceMesh::Vertex_index> v;
  v.reserve(m.num_vertices());
  for (const auto& x : m.vertices) v.push_back(out.add_vertex(Kernel::Point_3(x.x(), x.y(), x.z())));
  auto tri = [&](std::int32_t a, std::int32_t b, std::int32_t c) {
    if (out.add_face(v[static_cast<std::size_t>(a)], v[static_cast<std::size_t>(b)], v[static_cast<std::size_t>(c)]) ==
        SurfaceMesh::null_face())
      throw core::InputError(what + ": the mesh is not a manifold surface (a panel cannot be added)");
  };
  for (const auto& p : m.panels) {
    tri(p.v[0], p.v[1], p.v[2]);
    if (!p.is_triangle()) tri(p.v[0], p.v[2], p.v[3]);
  }
  if (!CGAL::is_closed(out)) throw core::InputError(what + ": the mesh is not closed");
  if (PMP::does_self_intersect(out)) throw core::InputError(what + ": the mesh intersects itself");
  if (!PMP::is_outward_oriented(out)) throw core::InputError(what + ": the normals point inward (run 'breach mesh repair')");
  return out;
}

core::Mesh FromCgal(const SurfaceMesh& s) {
  core::Mesh m;
  std::vector<std::int32_t> index(s.number_of_vertices() + s.number_of_removed_vertices(), -1);
  for (auto vi : s.vertices()) {
    index[vi.idx()] = static_cast<std::int32_t>(m.vertices.size());
    const auto& p = s.point(vi);
    m.vertices.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }
  for (auto f : s.faces()) {
    std::array<std::int32_t, 3> t{};
    int k = 0;
    for (auto vi : CGAL::vertices_around_face(s.halfedge(f), s)) {
      if (k < 3) t[static_cast<std::size_t>(k)] = index[vi.idx()];
      ++k;
    }
    if (k == 3) m.panels.push_back(core::Panel::Triangle(t[0], t[1], t[2]));
  }
  return m;
}

}  // namespace

core::Mesh Boolean(const core::Mesh& a, const core::Mesh& b, BooleanOp op, const std::string& what) {
  SurfaceMesh sa = ToCgal(a, what + " (first operand)");
  SurfaceMesh sb = ToCgal(b, what + " (second operand)");
  SurfaceMesh out;
  bool ok = false;
  switch (op) {
    case BooleanOp::kUnion: ok = PMP::corefine_and_compute_union(sa, sb, out); break;
    case BooleanOp::kIntersection: ok = PMP::corefine_and_compute_intersection(sa, sb, out); break;
    case BooleanOp::kDifference: ok = PMP::corefine_and_compute_difference(sa, sb, out); break;
  }
  if (!ok) throw core::NumericalError(what + ": CGAL could not build a manifold result (the operands touch along edges or faces in a degenerate way)");
  core::Mesh m = FromCgal(out);
  // CGAL's inexact constructions can leave distinct vertices a few ulps apart: merge them.
  core::Vec3 lo, hi;
  m.BoundingBox(&lo, &hi);
  core::MergeVertices(m, 1e-10 * (hi - lo).norm());
  // The same operands do not always come out numbered alike (seen on a ro-ro's reshaped hull: one
  // call in a hundred renumbered 14 vertices and 179 panels): the geometry's own order instead.
  core::SortCanonically(m);
  return m;
}

}  // namespace breach::hrm
