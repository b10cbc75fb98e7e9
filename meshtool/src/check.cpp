#include "breach/meshtool/check.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>

#include "breach/core/units.h"
#include "topology.h"

namespace breach::meshtool {

using core::Mesh;
using core::Panel;
using core::Vec3;

namespace detail {

EdgeMap BuildEdgeMap(const Mesh& mesh) {
  EdgeMap m;
  m.uses.reserve(4 * mesh.num_panels());
  for (std::size_t i = 0; i < mesh.num_panels(); ++i) {
    const Panel& p = mesh.panels[i];
    const int n = p.size();
    for (int k = 0; k < n; ++k) {
      std::int32_t a = p.v[k], b = p.v[(k + 1) % n];
      if (a == b) continue;
      const bool fwd = a < b;
      if (!fwd) std::swap(a, b);
      m.uses.push_back({(static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b),
                        static_cast<std::int32_t>(i), fwd ? 1 : 0});
    }
  }
  std::sort(m.uses.begin(), m.uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.key != y.key ? x.key < y.key : x.panel < y.panel;
  });
  for (std::size_t i = 0; i < m.uses.size(); ++i)
    if (i == 0 || m.uses[i].key != m.uses[i - 1].key) m.group_begin.push_back(i);
  m.group_begin.push_back(m.uses.size());
  return m;
}

}  // namespace detail

bool CheckReport::passed() const {
  return std::none_of(findings.begin(), findings.end(), [](const Finding& f) { return f.severity == Severity::kError; });
}

namespace {

std::vector<std::int32_t> ComponentsFromEdges(const detail::EdgeMap& em, std::size_t num_panels, std::size_t* count) {
  std::vector<std::int32_t> parent(num_panels);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::int32_t x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  };
  for (std::size_t e = 0; e < em.num_edges(); ++e)
    for (std::size_t k = 1; k < em.group_size(e); ++k) {
      const auto a = find(em.use(e, 0).panel), b = find(em.use(e, k).panel);
      if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
  std::vector<std::int32_t> comp(num_panels, -1);
  std::vector<std::int32_t> label(num_panels, -1);
  std::int32_t n = 0;
  for (std::size_t i = 0; i < num_panels; ++i) {
    const auto r = static_cast<std::size_t>(find(static_cast<std::int32_t>(i)));
    if (label[r] < 0) label[r] = n++;
    comp[i] = label[r];
  }
  if (count) *count = static_cast<std::size_t>(n);
  return comp;
}

}  // namespace

std::vector<std::int32_t> PanelComponents(const Mesh& mesh, std::size_t* count) {
  return ComponentsFromEdges(detail::BuildEdgeMap(mesh), mesh.num_panels(), count);
}

namespace {

class FindingBuilder {
 public:
  FindingBuilder(std::string code, Severity s, std::size_t cap) : cap_(cap) {
    f_.code = std::move(code);
    f_.severity = s;
  }
  void Panel(std::int64_t p) {
    ++f_.count;
    if (f_.panels.size() < cap_) f_.panels.push_back(p);
  }
  void Edge(std::int32_t a, std::int32_t b) {
    ++f_.count;
    if (f_.edges.size() < cap_) f_.edges.push_back({a, b});
  }
  void Vertex(std::int64_t v) {
    ++f_.count;
    if (f_.vertices.size() < cap_) f_.vertices.push_back(v);
  }
  bool empty() const { return f_.count == 0; }
  std::size_t count() const { return f_.count; }
  Finding Take(std::string message) {
    f_.message = std::move(message);
    return std::move(f_);
  }

 private:
  Finding f_;
  std::size_t cap_;
};

std::string Fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// The panel method's view of a mesh: elongated panels, abrupt changes of panel size across an
// edge, and opposite surfaces closer than a panel's size (a thin plate's two skins).
void JudgeForPanelMethod(const Mesh& mesh, const std::vector<core::PanelGeometry>& geo, const detail::EdgeMap& em,
                         const CheckOptions& o, MeshStatistics& st, std::vector<Finding>& out) {
  const std::size_t n = mesh.num_panels();
  {
    FindingBuilder thin("aspect_ratio", Severity::kWarning, o.max_listed);
    for (std::size_t i = 0; i < n; ++i) {
      const Panel& p = mesh.panels[i];
      double emin = std::numeric_limits<double>::infinity(), emax = 0.0;
      for (int k = 0; k < p.size(); ++k) {
        const double e = (mesh.vertex(p, (k + 1) % p.size()) - mesh.vertex(p, k)).norm();
        emin = std::min(emin, e);
        emax = std::max(emax, e);
      }
      if (emin > 0.0 && emax / emin > o.max_aspect_ratio) thin.Panel(static_cast<std::int64_t>(i));
    }
    if (!thin.empty())
      out.push_back(thin.Take(std::to_string(thin.count()) + " panels are longer than " + Fmt(o.max_aspect_ratio) +
                              " times their shortest edge (largest aspect ratio " + Fmt(st.aspect_ratio_max) +
                              "): the panel method's collocation loses accuracy on slivers"));
  }
  {
    FindingBuilder jump("neighbour_area_ratio", Severity::kWarning, o.max_listed);
    std::vector<std::uint8_t> listed(n, 0);
    for (std::size_t e = 0; e < em.num_edges(); ++e) {
      if (em.group_size(e) != 2) continue;
      const auto a = static_cast<std::size_t>(em.use(e, 0).panel), b = static_cast<std::size_t>(em.use(e, 1).panel);
      const double lo = std::min(geo[a].area, geo[b].area), hi = std::max(geo[a].area, geo[b].area);
      if (!(lo > 0.0)) continue;
      st.neighbour_area_ratio_max = std::max(st.neighbour_area_ratio_max, hi / lo);
      if (hi / lo > o.max_neighbour_area_ratio) {
        const std::size_t small = geo[a].area < geo[b].area ? a : b;
        if (!listed[small]) {
          listed[small] = 1;
          jump.Panel(static_cast<std::int64_t>(small));
        }
      }
    }
    if (!jump.empty())
      out.push_back(jump.Take(std::to_string(jump.count()) + " panels share an edge with a panel more than " +
                              Fmt(o.max_neighbour_area_ratio) + " times larger (largest ratio " +
                              Fmt(st.neighbour_area_ratio_max) + "; the smaller ones listed): grade the panel size"));
  }
  if (!o.check_facing_surfaces) return;
  // Centroids hashed on a grid of the mean panel diameter; each panel looks within its own
  // diameter for a panel facing it that shares no vertex with it.
  double mean_d = 0.0;
  for (const auto& g : geo) mean_d += g.diameter;
  mean_d /= static_cast<double>(n);
  if (!(mean_d > 0.0)) return;
  auto cell_of = [&](const Vec3& c) {
    return std::array<long, 3>{static_cast<long>(std::floor(c.x() / mean_d)), static_cast<long>(std::floor(c.y() / mean_d)),
                               static_cast<long>(std::floor(c.z() / mean_d))};
  };
  std::map<std::array<long, 3>, std::vector<std::size_t>> grid;
  for (std::size_t i = 0; i < n; ++i)
    if (geo[i].area > 0.0) grid[cell_of(geo[i].centroid)].push_back(i);
  FindingBuilder facing("facing_surfaces", Severity::kWarning, o.max_listed);
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const core::PanelGeometry& gi = geo[i];
    if (!(gi.area > 0.0)) continue;
    const std::array<long, 3> c = cell_of(gi.centroid);
    const long reach = static_cast<long>(std::ceil(gi.diameter / mean_d));
    bool found = false;
    for (long dx = -reach; dx <= reach && !found; ++dx)
      for (long dy = -reach; dy <= reach && !found; ++dy)
        for (long dz = -reach; dz <= reach && !found; ++dz) {
          const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (std::size_t j : it->second) {
            if (j == i || gi.normal.dot(geo[j].normal) > -0.5) continue;
            const Vec3 d = geo[j].centroid - gi.centroid;
            const double gap = std::abs(gi.normal.dot(d));
            if (d.norm() >= gi.diameter || gap >= 0.25 * gi.diameter) continue;
            bool shared = false;
            for (int a = 0; a < mesh.panels[i].size() && !shared; ++a)
              for (int b = 0; b < mesh.panels[j].size(); ++b) shared |= mesh.panels[i].v[a] == mesh.panels[j].v[b];
            if (shared) continue;
            found = true;
            closest = std::min(closest, gap);
            break;
          }
        }
    if (found) facing.Panel(static_cast<std::int64_t>(i));
  }
  st.facing_panels = facing.count();
  if (!facing.empty())
    out.push_back(facing.Take(std::to_string(facing.count()) + " panels face another surface closer than their own size (closest " +
                              Fmt(closest) + " m): the two skins of a thin plate or wall, which constant panels cannot resolve; "
                              "model it as one surface or refine to panels smaller than the gap"));
}

}  // namespace

CheckReport CheckMesh(const Mesh& mesh, const CheckOptions& o) {
  CheckReport report;
  MeshStatistics& st = report.stats;
  auto& out = report.findings;
  st.panels = mesh.num_panels();
  st.vertices = mesh.num_vertices();
  if (mesh.panels.empty()) {
    out.push_back({"empty", Severity::kError, "the mesh has no panels", 0, {}, {}, {}});
    return report;
  }

  // Non-finite coordinates first: every later measure would be NaN.
  {
    FindingBuilder bad("non_finite_coordinates", Severity::kError, o.max_listed);
    std::vector<std::uint8_t> is_bad(mesh.num_vertices(), 0);
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v)
      if (!mesh.vertices[v].allFinite()) {
        is_bad[v] = 1;
        bad.Vertex(static_cast<std::int64_t>(v));
      }
    if (!bad.empty()) {
      Finding f = bad.Take("");
      for (std::size_t i = 0; i < mesh.num_panels(); ++i)
        for (int k = 0; k < mesh.panels[i].size(); ++k)
          if (is_bad[static_cast<std::size_t>(mesh.panels[i].v[k])]) {
            if (f.panels.size() < o.max_listed) f.panels.push_back(static_cast<std::int64_t>(i));
            break;
          }
      f.message = std::to_string(f.count) + " vertices have NaN or infinite coordinates (used by panels listed)";
      out.push_back(std::move(f));
      return report;
    }
  }

  Vec3 lo, hi;
  mesh.BoundingBox(&lo, &hi);
  const double diag = (hi - lo).norm();

  // Panel statistics, degenerate and warped panels.
  std::vector<core::PanelGeometry> geo(mesh.num_panels());
  double aspect_sum = 0.0;
  st.panel_area_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < mesh.num_panels(); ++i) {
    geo[i] = mesh.Geometry(i);
    const Panel& p = mesh.panels[i];
    p.is_triangle() ? ++st.triangles : ++st.quads;
    st.area += geo[i].area;
    st.panel_area_min = std::min(st.panel_area_min, geo[i].area);
    st.panel_area_max = std::max(st.panel_area_max, geo[i].area);
    st.panel_size_max = std::max(st.panel_size_max, geo[i].diameter);
    double emin = std::numeric_limits<double>::infinity(), emax = 0.0;
    for (int k = 0; k < p.size(); ++k) {
      const double e = (mesh.vertex(p, (k + 1) % p.size()) - mesh.vertex(p, k)).norm();
      emin = std::min(emin, e);
      emax = std::max(emax, e);
    }
    const double aspect = emin > 0 ? emax / emin : std::numeric_limits<double>::infinity();
    if (std::isfinite(aspect)) {
      st.aspect_ratio_max = std::max(st.aspect_ratio_max, aspect);
      aspect_sum += aspect;
    }
  }
  st.panel_area_mean = st.area / static_cast<double>(mesh.num_panels());
  st.aspect_ratio_mean = aspect_sum / static_cast<double>(mesh.num_panels());
  {
    FindingBuilder deg("degenerate_panels", Severity::kError, o.max_listed);
    FindingBuilder warp("non_planar_panels", Severity::kWarning, o.max_listed);
    double worst = 0.0;
    for (std::size_t i = 0; i < mesh.num_panels(); ++i) {
      const Panel& p = mesh.panels[i];
      bool repeated = false;
      for (int a = 0; a < p.size(); ++a)
        for (int b = a + 1; b < p.size(); ++b) repeated |= p.v[a] == p.v[b];
      if (repeated || geo[i].area <= o.degenerate_area_rel * st.panel_area_mean) {
        deg.Panel(static_cast<std::int64_t>(i));
      } else if (geo[i].warp > o.warp_tolerance_rel * geo[i].diameter) {
        warp.Panel(static_cast<std::int64_t>(i));
        worst = std::max(worst, geo[i].warp / geo[i].diameter);
      }
    }
    if (!deg.empty())
      out.push_back(deg.Take(std::to_string(deg.count()) + " degenerate panels (zero area or repeated corners)"));
    if (!warp.empty())
      out.push_back(warp.Take(std::to_string(warp.count()) + " quads are not planar (worst warp " + Fmt(worst) +
                              " of the panel diameter, tolerance " + Fmt(o.warp_tolerance_rel) + ")"));
  }

  // Duplicate vertices: distinct indices at (nearly) the same place.
  {
    Mesh copy;
    copy.vertices = mesh.vertices;
    copy.panels.reserve(mesh.num_vertices());
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
      const auto i = static_cast<std::int32_t>(v);
      copy.panels.push_back(Panel::Triangle(i, i, i));  // every vertex "used" once
    }
    const double tol = o.duplicate_tolerance_rel * diag;
    core::MergeVertices(copy, tol);
    // After merging, copy.panels[v].v[0] is the representative of vertex v.
    std::vector<std::int32_t> first_of(copy.vertices.size(), -1);
    FindingBuilder dup("duplicate_vertices", Severity::kError, o.max_listed);
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
      const auto r = static_cast<std::size_t>(copy.panels[v].v[0]);
      if (first_of[r] < 0)
        first_of[r] = static_cast<std::int32_t>(v);
      else
        dup.Vertex(static_cast<std::int64_t>(v));
    }
    if (!dup.empty())
      out.push_back(dup.Take(std::to_string(dup.count()) + " vertices duplicate another within " + Fmt(tol) +
                             " m (not merged: the panels are not connected there)"));
  }

  // Edges: boundary, non-manifold, orientation.
  const auto em = detail::BuildEdgeMap(mesh);
  FindingBuilder nonman("non_manifold_edges", Severity::kError, o.max_listed);
  FindingBuilder orient("inconsistent_orientation", Severity::kError, o.max_listed);
  std::vector<std::array<std::int32_t, 2>> boundary;
  for (std::size_t e = 0; e < em.num_edges(); ++e) {
    const auto key = em.use(e, 0).key;
    const auto a = detail::EdgeMap::First(key), b = detail::EdgeMap::Second(key);
    const std::size_t n = em.group_size(e);
    if (n == 1) {
      // Oriented as the panel runs it, so loops can be chained.
      boundary.push_back(em.use(e, 0).forward ? std::array<std::int32_t, 2>{a, b} : std::array<std::int32_t, 2>{b, a});
    } else if (n > 2) {
      nonman.Edge(a, b);
    } else if (em.use(e, 0).forward == em.use(e, 1).forward) {
      orient.Edge(a, b);
    }
  }
  if (!nonman.empty())
    out.push_back(nonman.Take(std::to_string(nonman.count()) + " edges are shared by more than two panels"));
  if (!orient.empty())
    out.push_back(orient.Take(std::to_string(orient.count()) +
                              " edges are run in the same direction by both their panels (normals flip across them)"));

  st.boundary_edges = boundary.size();
  std::size_t components = 0;
  ComponentsFromEdges(em, mesh.num_panels(), &components);
  st.components = components;
  if (!boundary.empty()) {
    // Chain boundary edges into loops (each boundary vertex normally starts exactly one edge).
    std::unordered_map<std::int32_t, std::vector<std::size_t>> from;
    for (std::size_t i = 0; i < boundary.size(); ++i) from[boundary[i][0]].push_back(i);
    std::vector<std::uint8_t> done(boundary.size(), 0);
    for (std::size_t i = 0; i < boundary.size(); ++i) {
      if (done[i]) continue;
      ++st.boundary_loops;
      std::size_t cur = i;
      while (!done[cur]) {
        done[cur] = 1;
        auto it = from.find(boundary[cur][1]);
        if (it == from.end()) break;
        std::size_t next = cur;
        for (auto c : it->second)
          if (!done[c]) {
            next = c;
            break;
          }
        if (next == cur) break;
        cur = next;
      }
    }
    // A hull cut at the waterline: every boundary vertex on one horizontal plane, nothing above it.
    double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
    for (const auto& e : boundary)
      for (auto v : e) {
        zmin = std::min(zmin, mesh.vertices[static_cast<std::size_t>(v)].z());
        zmax = std::max(zmax, mesh.vertices[static_cast<std::size_t>(v)].z());
      }
    const double ztol = 1e-9 * std::max(1.0, diag);
    if (zmax - zmin <= ztol && hi.z() <= zmax + ztol) {
      st.open_at_waterline = true;
      st.waterline_z = 0.5 * (zmin + zmax);
      out.push_back({"open_at_waterline", Severity::kInfo,
                     "the surface is open only along " + std::to_string(st.boundary_loops) +
                         " waterline loop(s) at z = " + Fmt(st.waterline_z) + " m (" + std::to_string(boundary.size()) +
                         " edges): a wetted-surface mesh, valid at this floating position",
                     boundary.size(), {}, {}, {}});
    } else {
      FindingBuilder holes("boundary_edges", Severity::kError, o.max_listed);
      for (const auto& e : boundary) holes.Edge(e[0], e[1]);
      out.push_back(holes.Take("not watertight: " + std::to_string(boundary.size()) + " boundary edges in " +
                               std::to_string(st.boundary_loops) + " loop(s), not all at one waterline"));
    }
  }

  // Orientation of the whole: signed enclosed volume (V_x is valid for closed and waterline-cut).
  const auto integrals = core::Integrate(mesh);
  st.volume = integrals.volume[0];
  const bool closed_or_cut = boundary.empty() || st.open_at_waterline;
  if (closed_or_cut && orient.empty()) {
    const double scale = std::max(1e-300, std::pow(diag, 3));
    if (st.volume < -1e-12 * scale)
      out.push_back({"inward_normals", Severity::kError,
                     "normals point into the body (signed volume " + Fmt(st.volume) + " m^3); run 'breach mesh repair'",
                     mesh.num_panels(), {}, {}, {}});
    else if (std::abs(st.volume) <= 1e-12 * scale)
      out.push_back({"zero_volume", Severity::kError, "the mesh encloses no volume", 0, {}, {}, {}});
  }

  if (o.omega_max_rad_s > 0.0) {
    const double lambda = 2.0 * core::kPi * o.g_m_s2 / (o.omega_max_rad_s * o.omega_max_rad_s);
    st.panels_per_wavelength = lambda / st.panel_size_max;
    if (st.panels_per_wavelength < o.min_panels_per_wavelength) {
      FindingBuilder big("panels_per_wavelength", Severity::kWarning, o.max_listed);
      for (std::size_t i = 0; i < mesh.num_panels(); ++i)
        if (lambda / geo[i].diameter < o.min_panels_per_wavelength) big.Panel(static_cast<std::int64_t>(i));
      out.push_back(big.Take("only " + Fmt(st.panels_per_wavelength) + " panels per deep-water wavelength " + Fmt(lambda) +
                             " m at omega = " + Fmt(o.omega_max_rad_s) + " rad/s (at least " +
                             Fmt(o.min_panels_per_wavelength) + " wanted); the listed panels are too large"));
    }
  }
  JudgeForPanelMethod(mesh, geo, em, o, st, out);
  return report;
}

}  // namespace breach::meshtool
