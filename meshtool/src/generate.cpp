#include "breach/meshtool/generate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>
#include <vector>

#include "breach/core/error.h"
#include "breach/core/units.h"

namespace breach::meshtool {

using core::InputError;
using core::Mesh;
using core::Panel;
using core::Vec3;
using core::kPi;

namespace {

void RequireCounts(std::initializer_list<int> counts, const char* what) {
  for (int c : counts)
    if (c < 1) throw InputError(std::string(what) + ": every panel count must be at least 1");
}

std::int32_t Add(Mesh& m, const Vec3& x) {
  m.vertices.push_back(x);
  return static_cast<std::int32_t>(m.vertices.size() - 1);
}

// A structured grid of (nu+1) x (nv+1) points f(u, v), u, v in [0, 1], as quads whose normal is
// (df/du) x (df/dv).
void Grid(Mesh& m, int nu, int nv, const auto& f) {
  std::vector<std::int32_t> id(static_cast<std::size_t>((nu + 1) * (nv + 1)));
  for (int i = 0; i <= nu; ++i)
    for (int j = 0; j <= nv; ++j)
      id[static_cast<std::size_t>(i * (nv + 1) + j)] = Add(m, f(double(i) / nu, double(j) / nv));
  auto at = [&](int i, int j) { return id[static_cast<std::size_t>(i * (nv + 1) + j)]; };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) m.panels.push_back(Panel::Quad(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)));
}

// Disc at height z, radius r, n_theta segments, n_r rings; normal +z if up else -z.
void Disc(Mesh& m, double r, double z, int n_theta, int n_r, bool up) {
  const auto centre = Add(m, Vec3(0, 0, z));
  std::vector<std::vector<std::int32_t>> ring(static_cast<std::size_t>(n_r) + 1);
  for (int k = 1; k <= n_r; ++k)
    for (int t = 0; t < n_theta; ++t) {
      const double a = 2 * kPi * t / n_theta, rr = r * k / n_r;
      ring[static_cast<std::size_t>(k)].push_back(Add(m, Vec3(rr * std::cos(a), rr * std::sin(a), z)));
    }
  for (int t = 0; t < n_theta; ++t) {
    const int t1 = (t + 1) % n_theta;
    auto r1 = ring[1];
    if (up)
      m.panels.push_back(Panel::Triangle(centre, r1[static_cast<std::size_t>(t)], r1[static_cast<std::size_t>(t1)]));
    else
      m.panels.push_back(Panel::Triangle(centre, r1[static_cast<std::size_t>(t1)], r1[static_cast<std::size_t>(t)]));
    for (int k = 1; k < n_r; ++k) {
      const auto& a = ring[static_cast<std::size_t>(k)];
      const auto& b = ring[static_cast<std::size_t>(k + 1)];
      const auto i0 = static_cast<std::size_t>(t), i1 = static_cast<std::size_t>(t1);
      if (up)
        m.panels.push_back(Panel::Quad(a[i0], b[i0], b[i1], a[i1]));
      else
        m.panels.push_back(Panel::Quad(a[i0], a[i1], b[i1], b[i0]));
    }
  }
}

}  // namespace

Mesh GenerateDisc(double r, double z, int n_theta, int n_r, bool edge_clustered) {
  RequireCounts({n_theta, n_r}, "disc");
  if (n_theta < 3) throw InputError("disc: n_theta must be at least 3");
  if (!(r > 0.0) || !std::isfinite(r) || !std::isfinite(z)) throw InputError("disc: the radius must be positive and finite and z finite");
  Mesh m;
  if (!edge_clustered) {
    Disc(m, r, z, n_theta, n_r, true);
    return m;
  }
  const auto centre = Add(m, Vec3(0, 0, z));
  std::vector<std::vector<std::int32_t>> ring(static_cast<std::size_t>(n_r) + 1);
  for (int k = 1; k <= n_r; ++k) {
    const double rr = r * std::sin(0.5 * kPi * k / n_r);
    for (int t = 0; t < n_theta; ++t) {
      const double a = 2 * kPi * t / n_theta;
      ring[static_cast<std::size_t>(k)].push_back(Add(m, Vec3(rr * std::cos(a), rr * std::sin(a), z)));
    }
  }
  for (int t = 0; t < n_theta; ++t) {
    const auto i0 = static_cast<std::size_t>(t), i1 = static_cast<std::size_t>((t + 1) % n_theta);
    m.panels.push_back(Panel::Triangle(centre, ring[1][i0], ring[1][i1]));
    for (std::size_t k = 1; k < static_cast<std::size_t>(n_r); ++k) m.panels.push_back(Panel::Quad(ring[k][i0], ring[k + 1][i0], ring[k + 1][i1], ring[k][i1]));
  }
  return m;
}

Mesh GenerateBox(const Vec3& lo, const Vec3& hi, int nx, int ny, int nz) {
  RequireCounts({nx, ny, nz}, "box");
  if (!((hi - lo).minCoeff() > 0)) throw InputError("box: every dimension must be positive");
  Mesh m;
  const Vec3 d = hi - lo;
  auto lerp = [&](int axis, double t) { return lo[axis] + t * d[axis]; };
  // Each face as a grid with (du x dv) pointing outward.
  Grid(m, ny, nx, [&](double u, double v) { return Vec3(lerp(0, v), lerp(1, u), lo.z()); });  // bottom, -z
  Grid(m, nx, ny, [&](double u, double v) { return Vec3(lerp(0, u), lerp(1, v), hi.z()); });  // top, +z
  Grid(m, nx, nz, [&](double u, double v) { return Vec3(lerp(0, u), lo.y(), lerp(2, v)); });  // y-, -y
  Grid(m, nz, nx, [&](double u, double v) { return Vec3(lerp(0, v), hi.y(), lerp(2, u)); });  // y+, +y
  Grid(m, nz, ny, [&](double u, double v) { return Vec3(lo.x(), lerp(1, v), lerp(2, u)); });  // x-, -x
  Grid(m, ny, nz, [&](double u, double v) { return Vec3(hi.x(), lerp(1, u), lerp(2, v)); });  // x+, +x
  core::MergeVertices(m, 1e-12 * d.norm());
  return m;
}

Mesh GenerateCylinder(double r, double zb, double zt, int n_theta, int n_z, int n_r, bool open_top) {
  RequireCounts({n_theta, n_z, n_r}, "cylinder");
  if (n_theta < 3) throw InputError("cylinder: at least 3 segments around");
  if (!(r > 0 && zt > zb)) throw InputError("cylinder: radius must be positive and top above bottom");
  Mesh m;
  Grid(m, n_theta, n_z, [&](double u, double v) {
    const double a = 2 * kPi * u;
    return Vec3(r * std::cos(a), r * std::sin(a), zb + v * (zt - zb));
  });
  Disc(m, r, zb, n_theta, n_r, false);
  if (!open_top) Disc(m, r, zt, n_theta, n_r, true);
  core::MergeVertices(m, 1e-12 * std::max(r, zt - zb));
  return m;
}

Mesh GenerateSphere(double r, const Vec3& c, int n_lat, int n_lon) {
  RequireCounts({n_lat, n_lon}, "sphere");
  if (n_lat < 2 || n_lon < 3) throw InputError("sphere: at least 2 bands and 3 segments");
  if (!(r > 0)) throw InputError("sphere: radius must be positive");
  Mesh m;
  // u: longitude, v: colatitude from the south pole up; (du x dv) points outward.
  Grid(m, n_lon, n_lat, [&](double u, double v) {
    const double lon = 2 * kPi * u, colat = kPi * (1.0 - v);
    return Vec3(c.x() + r * std::sin(colat) * std::cos(lon), c.y() + r * std::sin(colat) * std::sin(lon), c.z() + r * std::cos(colat));
  });
  core::MergeVertices(m, 1e-12 * r);  // the pole rows collapse to triangles
  return m;
}

Mesh GenerateHemisphere(double r, int n_lat, int n_lon, bool closed, int n_r) {
  RequireCounts({n_lat, n_lon}, "hemisphere");
  if (n_lon < 3) throw InputError("hemisphere: at least 3 segments around");
  if (!(r > 0)) throw InputError("hemisphere: radius must be positive");
  Mesh m;
  Grid(m, n_lon, n_lat, [&](double u, double v) {
    const double lon = 2 * kPi * u, polar = 0.5 * kPi * v;  // v = 0 at the south pole, 1 at the waterline
    return Vec3(r * std::sin(polar) * std::cos(lon), r * std::sin(polar) * std::sin(lon), -r * std::cos(polar));
  });
  if (closed) Disc(m, r, 0.0, n_lon, std::max(1, n_r), true);
  core::MergeVertices(m, 1e-12 * r);
  return m;
}

Mesh GenerateWigley(double L, double B, double T, int nx, int nz, bool closed) {
  RequireCounts({nx, nz}, "wigley");
  if (!(L > 0 && B > 0 && T > 0)) throw InputError("wigley: length, beam and draft must be positive");
  Mesh m;
  auto half_breadth = [&](double x, double z) { return 0.5 * B * (1 - std::pow(2 * x / L, 2)) * (1 - std::pow(z / T, 2)); };
  // Port side (y >= 0): u along x, v down from the waterline to the keel; normal du x dv = +y.
  Grid(m, nx, nz, [&](double u, double v) {
    const double x = -0.5 * L + u * L, z = -T * v;
    return Vec3(x, half_breadth(x, z), z);
  });
  Grid(m, nz, nx, [&](double u, double v) {
    const double x = -0.5 * L + v * L, z = -T * u;
    return Vec3(x, -half_breadth(x, z), z);
  });
  if (closed) {
    // Deck at z = 0 between the two waterlines; normal +z.
    Grid(m, nx, 2, [&](double u, double v) {
      const double x = -0.5 * L + u * L, y = half_breadth(x, 0.0) * (2 * v - 1);
      return Vec3(x, y, 0.0);
    });
  }
  // Keel and the two ends collapse onto the centre plane: merge, then drop the zero-area slivers.
  core::MergeVertices(m, 1e-9 * L);
  std::vector<Panel> kept;
  for (std::size_t i = 0; i < m.num_panels(); ++i)
    if (m.Geometry(i).area > 1e-14 * L * T) kept.push_back(m.panels[i]);
  m.panels = std::move(kept);
  core::MergeVertices(m, 0.0);
  return m;
}

Mesh GenerateRoro(const RoroParticulars& p, double h) {
  if (!(h > 0)) throw InputError("roro: the panel size must be positive");
  if (!(p.length_m > 0 && p.beam_m > 0 && p.top_m > p.bulkhead_deck_m && p.bulkhead_deck_m > p.bilge_radius_m &&
        p.bilge_radius_m > 0 && 2 * p.bilge_radius_m < p.beam_m))
    throw InputError("roro: inconsistent particulars (need top > bulkhead deck > bilge radius > 0, 2 bilge radius < beam)");
  const double L = p.length_m, b = 0.5 * p.beam_m, D = p.top_m, rb = p.bilge_radius_m;

  // Waterline half-breadth ratio s(x) in (0, 1]: 1 in the parallel midbody, smooth to the ends.
  auto s_of_x = [&](double x) {
    const double xa = p.midbody_start * L, xf = p.midbody_end * L;
    if (x < xa) {
      const double u = 1.0 - x / xa;
      return p.transom_breadth_ratio + (1.0 - p.transom_breadth_ratio) * (1.0 - u * u * u);
    }
    if (x > xf) {
      const double u = (x - xf) / (L - xf);
      return 1.0 - (1.0 - p.stem_breadth_ratio) * std::pow(u, 1.8);
    }
    return 1.0;
  };
  // Height of the keel above the baseline: 0 amidships, rising to the transom and to the forefoot.
  auto keel_of_x = [&](double x) {
    const double xr = p.run_start * L, xf = p.forefoot_start * L;
    if (x < xr) return p.transom_bottom_m * std::pow(1.0 - x / xr, 2.0);
    if (x > xf) return p.forefoot_height_m * std::pow((x - xf) / (L - xf), 2.0);
    return 0.0;
  };

  // Midship half-section on the port side (y >= 0): from the keel round the bilge, up the side and
  // across the top to the centreline.
  struct SectionPoint {
    double y, z;
    int tag;
  };
  std::vector<SectionPoint> half;
  const double flat = b - rb;
  const int n_flat = std::max(2, static_cast<int>(std::ceil(flat / h)));
  const int n_bilge = std::max(3, static_cast<int>(std::ceil(0.5 * kPi * rb / h)));
  const int n_side_low = std::max(2, static_cast<int>(std::ceil((p.bulkhead_deck_m - rb) / h)));
  const int n_side_high = std::max(2, static_cast<int>(std::ceil((D - p.bulkhead_deck_m) / h)));
  const int n_top = std::max(2, static_cast<int>(std::ceil(b / h)));
  for (int i = 0; i < n_flat; ++i) half.push_back({flat * i / n_flat, 0.0, kTagShell});
  for (int i = 0; i < n_bilge; ++i) {
    const double a = -0.5 * kPi + 0.5 * kPi * i / n_bilge;
    half.push_back({flat + rb * std::cos(a), rb + rb * std::sin(a), kTagShell});
  }
  for (int i = 0; i < n_side_low; ++i) half.push_back({b, rb + (p.bulkhead_deck_m - rb) * i / n_side_low, kTagShell});
  for (int i = 0; i < n_side_high; ++i)
    half.push_back({b, p.bulkhead_deck_m + (D - p.bulkhead_deck_m) * i / n_side_high, kTagSuperstructure});
  for (int i = 0; i < n_top; ++i) half.push_back({b * (1.0 - double(i) / n_top), D, kTagDeck});
  // Full ring: keel -> port side -> top centre -> starboard side -> back to the keel.
  std::vector<SectionPoint> ring = half;  // keel -> port side -> top centre
  ring.push_back({0.0, D, kTagDeck});
  for (int i = static_cast<int>(half.size()) - 1; i >= 1; --i) {
    SectionPoint q = half[static_cast<std::size_t>(i)];
    q.y = -q.y;
    ring.push_back(q);  // top centre -> starboard -> back towards the keel
  }
  const std::size_t nr = ring.size();

  // Stations: uniform spacing near h, denser nowhere (fine ends are resolved by h itself).
  const int n_stations = std::max(8, static_cast<int>(std::ceil(L / h)));
  Mesh m;
  std::vector<std::vector<std::int32_t>> ids(static_cast<std::size_t>(n_stations) + 1);
  for (int i = 0; i <= n_stations; ++i) {
    const double x = L * i / n_stations;
    const double s = s_of_x(x), zk = keel_of_x(x);
    for (const auto& q : ring) {
      // Flare: the section narrows towards the keel at the fine ends (s^(1 + 0.8 (1 - z/D))).
      const double zeta = q.z / D;
      const double sy = std::pow(s, 1.0 + 0.8 * (1.0 - zeta));
      const double z = zk + q.z * (D - zk) / D;
      ids[static_cast<std::size_t>(i)].push_back(Add(m, Vec3(x, q.y * sy, z)));
    }
  }
  for (int i = 0; i < n_stations; ++i)
    for (std::size_t k = 0; k < nr; ++k) {
      const std::size_t k1 = (k + 1) % nr;
      const auto& a = ids[static_cast<std::size_t>(i)];
      const auto& c = ids[static_cast<std::size_t>(i + 1)];
      // The ring runs keel -> port -> top -> starboard, so (d ring) x (dx) points outward.
      m.panels.push_back(Panel::Quad(a[k], a[k1], c[k1], c[k]));
      const int tag = (ring[k].tag == kTagDeck && ring[k1].tag == kTagDeck) ? kTagDeck
                      : (ring[k].tag == kTagDeck || ring[k1].tag == kTagDeck) ? kTagSuperstructure
                                                                                : std::max(ring[k].tag, ring[k1].tag);
      m.tags.push_back(tag);
    }
  // End caps: fans from the section's centroid (star-shaped sections).
  auto cap = [&](int station, bool aft, int tag) {
    const auto& id = ids[static_cast<std::size_t>(station)];
    Vec3 c = Vec3::Zero();
    for (auto v : id) c += m.vertices[static_cast<std::size_t>(v)];
    c /= static_cast<double>(id.size());
    const auto ci = Add(m, c);
    for (std::size_t k = 0; k < nr; ++k) {
      const std::size_t k1 = (k + 1) % nr;
      if (aft)
        m.panels.push_back(Panel::Triangle(ci, id[k1], id[k]));
      else
        m.panels.push_back(Panel::Triangle(ci, id[k], id[k1]));
      m.tags.push_back(tag);
    }
  };
  cap(0, true, kTagTransom);
  if (p.stem_breadth_ratio > 0.0) {
    cap(n_stations, false, kTagStem);
    return m;
  }
  // A sharp stem: the last section collapses onto the centre plane. Merge its port and starboard
  // points, then drop the panels that collapsed to a line.
  core::MergeVertices(m, 1e-9 * L);
  Mesh sharp;
  sharp.vertices = m.vertices;
  for (std::size_t i = 0; i < m.num_panels(); ++i) {
    if (!(m.Geometry(i).area > 1e-12 * L * L)) continue;
    sharp.panels.push_back(m.panels[i]);
    sharp.tags.push_back(m.tags[i]);
  }
  core::MergeVertices(sharp, 0.0);
  return sharp;
}

core::Mesh Triangulate(const core::Mesh& mesh) {
  core::Mesh out;
  out.vertices = mesh.vertices;
  const bool tagged = mesh.tags.size() == mesh.panels.size();
  for (std::size_t i = 0; i < mesh.panels.size(); ++i) {
    const core::Panel& p = mesh.panels[i];
    const auto& v = p.v;
    std::size_t pieces = 1;
    if (p.is_triangle()) {
      out.panels.push_back(p);
    } else {
      auto x = [&](int k) { return mesh.vertices[static_cast<std::size_t>(v[static_cast<std::size_t>(k)])]; };
      if ((x(2) - x(0)).norm() <= (x(3) - x(1)).norm()) {
        out.panels.push_back(core::Panel::Triangle(v[0], v[1], v[2]));
        out.panels.push_back(core::Panel::Triangle(v[0], v[2], v[3]));
      } else {
        out.panels.push_back(core::Panel::Triangle(v[0], v[1], v[3]));
        out.panels.push_back(core::Panel::Triangle(v[1], v[2], v[3]));
      }
      pieces = 2;
    }
    if (tagged)
      for (std::size_t k = 0; k < pieces; ++k) out.tags.push_back(mesh.tags[i]);
  }
  return out;
}

core::Mesh Refine(const core::Mesh& mesh, int levels) {
  core::Mesh out = mesh;
  for (int level = 0; level < levels; ++level) {
    core::Mesh next;
    next.vertices = out.vertices;
    std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> midpoint;
    auto mid = [&](std::int32_t a, std::int32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      next.vertices.push_back(0.5 * (out.vertices[static_cast<std::size_t>(a)] + out.vertices[static_cast<std::size_t>(b)]));
      const auto id = static_cast<std::int32_t>(next.vertices.size() - 1);
      midpoint.emplace(key, id);
      return id;
    };
    const bool tagged = out.tags.size() == out.panels.size();
    for (std::size_t i = 0; i < out.panels.size(); ++i) {
      const core::Panel& p = out.panels[i];
      const auto& v = p.v;
      const std::size_t before = next.panels.size();
      if (p.is_triangle()) {
        const auto ab = mid(v[0], v[1]), bc = mid(v[1], v[2]), ca = mid(v[2], v[0]);
        next.panels.push_back(core::Panel::Triangle(v[0], ab, ca));
        next.panels.push_back(core::Panel::Triangle(ab, v[1], bc));
        next.panels.push_back(core::Panel::Triangle(ca, bc, v[2]));
        next.panels.push_back(core::Panel::Triangle(ab, bc, ca));
      } else {
        const auto ab = mid(v[0], v[1]), bc = mid(v[1], v[2]), cd = mid(v[2], v[3]), da = mid(v[3], v[0]);
        core::Vec3 c = core::Vec3::Zero();
        for (int k = 0; k < 4; ++k) c += 0.25 * out.vertices[static_cast<std::size_t>(v[static_cast<std::size_t>(k)])];
        next.vertices.push_back(c);
        const auto cc = static_cast<std::int32_t>(next.vertices.size() - 1);
        next.panels.push_back({{v[0], ab, cc, da}});
        next.panels.push_back({{ab, v[1], bc, cc}});
        next.panels.push_back({{cc, bc, v[2], cd}});
        next.panels.push_back({{da, cc, cd, v[3]}});
      }
      if (tagged)
        for (std::size_t k = before; k < next.panels.size(); ++k) next.tags.push_back(out.tags[i]);
    }
    out = std::move(next);
  }
  return out;
}

namespace {
int Count(double extent, double h) { return std::max(1, static_cast<int>(std::ceil(extent / h - 1e-9))); }
// Segments around an axis: a multiple of 4, so that the body keeps the planes x = 0 and y = 0
// (the panel method then solves four systems of a quarter of the size).
int CountAround(double circumference, double h) { return 4 * ((Count(circumference, h) + 3) / 4); }
}  // namespace

core::Mesh GenerateShape(const ShapeSpec& a) {
  auto need = [&](double v, const char* name) {
    if (!(v > 0)) throw core::InputError(std::string("mesh generate ") + a.shape + ": --" + name + " must be given and positive");
    return v;
  };
  // The panel count, estimated from the counts before any panel is made.
  auto cap = [&](double estimate) {
    if (estimate > static_cast<double>(a.max_panels)) {
      char msg[320];
      std::snprintf(msg, sizeof msg,
                    "mesh generate %s: about %.3g panels at --panel-size %g m, over the limit of %zu (a dense panel-method "
                    "solve of 40,000 panels already needs 25 GB); give a larger panel size, or raise the limit with "
                    "--max-panels",
                    a.shape.c_str(), estimate, a.panel_size, a.max_panels);
      throw core::InputError(msg);
    }
  };
  if (a.shape == "roro") {
    RoroParticulars p;
    if (a.length > 0) p.length_m = a.length;
    if (a.beam > 0) p.beam_m = a.beam;
    const double hr = a.panel_size > 0 ? a.panel_size : 3.0;
    cap(3.0 * p.length_m * p.beam_m / (hr * hr));  // above its surface (bottom, sides, deck) over h^2
    return GenerateRoro(p, a.panel_size > 0 ? a.panel_size : 3.0);
  }
  const double h = need(a.panel_size, "panel-size");
  if (a.shape == "box") {
    const double L = need(a.length, "length"), B = need(a.beam, "beam"), H = need(a.height, "height");
    const double T = a.draft > 0 ? a.draft : 0.0;
    const double nx = Count(L, h), ny = Count(B, h), nz = Count(H, h);
    cap(2.0 * (nx * ny + nx * nz + ny * nz));
    return GenerateBox(Vec3(-L / 2, -B / 2, -T), Vec3(L / 2, B / 2, H - T), Count(L, h), Count(B, h), Count(H, h));
  }
  if (a.shape == "cylinder") {
    const double R = need(a.radius, "radius"), H = need(a.height, "height");
    const double T = a.draft > 0 ? a.draft : H;
    cap(static_cast<double>(CountAround(2 * core::kPi * R, h)) * (Count(H, h) + 2.0 * Count(R, h)));
    return GenerateCylinder(R, -T, H - T, CountAround(2 * core::kPi * R, h), Count(H, h), Count(R, h),
                                      !a.closed && std::abs(H - T) < 1e-12);
  }
  if (a.shape == "sphere") {
    const double R = need(a.radius, "radius");
    const Vec3 c = a.centre.size() == 3 ? Vec3(a.centre[0], a.centre[1], a.centre[2]) : Vec3::Zero();
    cap(static_cast<double>(Count(core::kPi * R, h)) * CountAround(2 * core::kPi * R, h));
    return GenerateSphere(R, c, Count(core::kPi * R, h), CountAround(2 * core::kPi * R, h));
  }
  if (a.shape == "hemisphere") {
    const double R = need(a.radius, "radius");
    cap(static_cast<double>(CountAround(2 * core::kPi * R, h)) * (Count(0.5 * core::kPi * R, h) + (a.closed ? Count(R, h) : 0)));
    return GenerateHemisphere(R, Count(0.5 * core::kPi * R, h), CountAround(2 * core::kPi * R, h), a.closed, Count(R, h));
  }
  if (a.shape == "wigley") {
    const double L = need(a.length, "length"), B = need(a.beam, "beam"), T = need(a.draft, "draft");
    cap(static_cast<double>(Count(L, h)) * Count(T, h) * 2.0 + (a.closed ? static_cast<double>(Count(L, h)) * Count(B, h) : 0.0));
    return GenerateWigley(L, B, T, Count(L, h), Count(T, h), a.closed);
  }
  throw core::InputError("unknown shape '" + a.shape + "': expected box, cylinder, sphere, hemisphere, wigley or roro");
}

}  // namespace breach::meshtool
