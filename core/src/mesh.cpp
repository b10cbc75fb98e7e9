#include "breach/core/mesh.h"
#include "breach/core/hash.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

namespace breach::core {

PanelGeometry Mesh::Geometry(std::size_t panel_index) const {
  const Panel& p = panels[panel_index];
  PanelGeometry g;
  const int n = p.size();
  const Vec3& x0 = vertex(p, 0);
  const Vec3& x1 = vertex(p, 1);
  const Vec3& x2 = vertex(p, 2);
  Vec3 vector_area;
  if (n == 3) {
    vector_area = 0.5 * (x1 - x0).cross(x2 - x0);
    g.centroid = (x0 + x1 + x2) / 3.0;
    g.diameter = std::max({(x1 - x0).norm(), (x2 - x1).norm(), (x0 - x2).norm()});
  } else {
    const Vec3& x3 = vertex(p, 3);
    vector_area = 0.5 * (x2 - x0).cross(x3 - x1);
    const double a1 = 0.5 * (x1 - x0).cross(x2 - x0).norm();
    const double a2 = 0.5 * (x2 - x0).cross(x3 - x0).norm();
    const Vec3 c1 = (x0 + x1 + x2) / 3.0;
    const Vec3 c2 = (x0 + x2 + x3) / 3.0;
    g.centroid = (a1 + a2) > 0.0 ? Vec3((a1 * c1 + a2 * c2) / (a1 + a2)) : Vec3((x0 + x1 + x2 + x3) / 4.0);
    g.diameter = std::max({(x1 - x0).norm(), (x2 - x1).norm(), (x3 - x2).norm(), (x0 - x3).norm(),
                           (x2 - x0).norm(), (x3 - x1).norm()});
  }
  g.area = vector_area.norm();
  if (g.area > 0.0) {
    g.normal = vector_area / g.area;
    if (n == 4) {
      const Vec3 mean = (x0 + x1 + x2 + vertex(p, 3)) / 4.0;
      for (int k = 0; k < 4; ++k) g.warp = std::max(g.warp, std::abs((vertex(p, k) - mean).dot(g.normal)));
    }
  }
  return g;
}

void Mesh::Append(const Mesh& other) {
  const auto offset = static_cast<std::int32_t>(vertices.size());
  const bool keep_tags = !tags.empty() || !other.tags.empty();
  if (keep_tags && tags.empty()) tags.assign(panels.size(), 0);
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (Panel p : other.panels) {
    for (auto& v : p.v)
      if (v != Panel::kNoVertex) v += offset;
    panels.push_back(p);
  }
  if (keep_tags) {
    if (other.tags.empty())
      tags.resize(panels.size(), 0);
    else
      tags.insert(tags.end(), other.tags.begin(), other.tags.end());
  }
}

void Mesh::Transform(const RigidTransform& transform) {
  for (auto& x : vertices) x = transform.Apply(x);
}

void Mesh::Scale(double factor) {
  for (auto& x : vertices) x *= factor;
}

void Mesh::FlipAll() {
  for (auto& p : panels) {
    if (p.is_triangle())
      std::swap(p.v[1], p.v[2]);
    else
      std::swap(p.v[1], p.v[3]);
  }
}

void SortCanonically(Mesh& mesh) {
  const std::size_t nv = mesh.vertices.size();
  std::vector<std::size_t> order(nv);
  for (std::size_t i = 0; i < nv; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Vec3 &x = mesh.vertices[a], &y = mesh.vertices[b];
    return std::lexicographical_compare(x.data(), x.data() + 3, y.data(), y.data() + 3);
  });
  std::vector<std::int32_t> renumbered(nv);
  std::vector<Vec3> vertices(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    renumbered[order[i]] = static_cast<std::int32_t>(i);
    vertices[i] = mesh.vertices[order[i]];
  }
  std::vector<Panel> panels = mesh.panels;
  for (auto& p : panels) {
    const int n = p.size();
    for (int k = 0; k < n; ++k) p.v[static_cast<std::size_t>(k)] = renumbered[static_cast<std::size_t>(p.v[static_cast<std::size_t>(k)])];
    std::rotate(p.v.begin(), std::min_element(p.v.begin(), p.v.begin() + n), p.v.begin() + n);
  }
  std::vector<std::size_t> porder(panels.size());
  for (std::size_t i = 0; i < porder.size(); ++i) porder[i] = i;
  const bool tagged = mesh.tags.size() == panels.size();
  std::stable_sort(porder.begin(), porder.end(), [&](std::size_t a, std::size_t b) {
    if (panels[a].v != panels[b].v) return panels[a].v < panels[b].v;
    return tagged && mesh.tags[a] < mesh.tags[b];
  });
  mesh.vertices = std::move(vertices);
  mesh.panels.clear();
  std::vector<std::int32_t> tags;
  for (std::size_t i : porder) {
    mesh.panels.push_back(panels[i]);
    if (tagged) tags.push_back(mesh.tags[i]);
  }
  if (tagged) mesh.tags = std::move(tags);
}

std::string GeometryHash(std::initializer_list<const Mesh*> meshes) {
  Fnv1a h;
  for (const Mesh* m : meshes) {
    const std::size_t n = m->num_panels();
    h.Add(&n, sizeof n);
    for (const auto& v : m->vertices) h.Add(v.data(), 3 * sizeof(double));
    for (const auto& p : m->panels) h.Add(p.v.data(), sizeof(p.v));
  }
  return h.Hex();
}

Mesh Mesh::Mirrored(int axis) const {
  Mesh m = *this;
  for (auto& x : m.vertices) x[axis] = -x[axis];
  m.FlipAll();
  return m;
}

void Mesh::BoundingBox(Vec3* lo, Vec3* hi) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Vec3 a(kInf, kInf, kInf), b(-kInf, -kInf, -kInf);
  for (const auto& p : panels)
    for (int k = 0; k < p.size(); ++k) {
      a = a.cwiseMin(vertex(p, k));
      b = b.cwiseMax(vertex(p, k));
    }
  if (panels.empty()) a = b = Vec3::Zero();
  *lo = a;
  *hi = b;
}

bool PlanarQuad(const Vec3& x0, const Vec3& x1, const Vec3& x2, const Vec3& x3) {
  const Vec3 e1 = x1 - x0, e2 = x2 - x0, e3 = x3 - x0;
  return std::abs(e1.cross(e2).dot(e3)) <= 1e-12 * e1.norm() * e2.norm() * e3.norm();
}

std::vector<std::array<std::int32_t, 3>> SurfaceTriangles(const Mesh& mesh, std::vector<Vec3>& vertices) {
  std::vector<std::array<std::int32_t, 3>> out;
  out.reserve(2 * mesh.panels.size());
  for (const auto& p : mesh.panels) {
    const auto& v = p.v;
    if (p.is_triangle()) {
      out.push_back({v[0], v[1], v[2]});
      continue;
    }
    if (PlanarQuad(mesh.vertex(p, 0), mesh.vertex(p, 1), mesh.vertex(p, 2), mesh.vertex(p, 3))) {
      out.push_back({v[0], v[1], v[2]});
      out.push_back({v[0], v[2], v[3]});
      continue;
    }
    vertices.push_back(0.25 * (mesh.vertex(p, 0) + mesh.vertex(p, 1) + mesh.vertex(p, 2) + mesh.vertex(p, 3)));
    const auto c = static_cast<std::int32_t>(vertices.size() - 1);
    for (std::size_t k = 0; k < 4; ++k) out.push_back({v[k], v[(k + 1) % 4], c});
  }
  return out;
}

MeshIntegrals Integrate(const Mesh& mesh) {
  MeshIntegrals out;
  Vec3 first = Vec3::Zero();
  auto add_triangle = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 s = 0.5 * (b - a).cross(c - a);  // vector area
    out.area += s.norm();
    // Exact over the flat triangle: int x_k dS = centroid_k |S|; int x_k^2 dS from the quadrature
    // (a^2 + b^2 + c^2 + ab + bc + ca) / 6 of a linear field squared.
    for (int k = 0; k < 3; ++k) {
      out.volume[k] += (a[k] + b[k] + c[k]) / 3.0 * s[k];
      const double q = (a[k] * a[k] + b[k] * b[k] + c[k] * c[k] + a[k] * b[k] + b[k] * c[k] + c[k] * a[k]) / 6.0;
      first[k] += q * s[k];
    }
  };
  for (const auto& p : mesh.panels) {
    if (p.is_triangle()) {
      add_triangle(mesh.vertex(p, 0), mesh.vertex(p, 1), mesh.vertex(p, 2));
      continue;
    }
    // A warped quad is the four triangles around its vertex mean: the same surface whichever
    // corner comes first and under mirroring, unlike a split along one diagonal. A planar quad
    // (to round-off) is the same surface as its two triangles, which are cheaper.
    const Vec3 &x0 = mesh.vertex(p, 0), &x1 = mesh.vertex(p, 1), &x2 = mesh.vertex(p, 2), &x3 = mesh.vertex(p, 3);
    if (PlanarQuad(x0, x1, x2, x3)) {
      add_triangle(x0, x1, x2);
      add_triangle(x0, x2, x3);
      continue;
    }
    const Vec3 c = 0.25 * (x0 + x1 + x2 + x3);
    for (int k = 0; k < 4; ++k) add_triangle(mesh.vertex(p, k), mesh.vertex(p, (k + 1) % 4), c);
  }
  for (int k = 0; k < 3; ++k)
    out.volume_centroid[k] = out.volume[0] != 0.0 ? first[k] / (2.0 * out.volume[0]) : 0.0;
  return out;
}

namespace {

std::uint64_t Mix(std::uint64_t h) {
  // splitmix64 finaliser
  h ^= h >> 30;
  h *= 0xBF58476D1CE4E5B9ULL;
  h ^= h >> 27;
  h *= 0x94D049BB133111EBULL;
  return h ^ (h >> 31);
}

using Key = std::array<std::uint64_t, 3>;

// Open-addressing map from a 3 x 64-bit key to the first vertex of a chain (next[] links the
// rest). Far cheaper than std::unordered_map of vectors for millions of vertices.
class ChainTable {
 public:
  explicit ChainTable(std::size_t expected) { Allocate(std::max<std::size_t>(64, expected)); }
  // Slot of key: its head is head(slot) (-1 if the key is new; the slot is then taken by it).
  std::size_t Slot(const Key& key) {
    if (2 * (size_ + 1) > keys_.size()) Grow();
    std::size_t i = Hash(key) & mask_;
    while (heads_[i] >= 0 && keys_[i] != key) i = (i + 1) & mask_;
    if (heads_[i] < 0) {
      keys_[i] = key;
      ++size_;
      heads_[i] = kReserved;
    }
    return i;
  }
  // Head of key without inserting it, or -1.
  std::int32_t Find(const Key& key) const {
    std::size_t i = Hash(key) & mask_;
    while (heads_[i] != kEmpty) {
      if (keys_[i] == key) return heads_[i];
      i = (i + 1) & mask_;
    }
    return -1;
  }
  std::int32_t& head(std::size_t slot) { return heads_[slot]; }

 private:
  static constexpr std::int32_t kEmpty = -1;
  static constexpr std::int32_t kReserved = -2;  // taken, head not yet set by the caller
  static std::size_t Hash(const Key& k) { return static_cast<std::size_t>(Mix(k[0] ^ Mix(k[1] ^ Mix(k[2])))); }
  void Allocate(std::size_t n) {
    std::size_t cap = 64;
    while (cap < 2 * n) cap <<= 1;
    mask_ = cap - 1;
    keys_.assign(cap, Key{});
    heads_.assign(cap, kEmpty);
    size_ = 0;
  }
  void Grow() {
    std::vector<Key> keys = std::move(keys_);
    std::vector<std::int32_t> heads = std::move(heads_);
    Allocate(keys.size());
    for (std::size_t j = 0; j < keys.size(); ++j) {
      if (heads[j] == kEmpty) continue;
      std::size_t i = Hash(keys[j]) & mask_;
      while (heads_[i] != kEmpty) i = (i + 1) & mask_;
      keys_[i] = keys[j];
      heads_[i] = heads[j];
      ++size_;
    }
  }
  std::size_t mask_ = 0, size_ = 0;
  std::vector<Key> keys_;
  std::vector<std::int32_t> heads_;
};

std::uint64_t Bits(double v) {
  if (v == 0.0) v = 0.0;  // -0 and +0 are the same point
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

}  // namespace

std::size_t MergeVertices(Mesh& mesh, double tolerance) {
  const std::size_t n = mesh.vertices.size();
  std::vector<std::int32_t> rep(n);
  std::vector<std::uint8_t> used(n, 0);
  for (const auto& p : mesh.panels)
    for (int k = 0; k < p.size(); ++k) used[static_cast<std::size_t>(p.v[k])] = 1;

  ChainTable table(n / 8);  // grows as needed; STL files repeat each corner about six times
  if (tolerance <= 0.0) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!used[i]) continue;
      const Vec3& x = mesh.vertices[i];
      const std::size_t slot = table.Slot({Bits(x[0]), Bits(x[1]), Bits(x[2])});
      if (table.head(slot) < 0) table.head(slot) = static_cast<std::int32_t>(i);
      rep[i] = table.head(slot);
    }
  } else {
    // Cells 8 tolerances wide: a partner within tolerance is in the point's own cell, or in the
    // neighbour across a cell face the point is within tolerance of (usually none).
    const double cell = 8.0 * tolerance;
    const double tol2 = tolerance * tolerance;
    std::vector<std::int32_t> next(n, -1);
    auto key_of = [](std::int64_t a, std::int64_t b, std::int64_t c) {
      return std::array<std::uint64_t, 3>{static_cast<std::uint64_t>(a), static_cast<std::uint64_t>(b), static_cast<std::uint64_t>(c)};
    };
    for (std::size_t i = 0; i < n; ++i) {
      if (!used[i]) continue;
      const Vec3& x = mesh.vertices[i];
      std::int64_t c[3];
      int lo[3], hi[3];
      for (int k = 0; k < 3; ++k) {
        const double f = x[k] / cell;
        c[k] = static_cast<std::int64_t>(std::floor(f));
        const double frac = (f - static_cast<double>(c[k])) * cell;
        lo[k] = frac < tolerance ? -1 : 0;
        hi[k] = frac > cell - tolerance ? 1 : 0;
      }
      std::int32_t found = -1;
      for (int di = lo[0]; di <= hi[0] && found < 0; ++di)
        for (int dj = lo[1]; dj <= hi[1] && found < 0; ++dj)
          for (int dk = lo[2]; dk <= hi[2] && found < 0; ++dk)
            for (std::int32_t r = table.Find(key_of(c[0] + di, c[1] + dj, c[2] + dk)); r >= 0; r = next[static_cast<std::size_t>(r)])
              if ((mesh.vertices[static_cast<std::size_t>(r)] - x).squaredNorm() <= tol2) {
                found = r;
                break;
              }
      if (found >= 0) {
        rep[i] = found;
      } else {
        rep[i] = static_cast<std::int32_t>(i);
        const std::size_t slot = table.Slot(key_of(c[0], c[1], c[2]));
        next[i] = table.head(slot) >= 0 ? table.head(slot) : -1;
        table.head(slot) = static_cast<std::int32_t>(i);
      }
    }
  }

  // Renumber the representatives compactly, in order of first appearance.
  std::vector<std::int32_t> new_index(n, -1);
  std::vector<Vec3> kept;
  kept.reserve(n);
  std::size_t used_count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!used[i]) continue;
    ++used_count;
    const auto r = static_cast<std::size_t>(rep[i]);
    if (new_index[r] < 0) {
      new_index[r] = static_cast<std::int32_t>(kept.size());
      kept.push_back(mesh.vertices[r]);
    }
  }
  for (auto& p : mesh.panels) {
    std::array<std::int32_t, 4> out{Panel::kNoVertex, Panel::kNoVertex, Panel::kNoVertex, Panel::kNoVertex};
    int m = 0;
    for (int k = 0; k < p.size(); ++k) {
      const std::int32_t v = new_index[static_cast<std::size_t>(rep[static_cast<std::size_t>(p.v[k])])];
      if (m > 0 && out[static_cast<std::size_t>(m - 1)] == v) continue;
      out[static_cast<std::size_t>(m++)] = v;
    }
    if (m > 1 && out[static_cast<std::size_t>(m - 1)] == out[0]) --m;
    // A panel left with fewer than 3 distinct corners keeps its (repeated) corners so that the
    // checker can report it as degenerate rather than it silently vanishing.
    if (m >= 3) {
      p.v = out;
      if (m == 3) p.v[3] = Panel::kNoVertex;
    } else {
      for (int k = 0; k < p.size(); ++k)
        p.v[static_cast<std::size_t>(k)] = new_index[static_cast<std::size_t>(rep[static_cast<std::size_t>(p.v[k])])];
    }
  }
  mesh.vertices = std::move(kept);
  return used_count - mesh.vertices.size();
}

}  // namespace breach::core
