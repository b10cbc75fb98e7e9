#include "breach/meshtool/hydrostatics.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_map>

#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/meshtool/check.h"
#include "topology.h"

namespace breach::meshtool {

using core::InputError;
using core::Mat3;
using core::Mesh;
using core::NumericalError;
using core::Vec3;

core::Mat3 AttitudeRotation(const FloatingPosition& p) {
  // The one attitude convention (core::RotationFromAttitude, docs/conventions.md), after turning the
  // ship by -heel_axis about z so that the heel axis lies along x.
  return (core::AttitudeQuaternion(p.heel_rad, p.trim_rad, 0.0) * Eigen::AngleAxisd(-p.heel_axis_rad, Vec3::UnitZ())).toRotationMatrix();
}

namespace {

// Surface integrals over the wetted part, in the earth-aligned frame with the waterplane z' = h.
// Every field is multiplied by n_z dS; lid (waterplane) integrals follow as minus these.
struct WetIntegrals {
  double area = 0.0;                 // wetted area
  double v = 0.0;                    // int (z - h) n_z
  Vec3 m = Vec3::Zero();             // int x d n_z, int y d n_z, int (z d - d^2/2) n_z  (d = z - h) = int_V x dV
  double nz = 0.0;                   // int n_z          (= -A)
  double x = 0.0, y = 0.0;           // int x n_z, int y n_z
  double xx = 0.0, yy = 0.0, xy = 0.0;  // int x^2 n_z ...
  std::vector<std::array<Vec3, 2>> cut_edges;  // waterline segments, earth-aligned, oriented as the wet panels run them
};

struct Point {
  Vec3 x;
  bool on_plane;
};

// One quadrature sample of every integrand at p, weight f (= n_z dS of its share of the panel).
void AddSample(WetIntegrals& w, const Vec3& p, double f, double h) {
  const double d = p.z() - h;
  w.v += f * d;
  w.m += f * Vec3(p.x() * d, p.y() * d, p.z() * d - 0.5 * d * d);
  w.nz += f;
  w.x += f * p.x();
  w.y += f * p.y();
  w.xx += f * p.x() * p.x();
  w.yy += f * p.y() * p.y();
  w.xy += f * p.x() * p.y();
}

void AddTriangle(WetIntegrals& w, const Vec3& a, const Vec3& b, const Vec3& c, double h) {
  const Vec3 s = 0.5 * (b - a).cross(c - a);
  w.area += s.norm();
  const double sz = s.z();
  if (sz == 0.0) return;
  // Edge-midpoint rule: exact for quadratic integrands on a triangle.
  for (const Vec3& p : {Vec3(0.5 * (a + b)), Vec3(0.5 * (b + c)), Vec3(0.5 * (c + a))}) AddSample(w, p, sz / 3.0, h);
}

// One-point rule at the polygon's area centroid (WAMIT-style), for comparisons only.
void AddPolygonCentroidRule(WetIntegrals& w, const std::vector<Point>& poly, double h) {
  Vec3 s = Vec3::Zero(), c = Vec3::Zero();
  double area = 0.0;
  for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
    const Vec3 t = 0.5 * (poly[k].x - poly[0].x).cross(poly[k + 1].x - poly[0].x);
    s += t;
    area += t.norm();
    c += t.norm() * (poly[0].x + poly[k].x + poly[k + 1].x) / 3.0;
  }
  if (area <= 0.0) return;
  c /= area;
  w.area += area;
  AddSample(w, c, s.z(), h);
}

// Clips one flat polygon (corners with ids for a consistent crossing computation) by z <= h into
// `poly`; false when nothing of it is wet.
bool ClipPolygon(const Vec3* x, const std::int64_t* id, int n, double h, std::vector<Point>& poly) {
  double dmax = -std::numeric_limits<double>::infinity(), dmin = -dmax;
  for (int k = 0; k < n; ++k) {
    dmax = std::max(dmax, x[k].z() - h);
    dmin = std::min(dmin, x[k].z() - h);
  }
  if (dmin > 0.0) return false;  // dry
  poly.clear();
  if (dmax <= 0.0) {
    for (int k = 0; k < n; ++k) poly.push_back({x[k], x[k].z() == h});
  } else {
    // Sutherland-Hodgman against d <= 0. The crossing point of an edge is computed from its
    // lower-id end, so the two polygons sharing the edge get bitwise the same point.
    for (int k = 0; k < n; ++k) {
      const int k1 = (k + 1) % n;
      const Vec3& a = x[k];
      const Vec3& b = x[k1];
      const double da = a.z() - h, db = b.z() - h;
      if (da <= 0.0) poly.push_back({a, da == 0.0});
      if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) {
        const Vec3& lo = id[k] < id[k1] ? a : b;
        const Vec3& hi = id[k] < id[k1] ? b : a;
        const double dl = lo.z() - h, dh = hi.z() - h;
        Vec3 c = lo + (dl / (dl - dh)) * (hi - lo);
        c.z() = h;
        poly.push_back({c, true});
      }
    }
  }
  return poly.size() >= 3;
}

// The waterline edges of a clipped polygon (none for a polygon lying in the waterplane); true if
// the polygon lies in the waterplane.
bool AddCutEdges(const std::vector<Point>& poly, std::vector<std::array<Vec3, 2>>& edges) {
  bool all_on = true;
  for (const auto& q : poly) all_on &= q.on_plane;
  if (all_on) return true;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const auto& a = poly[k];
    const auto& b = poly[(k + 1) % poly.size()];
    if (a.on_plane && b.on_plane && a.x != b.x) edges.push_back({a.x, b.x});
  }
  return false;
}

// Calls fn(corners, ids, count) for each flat polygon of a panel: the panel itself (triangle, or a
// quad planar to round-off: |triple product| <= 1e-12 |e1| |e2| |e3|, clipped as one polygon, the same
// surface as its four triangles at a quarter of the work), or the four triangles around a warped
// quad's vertex mean (core::Mesh's definition of its surface, the same under mirroring and under
// reversal of the vertex order). With one_point, every panel is one polygon (WAMIT's centroid rule).
template <class Fn>
void ForEachFlatPolygon(const core::Panel& p, const std::vector<Vec3>& xe, bool one_point, Fn fn) {
  constexpr std::int64_t kCentre = std::numeric_limits<std::int64_t>::max();
  Vec3 x[4];
  std::int64_t id[4];
  for (int k = 0; k < p.size(); ++k) {
    id[k] = p.v[k];
    x[k] = xe[static_cast<std::size_t>(p.v[k])];
  }
  if (p.is_triangle() || one_point) {
    fn(x, id, p.size());
    return;
  }
  const Vec3 e1 = x[1] - x[0], e2 = x[2] - x[0], e3 = x[3] - x[0];
  const double triple = std::abs(e1.cross(e2).dot(e3));
  if (triple <= 1e-12 * e1.norm() * e2.norm() * e3.norm()) {
    fn(x, id, 4);
    return;
  }
  const Vec3 c = 0.25 * (x[0] + x[1] + x[2] + x[3]);
  for (int k = 0; k < 4; ++k) {
    const int k1 = (k + 1) % 4;
    const Vec3 t[3] = {x[k], x[k1], c};
    const std::int64_t tid[3] = {id[k], id[k1], kCentre};
    fn(t, tid, 3);
  }
}

WetIntegrals IntegrateWet(const Mesh& hull, const std::vector<Vec3>& xe, double h, bool centroid_rule) {
  WetIntegrals w;
  std::vector<Point> poly;
  poly.reserve(8);
  for (const auto& p : hull.panels)
    ForEachFlatPolygon(p, xe, centroid_rule, [&](const Vec3* x, const std::int64_t* id, int n) {
      if (!ClipPolygon(x, id, n, h, poly)) return;
      AddCutEdges(poly, w.cut_edges);
      if (centroid_rule) {
        AddPolygonCentroidRule(w, poly, h);
      } else {
        for (std::size_t k = 1; k + 1 < poly.size(); ++k) AddTriangle(w, poly[0].x, poly[k].x, poly[k + 1].x, h);
      }
    });
  return w;
}

struct PointKey {
  std::uint64_t a, b;
  bool operator==(const PointKey&) const = default;
};
struct PointKeyHash {
  std::size_t operator()(const PointKey& k) const { return std::hash<std::uint64_t>{}(k.a * 0x9E3779B97F4A7C15ULL ^ k.b); }
};
PointKey KeyOf(const Vec3& x) {
  PointKey k;
  const double u = x.x() == 0.0 ? 0.0 : x.x(), v = x.y() == 0.0 ? 0.0 : x.y();
  std::memcpy(&k.a, &u, 8);
  std::memcpy(&k.b, &v, 8);
  return k;
}

// Chains the cut edges into closed loops. The wet surface runs its boundary one way; the loops are
// returned in that order.
std::vector<std::vector<Vec3>> ChainLoops(const std::vector<std::array<Vec3, 2>>& edges) {
  std::unordered_map<PointKey, std::vector<std::size_t>, PointKeyHash> from;
  for (std::size_t i = 0; i < edges.size(); ++i) from[KeyOf(edges[i][0])].push_back(i);
  std::vector<std::uint8_t> used(edges.size(), 0);
  std::vector<std::vector<Vec3>> loops;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (used[i]) continue;
    std::vector<Vec3> loop;
    std::size_t cur = i;
    while (!used[cur]) {
      used[cur] = 1;
      loop.push_back(edges[cur][0]);
      auto it = from.find(KeyOf(edges[cur][1]));
      if (it == from.end()) break;
      std::size_t next = cur;
      for (auto c : it->second)
        if (!used[c]) {
          next = c;
          break;
        }
      if (next == cur) break;
      cur = next;
    }
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  return loops;
}

}  // namespace

namespace {

// The hull's vertices in the earth-aligned frame and the height h of the waterplane there.
std::vector<Vec3> EarthVertices(const Mesh& hull, const FloatingPosition& pos, const HydrostaticsOptions& o, double& h) {
  const Mat3 r = AttitudeRotation(pos);
  const Vec3& ref = o.reference_point_m;
  std::vector<Vec3> xe(hull.num_vertices());
  for (std::size_t i = 0; i < xe.size(); ++i) xe[i] = r * (hull.vertices[i] - ref);
  const Vec3 pivot(o.pivot_m.x(), o.pivot_m.y(), pos.z_m);
  h = (r * (pivot - ref)).z();
  return xe;
}

}  // namespace

WettedSurface ExtractWettedSurface(const Mesh& hull, const FloatingPosition& pos, const HydrostaticsOptions& o) {
  WettedSurface out;
  double h = 0.0;
  std::vector<Vec3> xe = EarthVertices(hull, pos, o, h);
  for (auto& x : xe) x.z() -= h;
  out.waterplane_z_earth_m = h;
  std::vector<Point> poly;
  auto add = [&](std::initializer_list<Vec3> c) {
    const auto base = static_cast<std::int32_t>(out.mesh.vertices.size());
    for (const Vec3& v : c) out.mesh.vertices.push_back(v);
    out.mesh.panels.push_back(c.size() == 3 ? core::Panel::Triangle(base, base + 1, base + 2) : core::Panel::Quad(base, base + 1, base + 2, base + 3));
  };
  for (const auto& p : hull.panels) {
    bool wet = true;
    for (int k = 0; k < p.size(); ++k) wet = wet && xe[static_cast<std::size_t>(p.v[k])].z() <= 0.0;
    // A panel wholly below the waterplane is kept as it is (a warped quad stays one panel).
    const bool whole = wet;
    ForEachFlatPolygon(p, xe, whole, [&](const Vec3* x, const std::int64_t* id, int n) {
      if (!ClipPolygon(x, id, n, 0.0, poly)) return;
      if (AddCutEdges(poly, out.waterline)) return;  // in the waterplane itself (a deck at the waterline)
      double zc = 0.0;
      for (const auto& q : poly) zc += q.x.z();
      if (zc / static_cast<double>(poly.size()) > -1e-6) return;  // a sliver along the waterline
      if (poly.size() == 3) add({poly[0].x, poly[1].x, poly[2].x});
      else if (poly.size() == 4) add({poly[0].x, poly[1].x, poly[2].x, poly[3].x});
      else
        for (std::size_t k = 1; k + 1 < poly.size(); ++k) add({poly[0].x, poly[k].x, poly[k + 1].x});
    });
  }
  core::MergeVertices(out.mesh, 0.0);
  return out;
}

Hydrostatics ComputeHydrostatics(const Mesh& hull, const FloatingPosition& pos, const HydrostaticsOptions& o) {
  const Mat3 r = AttitudeRotation(pos);
  const Vec3& ref = o.reference_point_m;
  double h = 0.0;
  const std::vector<Vec3> xe = EarthVertices(hull, pos, o, h);

  for (const Vec3& q : o.open_edge_points_m) {
    const Vec3 qe = r * (q - ref);
    if (qe.z() < h)
      throw NumericalError("the open deck edge is under water at this position (point (" + std::to_string(q.x()) + ", " +
                           std::to_string(q.y()) + ", " + std::to_string(q.z()) + ") m, " + std::to_string(h - qe.z()) +
                           " m below the waterplane at heel " + std::to_string(core::RadToDeg(pos.heel_rad)) +
                           " deg): a hull open at its deck floods here");
  }
  WetIntegrals w = IntegrateWet(hull, xe, h, o.centroid_rule);
  for (const auto& space : o.lost_spaces) {
    std::vector<Vec3> xs(space.mesh->num_vertices());
    for (std::size_t i = 0; i < xs.size(); ++i) xs[i] = r * (space.mesh->vertices[i] - ref);
    const WetIntegrals c = IntegrateWet(*space.mesh, xs, h, o.centroid_rule);
    const double mu = space.permeability;
    w.v -= mu * c.v;
    w.m -= mu * c.m;
    w.nz -= mu * c.nz;
    w.x -= mu * c.x;
    w.y -= mu * c.y;
    w.xx -= mu * c.xx;
    w.yy -= mu * c.yy;
    w.xy -= mu * c.xy;
    // The flooded free surface bounds the damaged waterplane: its loops run the other way.
    for (const auto& e : c.cut_edges) w.cut_edges.push_back({e[1], e[0]});
  }
  Hydrostatics out;
  out.volume_m3 = w.v;
  if (!(w.v > 0.0))
    throw NumericalError("no displaced volume at this floating position (waterplane z = " + std::to_string(pos.z_m) +
                         " m, heel " + std::to_string(core::RadToDeg(pos.heel_rad)) + " deg): the hull is clear of the water");
  const double rho = o.rho_kg_m3, g = o.g_m_s2, rg = rho * g;
  out.displacement_kg = rho * w.v;
  out.wetted_area_m2 = w.area;
  const Vec3 b_earth = w.m / w.v;
  out.centre_of_buoyancy_earth_m = b_earth;
  out.centre_of_buoyancy_m = r.transpose() * b_earth + ref;
  out.waterplane_z_earth_m = h;

  // Lid integrals (the waterplane inside the waterlines), from the wet surface alone.
  const double area = -w.nz, sx = -w.x, sy = -w.y, ixx = -w.xx, iyy = -w.yy, ixy = -w.xy;
  out.waterplane_area_m2 = area;
  if (area > 0.0) {
    const double xf = sx / area, yf = sy / area;
    out.waterplane_centroid_m = r.transpose() * Vec3(xf, yf, h) + ref;
    out.i_xx_m4 = iyy - area * yf * yf;  // about the longitudinal axis through F: int (y - yF)^2
    out.i_yy_m4 = ixx - area * xf * xf;
    out.i_xy_m4 = ixy - area * xf * yf;
  }
  out.bm_t_m = out.i_xx_m4 / w.v;
  out.bm_l_m = out.i_yy_m4 / w.v;
  // Heights above the baseline along the earth vertical: K is the baseline point below B (ship frame).
  const Vec3 keel_below_b(out.centre_of_buoyancy_m.x(), out.centre_of_buoyancy_m.y(), o.baseline_z_m);
  const double z_keel_earth = (r * (keel_below_b - ref)).z();
  out.kb_m = b_earth.z() - z_keel_earth;
  out.km_t_m = out.kb_m + out.bm_t_m;
  out.km_l_m = out.kb_m + out.bm_l_m;

  core::Matrix66& c = out.stiffness;
  c(2, 2) = rg * area;
  c(2, 3) = c(3, 2) = rg * sy;
  c(2, 4) = c(4, 2) = -rg * sx;
  c(3, 3) = rg * (iyy + w.v * b_earth.z());
  c(3, 4) = c(4, 3) = -rg * ixy;
  c(3, 5) = -rg * w.v * b_earth.x();
  c(4, 4) = rg * (ixx + w.v * b_earth.z());
  c(4, 5) = -rg * w.v * b_earth.y();
  if (o.mass_kg) {
    const double m = *o.mass_kg;
    const Vec3 g_earth = r * (o.cog_m - ref);
    out.cog_earth_m = g_earth;
    c(3, 3) -= m * g * g_earth.z();
    c(4, 4) -= m * g * g_earth.z();
    c(3, 5) += m * g * g_earth.x();
    c(4, 5) += m * g * g_earth.y();
    const Vec3 keel_below_g(o.cog_m.x(), o.cog_m.y(), o.baseline_z_m);
    const double kg = g_earth.z() - (r * (keel_below_g - ref)).z();
    out.gm_t_m = out.km_t_m - kg;
    out.gm_l_m = out.km_l_m - kg;
    out.residual_force_n = rg * w.v - m * g;
    // Moment about G of buoyancy (up through B) and weight (down through G): r_GB x F_B.
    const Vec3 fb(0, 0, rg * w.v);
    out.residual_moment_nm = (b_earth - g_earth).cross(fb);
  }

  out.waterline_segments.reserve(w.cut_edges.size());
  for (const auto& e : w.cut_edges) out.waterline_segments.push_back({r.transpose() * e[0] + ref, r.transpose() * e[1] + ref});
  out.waterlines = ChainLoops(w.cut_edges);
  for (auto& loop : out.waterlines) {
    for (std::size_t k = 0; k < loop.size(); ++k)
      out.waterline_length_m += (loop[(k + 1) % loop.size()] - loop[k]).norm();
    for (auto& x : loop) x = r.transpose() * x + ref;
  }
  return out;
}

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
  const double w = WindingNumber(hull, o.cog_m);
  if (w < 0.5)
    throw InputError("the centre of gravity (" + std::to_string(o.cog_m.x()) + ", " + std::to_string(o.cog_m.y()) + ", " +
                         std::to_string(o.cog_m.z()) + ") m lies outside the hull",
                     {name, 0, 0, -1});
}

namespace {

struct Residual {
  Eigen::Vector3d r;  // force, longitudinal moment, transverse moment (scaled)
  Hydrostatics hs;
};

// Residuals of equilibrium, scaled: r1 = (V - V0)/V0, r2 = (Mx - V xG)/(V0 L), r3 = (My - V yG)/(V0 L),
// with M = int x' dV (earth-aligned), and their Jacobian with respect to (z, heel, trim).
struct System {
  const Mesh& hull;
  const HydrostaticsOptions& o;
  double v0, length;

  Residual Evaluate(const FloatingPosition& p) const {
    Residual res;
    res.hs = ComputeHydrostatics(hull, p, o);
    const auto& hs = res.hs;
    const Vec3 mom = hs.centre_of_buoyancy_earth_m * hs.volume_m3;
    res.r = Eigen::Vector3d((hs.volume_m3 - v0) / v0, (mom.x() - hs.volume_m3 * hs.cog_earth_m.x()) / (v0 * length),
                            (mom.y() - hs.volume_m3 * hs.cog_earth_m.y()) / (v0 * length));
    return res;
  }

  // Analytic Jacobian from the waterplane properties (docs/theory/hydrostatics.md).
  Eigen::Matrix3d Jacobian(const FloatingPosition& p, const Hydrostatics& hs) const {
    const Mat3 r = AttitudeRotation(p);
    const double v = hs.volume_m3;
    const Vec3 m = hs.centre_of_buoyancy_earth_m * v;
    const Vec3 g = hs.cog_earth_m;
    const double a = hs.waterplane_area_m2;
    // Waterplane integrals about the earth-aligned origin, from the centroid values.
    const Vec3 f = r * (hs.waterplane_centroid_m - o.reference_point_m);
    const double sx = a * f.x(), sy = a * f.y();
    const double ixx = hs.i_yy_m4 + a * f.x() * f.x();  // int x'^2 dA
    const double iyy = hs.i_xx_m4 + a * f.y() * f.y();  // int y'^2 dA
    const double ixy = hs.i_xy_m4 + a * f.x() * f.y();
    const Vec3 pivot = r * (Vec3(o.pivot_m.x(), o.pivot_m.y(), p.z_m) - o.reference_point_m);
    Eigen::Matrix3d j;
    for (int col = 0; col < 3; ++col) {
      Vec3 delta = Vec3::Zero();  // small rotation about the reference point, earth-aligned
      double dh = 0.0;
      if (col == 0) {
        dh = (r * Vec3::UnitZ()).z();
      } else if (col == 1) {
        delta = Vec3(std::cos(p.trim_rad), 0.0, -std::sin(p.trim_rad));  // body x axis after trim
        dh = delta.cross(pivot).z();
      } else {
        delta = Vec3::UnitY();
        dh = delta.cross(pivot).z();
      }
      const double dv = a * dh - delta.x() * sy + delta.y() * sx;
      const Vec3 dm_rot = delta.cross(m);
      const double dmx = dm_rot.x() + sx * dh - delta.x() * ixy + delta.y() * ixx;
      const double dmy = dm_rot.y() + sy * dh - delta.x() * iyy + delta.y() * ixy;
      const Vec3 dg = delta.cross(g);
      j(0, col) = dv / v0;
      j(1, col) = (dmx - dv * g.x() - v * dg.x()) / (v0 * length);
      j(2, col) = (dmy - dv * g.y() - v * dg.y()) / (v0 * length);
    }
    return j;
  }
};

// Finds z with V(z) = V0 at a fixed attitude by bracketing and the secant/bisection (Illinois)
// method: robust at any angle, used to start Newton.
FloatingPosition MatchDisplacement(const Mesh& hull, const HydrostaticsOptions& o, FloatingPosition p, double v0) {
  Vec3 lo, hi;
  hull.BoundingBox(&lo, &hi);
  const Mat3 r = AttitudeRotation(p);
  const double up = (r * Vec3::UnitZ()).z();
  if (std::abs(up) < 1e-6) throw NumericalError("attitude with the ship's z axis horizontal: the draft cannot be measured along it");
  // The range of z for which the waterplane sweeps the whole hull (earth z' of all corners).
  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
  for (int c = 0; c < 8; ++c) {
    const Vec3 x((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
    const double ze = (r * (x - o.reference_point_m)).z();
    zmin = std::min(zmin, ze);
    zmax = std::max(zmax, ze);
  }
  const Vec3 pivot0 = r * (Vec3(o.pivot_m.x(), o.pivot_m.y(), 0.0) - o.reference_point_m);
  // h = pivot0.z + up * z  =>  z = (h - pivot0.z) / up
  auto z_of_h = [&](double h) { return (h - pivot0.z()) / up; };
  std::string why;
  auto volume = [&](double h) {
    FloatingPosition q = p;
    q.z_m = z_of_h(h);
    try {
      return ComputeHydrostatics(hull, q, o).volume_m3;
    } catch (const NumericalError& e) {
      why = e.what();
      return 0.0;
    }
  };
  double a = zmin, b = zmax, fa = -v0, fb = volume(zmax) - v0;
  if (!why.empty() && !o.open_edge_points_m.empty()) {
    // An open deck floods before the hull is fully submerged: the upper bracket is the highest
    // waterplane that keeps the open edge dry (bisection on validity).
    double ok = zmin, bad = zmax;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (ok + bad);
      why.clear();
      const double vm = volume(mid);
      (why.empty() && vm >= 0.0 ? ok : bad) = mid;
    }
    why.clear();
    b = ok;
    fb = volume(b) - v0;
    if (fb < 0) why = "the open deck edge reaches the water before the hull displaces its weight";
  }
  if (fb < 0) throw NumericalError("the hull cannot displace the required volume at this attitude" + (why.empty() ? std::string() : ": " + why));
  int side = 0;
  for (int it = 0; it < 200 && (b - a) > 1e-13 * (zmax - zmin); ++it) {
    const double c = (a * fb - b * fa) / (fb - fa);
    const double fc = volume(c) - v0;
    if (std::abs(fc) <= 1e-14 * v0) {
      a = b = c;
      break;
    }
    if ((fc > 0) == (fb > 0)) {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c;
      fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
  }
  p.z_m = z_of_h(0.5 * (a + b));
  return p;
}

}  // namespace

Equilibrium SolveEquilibrium(const Mesh& hull, const HydrostaticsOptions& o, const FloatingPosition& start,
                             const EquilibriumOptions& eq) {
  if (!o.mass_kg || !(*o.mass_kg > 0)) throw InputError("equilibrium needs a positive mass (ship.mass_kg or ship.displacement_m3)");
  const double v0 = *o.mass_kg / o.rho_kg_m3;
  Vec3 lo, hi;
  hull.BoundingBox(&lo, &hi);
  const double length = std::max(1e-12, (hi - lo).norm());
  System sys{hull, o, v0, length};

  // Active unknowns and equations: z always with the force; trim with the longitudinal moment;
  // heel with the transverse moment.
  std::vector<int> cols{0}, rows{0};
  if (!eq.fix_trim) {
    cols.push_back(2);
    rows.push_back(1);
  }
  if (!eq.fix_heel) {
    cols.push_back(1);
    rows.push_back(2);
  }
  auto norm_of = [&](const Eigen::Vector3d& r) {
    double s = 0.0;
    for (int i : rows) s = std::max(s, std::abs(r[i]));
    return s;
  };
  // Start: the displacement matched at the start attitude (robust at any angle), unless the caller
  // trusts its start (continuation along a GZ curve); a failed trusted start falls back to it.
  FloatingPosition p = start;
  Residual res;
  bool started = false;
  if (eq.trust_start) {
    try {
      res = sys.Evaluate(p);
      started = res.hs.waterplane_area_m2 > 0.0;
    } catch (const NumericalError&) {
    }
  }
  if (!started) {
    p = MatchDisplacement(hull, o, start, v0);
    res = sys.Evaluate(p);
  }
  int it = 0;
  for (; it < eq.max_iterations && norm_of(res.r) > eq.tolerance; ++it) {
    const Eigen::Matrix3d jf = sys.Jacobian(p, res.hs);
    const int n = static_cast<int>(cols.size());
    Eigen::MatrixXd j(n, n);
    Eigen::VectorXd rhs(n);
    for (int a = 0; a < n; ++a) {
      rhs[a] = -res.r[rows[static_cast<std::size_t>(a)]];
      for (int b = 0; b < n; ++b) j(a, b) = jf(rows[static_cast<std::size_t>(a)], cols[static_cast<std::size_t>(b)]);
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(j);
    if (!lu.isInvertible())
      throw NumericalError("equilibrium: singular Jacobian at heel " + std::to_string(core::RadToDeg(p.heel_rad)) +
                           " deg (no waterplane area, or neutral stability)");
    Eigen::VectorXd step = lu.solve(rhs);
    // Safeguard: no rotation larger than max_step_angle per iteration.
    double scale = 1.0;
    for (int a = 0; a < n; ++a)
      if (cols[static_cast<std::size_t>(a)] != 0 && std::abs(step[a]) > eq.max_step_angle_rad)
        scale = std::min(scale, eq.max_step_angle_rad / std::abs(step[a]));
    step *= scale;
    // Backtracking: accept the first step length that reduces the residual.
    const double r0 = norm_of(res.r);
    double t = 1.0;
    FloatingPosition best = p;
    Residual best_res = res;
    for (int ls = 0; ls < 12; ++ls, t *= 0.5) {
      FloatingPosition q = p;
      for (int a = 0; a < n; ++a) {
        const int c = cols[static_cast<std::size_t>(a)];
        (c == 0 ? q.z_m : c == 1 ? q.heel_rad : q.trim_rad) += t * step[a];
      }
      try {
        Residual rq = sys.Evaluate(q);
        if (norm_of(rq.r) < r0 || ls == 11) {
          best = q;
          best_res = std::move(rq);
          break;
        }
      } catch (const NumericalError&) {
        continue;  // stepped out of the water: shorten
      }
    }
    p = best;
    res = std::move(best_res);
  }
  if (norm_of(res.r) > eq.tolerance * 10)
    throw NumericalError("equilibrium did not converge in " + std::to_string(it) + " iterations: relative force residual " +
                         std::to_string(res.r[0]) + ", moment residuals " + std::to_string(res.r[1]) + ", " +
                         std::to_string(res.r[2]) + " at heel " + std::to_string(core::RadToDeg(p.heel_rad)) +
                         " deg, trim " + std::to_string(core::RadToDeg(p.trim_rad)) + " deg");
  Equilibrium out;
  out.position = p;
  out.hydrostatics = std::move(res.hs);
  out.iterations = it;
  out.residual_force_rel = std::abs(res.r[0]);
  double mr = 0.0;
  for (int i : rows)
    if (i > 0) mr = std::max(mr, std::abs(res.r[i]));
  out.residual_moment_rel = mr;
  return out;
}

namespace {

double Interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    if (at <= x[i + 1]) return y[i] + (y[i + 1] - y[i]) * (at - x[i]) / (x[i + 1] - x[i]);
  return y.back();
}

// Integral of the piecewise-linear curve (x, y) from a to b (trapezoid rule on the samples).
double Area(const std::vector<double>& x, const std::vector<double>& y, double a, double b) {
  if (b <= a || x.size() < 2) return 0.0;
  a = std::max(a, x.front());
  b = std::min(b, x.back());
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double l = std::max(a, x[i]), r = std::min(b, x[i + 1]);
    if (r <= l) continue;
    s += 0.5 * (Interpolate(x, y, l) + Interpolate(x, y, r)) * (r - l);
  }
  return s;
}

}  // namespace

GzCurve ComputeGzCurve(const Mesh& hull, const HydrostaticsOptions& o, const GzOptions& gz) {
  GzCurve curve;
  if (!o.mass_kg) throw InputError("a GZ curve needs the mass (ship.mass_kg or ship.displacement_m3)");
  for (double a : gz.heel_rad)
    if (!(std::abs(a) <= core::kPi + 1e-12))
      throw InputError("heel angle " + std::to_string(core::RadToDeg(a)) + " deg is beyond 180 deg");
  FloatingPosition upright_start;
  upright_start.heel_axis_rad = gz.heel_axis_rad;
  EquilibriumOptions up_opt;
  up_opt.fix_heel = true;
  up_opt.fix_trim = !gz.free_trim;
  curve.upright = SolveEquilibrium(hull, o, upright_start, up_opt);

  // March out from zero in both directions, each angle starting from its neighbour's solution.
  std::vector<std::size_t> order(gz.heel_rad.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::abs(gz.heel_rad[a]) < std::abs(gz.heel_rad[b]);
  });
  curve.points.resize(gz.heel_rad.size());
  // Continuation: each angle starts from the extrapolation of the two previous solutions on its side.
  struct Track {
    FloatingPosition last, before;
    int count = 0;
  };
  Track pos_side, neg_side;
  pos_side.last = neg_side.last = curve.upright.position;
  for (std::size_t idx : order) {
    GzPoint& pt = curve.points[idx];
    pt.heel_rad = gz.heel_rad[idx];
    Track& track = pt.heel_rad >= 0 ? pos_side : neg_side;
    FloatingPosition start = track.last;
    if (track.count >= 2 && std::abs(track.last.heel_rad - track.before.heel_rad) > 1e-12) {
      const double s = (pt.heel_rad - track.last.heel_rad) / (track.last.heel_rad - track.before.heel_rad);
      start.z_m += s * (track.last.z_m - track.before.z_m);
      start.trim_rad += s * (track.last.trim_rad - track.before.trim_rad);
    }
    start.heel_rad = pt.heel_rad;
    EquilibriumOptions eo;
    eo.fix_heel = true;
    eo.fix_trim = !gz.free_trim;
    eo.trust_start = track.count >= 1;
    try {
      Equilibrium e;
      try {
        e = SolveEquilibrium(hull, o, start, eo);
      } catch (const NumericalError&) {
        if (!eo.trust_start) throw;
        eo.trust_start = false;  // the prediction was poor: start again from a matched displacement
        e = SolveEquilibrium(hull, o, start, eo);
      }
      const auto& hs = e.hydrostatics;
      pt.converged = true;
      pt.gz_m = hs.cog_earth_m.y() - hs.centre_of_buoyancy_earth_m.y();
      const Mat3 r = AttitudeRotation(e.position);
      const Vec3 k = r * (Vec3(o.cog_m.x(), 0.0, o.baseline_z_m) - o.reference_point_m);
      pt.kn_m = k.y() - hs.centre_of_buoyancy_earth_m.y();
      pt.z_m = e.position.z_m;
      pt.trim_rad = e.position.trim_rad;
      track.before = track.last;
      track.last = e.position;
      ++track.count;
    } catch (const core::Error& err) {
      pt.converged = false;
      pt.failure = err.what();
    }
  }

  // Criteria on the converged points with heel >= 0.
  StabilityCriteria& c = curve.criteria;
  c.gm0_m = curve.upright.hydrostatics.gm_t_m.value_or(0.0);
  std::vector<double> x, y;
  std::vector<std::size_t> by_angle(order.size());
  for (std::size_t i = 0; i < by_angle.size(); ++i) by_angle[i] = i;
  std::sort(by_angle.begin(), by_angle.end(), [&](std::size_t a, std::size_t b) { return gz.heel_rad[a] < gz.heel_rad[b]; });
  for (std::size_t i : by_angle)
    if (curve.points[i].converged && curve.points[i].heel_rad >= -1e-12) {
      x.push_back(curve.points[i].heel_rad);
      y.push_back(curve.points[i].gz_m);
    }
  if (x.size() >= 2) {
    // Down-flooding: first immersion of a listed point, between two converged angles.
    for (const Vec3& q : gz.downflooding_points_m) {
      double prev_depth = 0.0, prev_angle = 0.0;
      bool have_prev = false;
      for (std::size_t i : by_angle) {
        const GzPoint& pt = curve.points[i];
        if (!pt.converged || pt.heel_rad < 0) continue;
        FloatingPosition fp;
        fp.z_m = pt.z_m;
        fp.heel_rad = pt.heel_rad;
        fp.trim_rad = pt.trim_rad;
        fp.heel_axis_rad = gz.heel_axis_rad;
        const Mat3 r = AttitudeRotation(fp);
        const double h = (r * (Vec3(o.pivot_m.x(), o.pivot_m.y(), pt.z_m) - o.reference_point_m)).z();
        const double depth = h - (r * (q - o.reference_point_m)).z();  // > 0 when immersed
        if (depth > 0.0) {
          const double angle = have_prev ? prev_angle + (pt.heel_rad - prev_angle) * (-prev_depth) / (depth - prev_depth) : pt.heel_rad;
          if (!c.downflooding_angle_rad || angle < *c.downflooding_angle_rad) c.downflooding_angle_rad = angle;
          break;
        }
        prev_depth = depth;
        prev_angle = pt.heel_rad;
        have_prev = true;
      }
    }
    const double d30 = core::DegToRad(30), d40 = core::DegToRad(40);
    c.area_limit_angle_rad = c.downflooding_angle_rad ? std::min(d40, *c.downflooding_angle_rad) : d40;
    c.area_0_30_mrad = Area(x, y, 0.0, d30);
    c.area_0_40_mrad = Area(x, y, 0.0, c.area_limit_angle_rad);
    c.area_30_40_mrad = Area(x, y, d30, c.area_limit_angle_rad);
    std::size_t imax = 0;
    for (std::size_t i = 1; i < y.size(); ++i)
      if (y[i] > y[imax]) imax = i;
    c.gz_max_m = y[imax];
    c.angle_gz_max_rad = x[imax];
    if (imax > 0 && imax + 1 < y.size()) {
      // Parabola through the maximum and its neighbours.
      const double y0 = y[imax - 1], y1 = y[imax], y2 = y[imax + 1], hstep = 0.5 * (x[imax + 1] - x[imax - 1]);
      const double den = y0 - 2 * y1 + y2;
      if (den < 0) {
        const double s = 0.5 * (y0 - y2) / den;
        c.angle_gz_max_rad = x[imax] + s * hstep;
        c.gz_max_m = y1 - 0.25 * (y0 - y2) * s;
      }
    }
    for (std::size_t i = imax; i + 1 < y.size(); ++i)
      if (y[i] > 0 && y[i + 1] <= 0) {
        c.vanishing_angle_rad = x[i] + (x[i + 1] - x[i]) * y[i] / (y[i] - y[i + 1]);
        break;
      }
    double gz_beyond_30 = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i] >= d30 - 1e-12) gz_beyond_30 = std::max(gz_beyond_30, y[i]);
    c.imo_checks = {
        {"area 0-30 deg (m rad)", c.area_0_30_mrad, 0.055, c.area_0_30_mrad >= 0.055},
        {"area 0-40 deg or to down-flooding (m rad)", c.area_0_40_mrad, 0.090, c.area_0_40_mrad >= 0.090},
        {"area 30-40 deg or to down-flooding (m rad)", c.area_30_40_mrad, 0.030, c.area_30_40_mrad >= 0.030},
        {"GZ at 30 deg or more (m)", gz_beyond_30, 0.20, gz_beyond_30 >= 0.20},
        {"angle of maximum GZ (deg)", core::RadToDeg(c.angle_gz_max_rad), 25.0, core::RadToDeg(c.angle_gz_max_rad) >= 25.0},
        {"initial GM0 (m)", c.gm0_m, 0.15, c.gm0_m >= 0.15},
    };
    c.imo_pass = std::all_of(c.imo_checks.begin(), c.imo_checks.end(), [](const auto& k) { return k.pass; });
  }
  return curve;
}

}  // namespace breach::meshtool
