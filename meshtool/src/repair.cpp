#include <algorithm>
#include <cmath>
#include <deque>

#include "breach/meshtool/check.h"
#include "topology.h"

namespace breach::meshtool {

using core::Mesh;
using core::Panel;
using core::Vec3;

namespace {

void FlipPanel(Panel& p) {
  if (p.is_triangle())
    std::swap(p.v[1], p.v[2]);
  else
    std::swap(p.v[1], p.v[3]);
}

}  // namespace

RepairReport RepairMesh(Mesh& mesh, const RepairOptions& o) {
  RepairReport r;
  Vec3 lo, hi;
  mesh.BoundingBox(&lo, &hi);
  const double tol = o.merge_tolerance_rel * (hi - lo).norm();

  const std::size_t before_vertices = mesh.num_vertices();
  r.merged_vertices = core::MergeVertices(mesh, tol);
  if (r.merged_vertices)
    r.actions.push_back("merged " + std::to_string(r.merged_vertices) + " vertices closer than " + std::to_string(tol) + " m");
  if (before_vertices - r.merged_vertices != mesh.num_vertices())
    r.actions.push_back("removed " + std::to_string(before_vertices - r.merged_vertices - mesh.num_vertices()) + " unused vertices");

  if (o.drop_degenerate) {
    double mean = 0.0;
    for (std::size_t i = 0; i < mesh.num_panels(); ++i) mean += mesh.Geometry(i).area;
    mean /= std::max<std::size_t>(1, mesh.num_panels());
    Mesh kept;
    kept.vertices = mesh.vertices;
    for (std::size_t i = 0; i < mesh.num_panels(); ++i) {
      const Panel& p = mesh.panels[i];
      bool repeated = false;
      for (int a = 0; a < p.size(); ++a)
        for (int b = a + 1; b < p.size(); ++b) repeated |= p.v[a] == p.v[b];
      if (repeated || !(mesh.Geometry(i).area > 1e-10 * mean)) {
        ++r.dropped_degenerate;
        continue;
      }
      kept.panels.push_back(p);
      if (!mesh.tags.empty()) kept.tags.push_back(mesh.tags[i]);
    }
    if (r.dropped_degenerate) {
      mesh.panels = std::move(kept.panels);
      mesh.tags = std::move(kept.tags);
      core::MergeVertices(mesh, 0.0);  // drops vertices no panel uses any more
      r.actions.push_back("dropped " + std::to_string(r.dropped_degenerate) + " degenerate panels");
    }
  }

  if (o.orient && !mesh.panels.empty()) {
    // Breadth-first walk over manifold edges: a neighbour must run the shared edge the other way.
    const auto em = detail::BuildEdgeMap(mesh);
    std::vector<std::vector<std::pair<std::int32_t, std::uint64_t>>> adjacency(mesh.num_panels());
    for (std::size_t e = 0; e < em.num_edges(); ++e) {
      if (em.group_size(e) != 2) continue;
      const auto& a = em.use(e, 0);
      const auto& b = em.use(e, 1);
      adjacency[static_cast<std::size_t>(a.panel)].push_back({b.panel, e});
      adjacency[static_cast<std::size_t>(b.panel)].push_back({a.panel, e});
    }
    // forward[e][panel] as built; flipping a panel negates all its edge directions.
    std::vector<std::int8_t> flipped(mesh.num_panels(), 0), seen(mesh.num_panels(), 0);
    auto dir = [&](std::size_t e, std::int32_t panel) {
      const auto& u0 = em.use(e, 0);
      const auto& u = u0.panel == panel ? u0 : em.use(e, 1);
      return (u.forward != 0) != (flipped[static_cast<std::size_t>(panel)] != 0);
    };
    std::vector<std::vector<std::int32_t>> comps;
    for (std::size_t start = 0; start < mesh.num_panels(); ++start) {
      if (seen[start]) continue;
      comps.emplace_back();
      std::deque<std::int32_t> queue{static_cast<std::int32_t>(start)};
      seen[start] = 1;
      bool conflict = false;
      while (!queue.empty()) {
        const auto p = queue.front();
        queue.pop_front();
        comps.back().push_back(p);
        for (auto [q, e] : adjacency[static_cast<std::size_t>(p)]) {
          const bool same = dir(e, p) == dir(e, q);
          if (!seen[static_cast<std::size_t>(q)]) {
            seen[static_cast<std::size_t>(q)] = 1;
            if (same) flipped[static_cast<std::size_t>(q)] = 1;
            queue.push_back(q);
          } else if (same) {
            conflict = true;  // non-orientable (Moebius-like) or a bad junction
          }
        }
      }
      if (conflict) ++r.unresolved_components;
    }
    for (std::size_t i = 0; i < mesh.num_panels(); ++i)
      if (flipped[i]) {
        FlipPanel(mesh.panels[i]);
        ++r.flipped_for_consistency;
      }
    if (r.flipped_for_consistency)
      r.actions.push_back("flipped " + std::to_string(r.flipped_for_consistency) + " panels to make the orientation consistent");
    if (r.unresolved_components)
      r.actions.push_back(std::to_string(r.unresolved_components) + " component(s) cannot be oriented consistently (non-manifold or one-sided)");

    // Outward: each component's signed volume (divergence theorem, V_x + V_y which stays valid for a
    // surface open at a horizontal waterline) must be positive.
    for (const auto& comp : comps) {
      Mesh part;
      part.vertices = mesh.vertices;
      for (auto p : comp) part.panels.push_back(mesh.panels[static_cast<std::size_t>(p)]);
      const auto in = core::Integrate(part);
      if (in.volume[0] + in.volume[1] < 0.0) {
        for (auto p : comp) FlipPanel(mesh.panels[static_cast<std::size_t>(p)]);
        r.flipped_outward += comp.size();
      }
    }
    if (r.flipped_outward)
      r.actions.push_back("flipped " + std::to_string(r.flipped_outward) + " panels so that the normals point out of the body");
  }
  if (r.actions.empty()) r.actions.push_back("nothing to repair");
  return r;
}

}  // namespace breach::meshtool
