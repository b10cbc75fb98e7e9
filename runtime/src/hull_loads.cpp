#include "breach/runtime/hull_loads.h"

#include <algorithm>
#include <array>
#include <cstdint>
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
  for (const auto& t : core::SurfaceTriangles(hull, vertices_)) tri_.push_back({t[0], t[1], t[2]});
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
  // Clusters: the triangles sorted by the Morton code of their centroids in the hull's bounding
  // box, cut into runs of kClusterSize.
  {
    constexpr std::size_t kClusterSize = 32;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max()), hi = -lo;
    for (const auto& v : vertices_) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const Vec3 span = (hi - lo).cwiseMax(Vec3::Constant(1e-9));
    auto spread = [](std::uint64_t x) {  // 21 bits to every third of 63
      x &= 0x1fffff;
      x = (x | x << 32) & 0x1f00000000ffffULL;
      x = (x | x << 16) & 0x1f0000ff0000ffULL;
      x = (x | x << 8) & 0x100f00f00f00f00fULL;
      x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
      x = (x | x << 2) & 0x1249249249249249ULL;
      return x;
    };
    std::vector<std::pair<std::uint64_t, std::size_t>> key(tri_.size());
    for (std::size_t i = 0; i < tri_.size(); ++i) {
      const auto& t = tri_[i];
      const Vec3 c = (vertices_[static_cast<std::size_t>(t[0])] + vertices_[static_cast<std::size_t>(t[1])] + vertices_[static_cast<std::size_t>(t[2])]) / 3.0;
      const Vec3 u = (c - lo).cwiseQuotient(span) * 2097151.0;
      key[i] = {spread(static_cast<std::uint64_t>(u.x())) | spread(static_cast<std::uint64_t>(u.y())) << 1 | spread(static_cast<std::uint64_t>(u.z())) << 2, i};
    }
    std::sort(key.begin(), key.end());
    std::vector<std::array<int, 3>> sorted(tri_.size());
    for (std::size_t i = 0; i < key.size(); ++i) sorted[i] = tri_[key[i].second];
    tri_ = std::move(sorted);
    for (std::size_t first = 0; first < tri_.size(); first += kClusterSize) {
      Cluster c;
      c.first = first;
      c.count = std::min(kClusterSize, tri_.size() - first);
      c.first_vertex = cluster_vertices_.size();
      Vec3 blo = Vec3::Constant(std::numeric_limits<double>::max()), bhi = -blo;
      for (std::size_t i = first; i < first + c.count; ++i)
        for (int v : tri_[i]) {
          cluster_vertices_.push_back(v);
          blo = blo.cwiseMin(vertices_[static_cast<std::size_t>(v)]);
          bhi = bhi.cwiseMax(vertices_[static_cast<std::size_t>(v)]);
        }
      std::sort(cluster_vertices_.begin() + static_cast<std::ptrdiff_t>(c.first_vertex), cluster_vertices_.end());
      cluster_vertices_.erase(std::unique(cluster_vertices_.begin() + static_cast<std::ptrdiff_t>(c.first_vertex), cluster_vertices_.end()), cluster_vertices_.end());
      c.vertex_count = cluster_vertices_.size() - c.first_vertex;
      c.centre = 0.5 * (blo + bhi);
      for (std::size_t k = c.first_vertex; k < cluster_vertices_.size(); ++k)
        c.radius = std::max(c.radius, (vertices_[static_cast<std::size_t>(cluster_vertices_[k])] - c.centre).norm());
      clusters_.push_back(c);
    }
  }
  // Edges shared between triangles: a cut edge's crossing is found once per evaluation.
  std::map<std::pair<int, int>, int> index;
  tri_edges_.reserve(tri_.size());
  for (const auto& t : tri_) {
    std::array<int, 3> e{};
    for (std::size_t k = 0; k < 3; ++k) {
      const auto key = std::minmax(t[k], t[(k + 1) % 3]);
      auto [it, fresh] = index.emplace(key, static_cast<int>(edges_.size()));
      if (fresh) edges_.push_back({key.first, key.second});
      e[k] = it->second;
    }
    tri_edges_.push_back(e);
  }
  // Per triangle, in the ship frame: its vector area over 3 and the moment weights of its
  // vertices about the ship origin, m_i = (A / 12) (x_i + x_a + x_b + x_c) x n, so that a pressure
  // linear between vertex values p_i gives -sum p_i S / 3 and -sum p_i m_i.
  weights_.reserve(tri_.size());
  for (const auto& t : tri_) {
    const Vec3& a = vertices_[static_cast<std::size_t>(t[0])];
    const Vec3& b = vertices_[static_cast<std::size_t>(t[1])];
    const Vec3& c = vertices_[static_cast<std::size_t>(t[2])];
    const Vec3 s = 0.5 * (b - a).cross(c - a);  // A n
    TriangleWeights w;
    w.area = s.norm();
    w.area_vector_3 = s / 3.0;
    const Vec3 sum = a + b + c;
    w.moment[0] = (a + sum).cross(s) / 12.0;
    w.moment[1] = (b + sum).cross(s) / 12.0;
    w.moment[2] = (c + sum).cross(s) / 12.0;
    weights_.push_back(w);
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

namespace {

// Per-thread work arrays of Evaluate, reused between calls: a vertex's entry is current when its
// stamp equals this call's (the counter only grows, so entries of earlier calls, of any hull, are
// stale).
struct LoadScratch {
  std::vector<Vec3> xe;
  std::vector<double> f, p;
  std::vector<std::uint32_t> stamp_of;
  std::vector<Vec3> crossing;  // per edge: where the surface cuts it
  std::vector<std::uint32_t> crossing_stamp;
  std::uint32_t stamp = 0;
};

// -integral p n dA and -integral p (x - o) x n dA over the flat triangle abc for p linear between
// its vertex values: int phi_i phi_j dA = A (1 + delta_ij) / 12.
void AddLinear(const Vec3& a, const Vec3& b, const Vec3& c, double pa, double pb, double pc, const Vec3& o, PressureLoads& out) {
  const Vec3 s = 0.5 * (b - a).cross(c - a);
  const double area = s.norm();
  if (area <= 0.0) return;
  const double sum_p = pa + pb + pc;
  const Vec3 arm = pa * (a - o) + pb * (b - o) + pc * (c - o) + sum_p * (a + b + c - 3.0 * o);
  out.force_n -= (sum_p / 3.0) * s;
  out.moment_nm -= arm.cross(s) / 12.0;
  out.wetted_area_m2 += area;
}

}  // namespace

PressureLoads HullPressure::Evaluate(const Sea& sea, double t_s, const core::RigidTransform& earth_from_ship, const Vec3& reference_ship) const {
  PressureLoads out;
  const Vec3 o = earth_from_ship.Apply(reference_ship);
  thread_local LoadScratch w;
  if (w.xe.size() < vertices_.size()) {
    w.xe.resize(vertices_.size());
    w.f.resize(vertices_.size());
    w.p.resize(vertices_.size());
    w.stamp_of.resize(vertices_.size(), 0);
  }
  if (w.crossing.size() < edges_.size()) {
    w.crossing.resize(edges_.size());
    w.crossing_stamp.resize(edges_.size(), 0);
  }
  if (++w.stamp == 0) {  // wrapped: every entry stale
    std::fill(w.stamp_of.begin(), w.stamp_of.end(), 0);
    std::fill(w.crossing_stamp.begin(), w.crossing_stamp.end(), 0);
    w.stamp = 1;
  }
  const std::uint32_t now = w.stamp;
  auto& xe = w.xe;
  auto& f = w.f;
  auto& p = w.p;
  // The wholly wet triangles summed in the ship frame about the ship origin.
  Vec3 force_ship = Vec3::Zero(), moment_ship = Vec3::Zero();
  // No point of the surface is higher than the sum of the amplitudes.
  const double crest = sea.CrestBound();
  for (const auto& cl : clusters_) {
    if (earth_from_ship.Apply(cl.centre).z() - cl.radius > crest) continue;  // wholly dry
    // Vertices in the earth frame, their height above the surface and the pressure there.
    for (std::size_t k = cl.first_vertex; k < cl.first_vertex + cl.vertex_count; ++k) {
      const auto vi = static_cast<std::size_t>(cluster_vertices_[k]);
      if (w.stamp_of[vi] == now) continue;
      xe[vi] = earth_from_ship.Apply(vertices_[vi]);
      double eta = 0.0;
      p[vi] = sea.PressureAt(xe[vi].x(), xe[vi].y(), xe[vi].z(), t_s, &eta);
      f[vi] = xe[vi].z() - eta;
      w.stamp_of[vi] = now;
    }
    for (std::size_t ti = cl.first; ti < cl.first + cl.count; ++ti) {
      const auto& t = tri_[ti];
      const std::array<std::size_t, 3> v{static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2])};
      const bool w0 = f[v[0]] < 0.0, w1 = f[v[1]] < 0.0, w2 = f[v[2]] < 0.0;
      if (!w0 && !w1 && !w2) continue;
      ++out.wet_panels;
      if (w0 && w1 && w2) {
        const auto& tw = weights_[ti];
        force_ship -= (p[v[0]] + p[v[1]] + p[v[2]]) * tw.area_vector_3;
        moment_ship -= p[v[0]] * tw.moment[0] + p[v[1]] * tw.moment[1] + p[v[2]] * tw.moment[2];
        out.wetted_area_m2 += tw.area;
        continue;
      }
      // Sutherland-Hodgman against f < 0, the crossings on the wave surface (total pressure 0).
      std::array<Vec3, 4> poly;
      std::array<double, 4> pp{};
      int np = 0;
      for (int k = 0; k < 3; ++k) {
        const std::size_t a = v[static_cast<std::size_t>(k)], b = v[static_cast<std::size_t>((k + 1) % 3)];
        const bool wa = f[a] < 0.0, wb = f[b] < 0.0;
        if (wa) {
          pp[static_cast<std::size_t>(np)] = p[a];
          poly[static_cast<std::size_t>(np++)] = xe[a];
        }
        if (wa != wb) {
          // Found from the edge's lower vertex index, so both its triangles get the same point.
          const auto e = static_cast<std::size_t>(tri_edges_[ti][static_cast<std::size_t>(k)]);
          if (w.crossing_stamp[e] != now) {
            const auto lo = static_cast<std::size_t>(edges_[e][0]), hi = static_cast<std::size_t>(edges_[e][1]);
            w.crossing[e] = Crossing(sea, t_s, xe[lo], f[lo], xe[hi], f[hi]);
            w.crossing_stamp[e] = now;
          }
          pp[static_cast<std::size_t>(np)] = 0.0;
          poly[static_cast<std::size_t>(np++)] = w.crossing[e];
        }
      }
      for (int k = 1; k + 1 < np; ++k) {
        const auto k1 = static_cast<std::size_t>(k), k2 = static_cast<std::size_t>(k + 1);
        AddLinear(poly[0], poly[k1], poly[k2], pp[0], pp[k1], pp[k2], o, out);
      }
    }
  }
  // The ship-frame sums to the earth frame, the moment about the reference point.
  const core::Mat3& r = earth_from_ship.rotation;
  out.force_n += r * force_ship;
  out.moment_nm += r * (moment_ship - reference_ship.cross(force_ship));
  return out;
}

}  // namespace breach::runtime
