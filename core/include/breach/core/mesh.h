// The panel mesh shared by every part of breach.
//
// A mesh is a list of vertices (m, in the mesh's own frame) and a list of flat panels, each a
// triangle or a quadrilateral given by vertex indices. Panel normals follow the right-hand rule of
// the vertex order and point out of the body, into the fluid (docs/conventions.md). Quads stay quads
// (they are BEM panels); triangles stay triangles.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "breach/core/frames.h"

namespace breach::core {

// Vertex indices of one panel; a triangle has v[3] == kNoVertex.
struct Panel {
  static constexpr std::int32_t kNoVertex = -1;
  std::array<std::int32_t, 4> v{kNoVertex, kNoVertex, kNoVertex, kNoVertex};

  int size() const { return v[3] == kNoVertex ? 3 : 4; }
  bool is_triangle() const { return v[3] == kNoVertex; }
  static Panel Triangle(std::int32_t a, std::int32_t b, std::int32_t c) { return {{a, b, c, kNoVertex}}; }
  static Panel Quad(std::int32_t a, std::int32_t b, std::int32_t c, std::int32_t d) { return {{a, b, c, d}}; }
  bool operator==(const Panel&) const = default;
};

// Geometry of one flat panel. For a slightly warped quad, the normal is that of the two diagonals
// (n = (x2 - x0) x (x3 - x1) / |...|) and the area that of its projection on the mean plane.
struct PanelGeometry {
  Vec3 centroid = Vec3::Zero();  // area centroid (two-triangle split for quads), m
  Vec3 normal = Vec3::Zero();    // unit normal, out of the body; zero for a degenerate panel
  double area = 0.0;             // m^2
  double diameter = 0.0;         // longest edge or diagonal, m
  double warp = 0.0;             // largest distance of a vertex from the mean plane, m
};

class Mesh {
 public:
  std::vector<Vec3> vertices;
  std::vector<Panel> panels;
  // Optional per-panel integer tag (empty, or one entry per panel); meaning set by the producer
  // (e.g. hull shell, compartment wall, opening rim for the reshaped hull).
  std::vector<std::int32_t> tags;

  std::size_t num_panels() const { return panels.size(); }
  std::size_t num_vertices() const { return vertices.size(); }
  const Vec3& vertex(const Panel& p, int k) const { return vertices[static_cast<std::size_t>(p.v[k])]; }

  PanelGeometry Geometry(std::size_t panel_index) const;

  // Append another mesh (its tags too, or tag 0 where one side has none).
  void Append(const Mesh& other);
  // x <- transform.Apply(x) for every vertex.
  void Transform(const RigidTransform& transform);
  void Scale(double factor);
  // Reverse the vertex order of every panel (flips all normals).
  void FlipAll();
  // Mirror in the plane x_axis = 0 (axis 0, 1 or 2); vertex order is reversed so normals stay outward.
  Mesh Mirrored(int axis) const;

  // Axis-aligned bounding box of the vertices used by panels.
  void BoundingBox(Vec3* lo, Vec3* hi) const;
};

// FNV-1a over the meshes' panel counts, vertex coordinates (bytes) and panel indices, as 16 hex
// digits: the geometry a stored result belongs to (checkpoints). Equal meshes, equal hashes.
std::string GeometryHash(std::initializer_list<const Mesh*> meshes);

// The mesh's surface as flat triangles, as the integrals below take it: a triangle as itself, a
// quad planar to round-off (|triple product| <= 1e-12 |e1| |e2| |e3|) as two, a warped quad as the
// four joining its edges to its vertex mean (appended to `vertices`, which starts as the mesh's).
// Index triples into `vertices`.
std::vector<std::array<std::int32_t, 3>> SurfaceTriangles(const Mesh& mesh, std::vector<Vec3>& vertices);
// Whether the quad x0 x1 x2 x3 is planar to round-off (the test above).
bool PlanarQuad(const Vec3& x0, const Vec3& x1, const Vec3& x2, const Vec3& x3);

// Surface integrals of a mesh, exact for its panels. A warped quad's surface is taken as the four
// triangles joining its edges to its vertex mean (symmetric; equal to the flat quad when planar).
struct MeshIntegrals {
  double area = 0.0;       // total panel area, m^2
  // Enclosed volume by the divergence theorem, one estimate per axis: V_k = integral of x_k n_k dS
  // (WAMIT's VOLX, VOLY, VOLZ). They agree for a closed surface. For a surface left open at a
  // horizontal plane z = c (a wetted surface cut at the waterline), V_x and V_y are still the
  // displaced volume, V_z only when c = 0.
  Vec3 volume = Vec3::Zero();
  // Centroid of the enclosed volume, x_k = integral of x_k^2 n_k dS / (2 V_x); valid for a closed
  // surface and for one open at z = 0.
  Vec3 volume_centroid = Vec3::Zero();
};
MeshIntegrals Integrate(const Mesh& mesh);

// Merge vertices closer than tolerance (tolerance = 0 merges exact duplicates only), renumber,
// and drop repeated indices inside panels (a quad with two equal corners becomes a triangle).
// Unused vertices are removed. Returns the number of vertices removed by merging.
std::size_t MergeVertices(Mesh& mesh, double tolerance);

// Put a mesh in an order fixed by its geometry alone: vertices sorted by their coordinates (x, then
// y, then z; equal points by their old order), each panel starting at its smallest new index (its
// cycle, hence its normal, kept), panels sorted by their indices (tags moved with them). Two
// meshes that differ only in the numbering of their vertices and panels come out equal.
// Algorithms whose choices follow the input's order (CGAL's remesher, a triangulation's
// insertion) then give the same result from the same geometry, however it was numbered.
void SortCanonically(Mesh& mesh);

}  // namespace breach::core
