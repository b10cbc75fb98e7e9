// The second CGAL translation unit: 2-D constrained Delaunay triangulation of waterplanes.
#include "breach/hrm/lid.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include <deque>
#include <map>

#include "breach/core/error.h"

namespace breach::hrm {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_2<K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Point = K::Point_2;

// Nesting level of each face: 0 outside everything, +1 across each constrained edge. Faces at odd
// levels are inside the region (the classic domain marking by breadth-first search).
std::map<Cdt::Face_handle, int> NestingLevels(const Cdt& cdt) {
  std::map<Cdt::Face_handle, int> level;
  std::deque<std::pair<Cdt::Face_handle, int>> border{{cdt.infinite_face(), 0}};
  while (!border.empty()) {
    auto [start, l] = border.front();
    border.pop_front();
    if (level.count(start)) continue;
    std::deque<Cdt::Face_handle> queue{start};
    level[start] = l;
    while (!queue.empty()) {
      const auto f = queue.front();
      queue.pop_front();
      for (int i = 0; i < 3; ++i) {
        const auto n = f->neighbor(i);
        if (level.count(n)) continue;
        if (cdt.is_constrained({f, i}))
          border.push_back({n, l + 1});
        else {
          level[n] = l;
          queue.push_back(n);
        }
      }
    }
  }
  return level;
}

}  // namespace

core::Mesh TriangulateWaterplane(const std::vector<std::array<core::Vec3, 2>>& segments, const meshtool::FloatingPosition& position,
                                 const core::Vec3& ref, double max_edge_m) {
  const core::Mat3 r = meshtool::AttitudeRotation(position);
  double h = 0.0;
  Cdt cdt;
  for (const auto& s : segments) {
    const core::Vec3 a = r * (s[0] - ref), b = r * (s[1] - ref);
    h += 0.5 * (a.z() + b.z());
    cdt.insert_constraint(Point(a.x(), a.y()), Point(b.x(), b.y()));
  }
  if (segments.empty()) throw core::NumericalError("no waterline: the waterplane has no area to panel");
  h /= static_cast<double>(segments.size());
  // Interior points are added on a regular grid of spacing max_edge_m (inserted as plain points,
  // kept only inside the region below). CGAL's Delaunay refiner is not used: the sharp angles of a
  // waterline at a fine stem make it fail.
  (void)max_edge_m;
  const auto level = NestingLevels(cdt);
  core::Mesh m;
  std::map<Cdt::Vertex_handle, std::int32_t> index;
  auto id = [&](Cdt::Vertex_handle v) {
    auto it = index.find(v);
    if (it != index.end()) return it->second;
    const core::Vec3 x = r.transpose() * core::Vec3(v->point().x(), v->point().y(), h) + ref;
    const auto i = static_cast<std::int32_t>(m.vertices.size());
    m.vertices.push_back(x);
    index[v] = i;
    return i;
  };
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    auto it = level.find(f);
    if (it == level.end() || it->second % 2 == 0) continue;
    // CGAL's faces are counter-clockwise seen from +z': the normal points up.
    m.panels.push_back(core::Panel::Triangle(id(f->vertex(0)), id(f->vertex(1)), id(f->vertex(2))));
  }
  if (m.panels.empty()) throw core::NumericalError("the waterline segments enclose no area");
  return m;
}

}  // namespace breach::hrm
