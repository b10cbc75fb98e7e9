#include "breach/runtime/hull_loads.h"

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "breach/core/error.h"

namespace breach::runtime {

using core::Vec3;

HullPressure::HullPressure(const core::Mesh& hull, int subdivision) {
  if (hull.panels.empty()) throw core::InputError("nonlinear loads: the hull mesh has no panels");
  if (subdivision < 0 || subdivision > 6) throw core::InputError("nonlinear loads: expected a subdivision from 0 to 6, found " + std::to_string(subdivision));
  vertices_ = hull.vertices;
  for (const auto& p : hull.panels) {
    if (p.is_triangle()) {
      tri_.push_back({p.v[0], p.v[1], p.v[2]});
      continue;
    }
    // A flat quad as two triangles; a warped one as four about its vertex mean (as the
    // hydrostatics take it).
    const auto g = hull.Geometry(static_cast<std::size_t>(&p - hull.panels.data()));
    if (g.warp <= 1e-9 * g.diameter) {
      tri_.push_back({p.v[0], p.v[1], p.v[2]});
      tri_.push_back({p.v[0], p.v[2], p.v[3]});
      continue;
    }
    Vec3 mean = Vec3::Zero();
    for (int k = 0; k < 4; ++k) mean += hull.vertex(p, k);
    vertices_.push_back(mean / 4.0);
    const int c = static_cast<int>(vertices_.size()) - 1;
    for (int k = 0; k < 4; ++k) tri_.push_back({p.v[k], p.v[(k + 1) % 4], c});
  }
  for (int level = 0; level < subdivision; ++level) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      vertices_.push_back(0.5 * (vertices_[static_cast<std::size_t>(a)] + vertices_[static_cast<std::size_t>(b)]));
      const int m = static_cast<int>(vertices_.size()) - 1;
      mid.emplace(key, m);
      return m;
    };
    std::vector<std::array<int, 3>> finer;
    finer.reserve(tri_.size() * 4);
    for (const auto& t : tri_) {
      const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      finer.push_back({t[0], ab, ca});
      finer.push_back({ab, t[1], bc});
      finer.push_back({ca, bc, t[2]});
      finer.push_back({ab, bc, ca});
    }
    tri_ = std::move(finer);
  }
  // Edges shared between triangles: a wholly wet triangle's edge-midpoint pressures are computed
  // once per edge.
  std::map<std::pair<int, int>, int> index;
  tri_edges_.reserve(tri_.size());
  for (const auto& t : tri_) {
    std::array<int, 3> e{};
    for (int k = 0; k < 3; ++k) {
      const auto key = std::minmax(t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)]);
      auto [it, fresh] = index.emplace(key, static_cast<int>(edges_.size()));
      if (fresh) edges_.push_back({key.first, key.second});
      e[static_cast<std::size_t>(k)] = it->second;
    }
    tri_edges_.push_back(e);
  }
}

namespace {

// The point of edge a -> b where z = eta(x, y): f = z - eta changes sign between the ends
// (fa < 0 <= fb or the reverse). Regula falsi with the Illinois modification on the edge's
// parameter, from the linear estimate, to 1e-9 m in f.
Vec3 Crossing(const Sea& sea, double t, const Vec3& a, double fa, const Vec3& b, double fb) {
  double s0 = 0.0, s1 = 1.0, f0 = fa, f1 = fb;
  Vec3 x = a + (fa / (fa - fb)) * (b - a);
  if (sea.calm()) return x;  // a plane: the linear estimate is exact
  int side = 0;
  for (int it = 0; it < 60; ++it) {
    const double s = s0 + f0 * (s1 - s0) / (f0 - f1);
    x = a + s * (b - a);
    const double f = x.z() - sea.Elevation(x.x(), x.y(), t);
    if (std::abs(f) <= 1e-9) break;
    if ((f < 0.0) == (f0 < 0.0)) {
      s0 = s;
      f0 = f;
      if (side == -1) f1 *= 0.5;
      side = -1;
    } else {
      s1 = s;
      f1 = f;
      if (side == 1) f0 *= 0.5;
      side = 1;
    }
  }
  return x;
}

}  // namespace

PressureLoads HullPressure::Evaluate(const Sea& sea, double t_s, const core::RigidTransform& earth_from_ship, const Vec3& reference_ship) const {
  PressureLoads out;
  const Vec3 o = earth_from_ship.Apply(reference_ship);
  // Vertices in the earth frame and their height above the surface.
  std::vector<Vec3> xe(vertices_.size());
  std::vector<double> f(vertices_.size());
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    xe[i] = earth_from_ship.Apply(vertices_[i]);
    f[i] = xe[i].z() - sea.Elevation(xe[i].x(), xe[i].y(), t_s);
  }
  auto pressure = [&](const Vec3& x) { return sea.PressureAt(x.x(), x.y(), x.z(), t_s); };
  // One flat wet triangle: -n times the edge-midpoint rule of p and of p (x - o), the pressures at
  // the midpoints of ab, bc and ca given.
  auto add_with = [&](const Vec3& a, const Vec3& b, const Vec3& c, const std::array<double, 3>& p) {
    const Vec3 cross = (b - a).cross(c - a);
    const double area = 0.5 * cross.norm();
    if (area <= 0.0) return;
    const Vec3 n = cross / (2.0 * area);
    const Vec3 moment_arm = p[0] * (0.5 * (a + b) - o) + p[1] * (0.5 * (b + c) - o) + p[2] * (0.5 * (c + a) - o);
    const double w = area / 3.0;
    out.force_n -= w * (p[0] + p[1] + p[2]) * n;
    out.moment_nm -= w * moment_arm.cross(n);
    out.wetted_area_m2 += area;
  };
  auto add = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    add_with(a, b, c, {pressure(0.5 * (a + b)), pressure(0.5 * (b + c)), pressure(0.5 * (c + a))});
  };
  std::vector<double> edge_p(edges_.size(), std::numeric_limits<double>::quiet_NaN());
  auto edge_pressure = [&](int e) {
    double& p = edge_p[static_cast<std::size_t>(e)];
    if (std::isnan(p)) {
      const auto& ed = edges_[static_cast<std::size_t>(e)];
      p = pressure(0.5 * (xe[static_cast<std::size_t>(ed[0])] + xe[static_cast<std::size_t>(ed[1])]));
    }
    return p;
  };
  for (std::size_t ti = 0; ti < tri_.size(); ++ti) {
    const auto& t = tri_[ti];
    const std::array<std::size_t, 3> v{static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2])};
    const bool w0 = f[v[0]] < 0.0, w1 = f[v[1]] < 0.0, w2 = f[v[2]] < 0.0;
    if (!w0 && !w1 && !w2) continue;
    ++out.wet_panels;
    if (w0 && w1 && w2) {
      const auto& e = tri_edges_[ti];
      add_with(xe[v[0]], xe[v[1]], xe[v[2]], {edge_pressure(e[0]), edge_pressure(e[1]), edge_pressure(e[2])});
      continue;
    }
    // Sutherland-Hodgman against f < 0, the crossings on the wave surface.
    std::array<Vec3, 4> poly;
    int np = 0;
    for (int k = 0; k < 3; ++k) {
      const std::size_t a = v[static_cast<std::size_t>(k)], b = v[static_cast<std::size_t>((k + 1) % 3)];
      const bool wa = f[a] < 0.0, wb = f[b] < 0.0;
      if (wa) poly[static_cast<std::size_t>(np++)] = xe[a];
      if (wa != wb) poly[static_cast<std::size_t>(np++)] = Crossing(sea, t_s, xe[a], f[a], xe[b], f[b]);
    }
    for (int k = 1; k + 1 < np; ++k) add(poly[0], poly[static_cast<std::size_t>(k)], poly[static_cast<std::size_t>(k + 1)]);
  }
  return out;
}

}  // namespace breach::runtime
