// Nonlinear Froude-Krylov and hydrostatic loads (docs/theory/runtime.md "Nonlinear restoring and
// Froude-Krylov"): the incident wave's total pressure (hydrostatic plus dynamic, Wheeler-stretched)
// integrated over the hull's instantaneous wetted surface, every panel clipped against the wave
// surface at the ship's current position.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "breach/core/frames.h"
#include "breach/core/mesh.h"
#include "breach/runtime/waves.h"

namespace breach::runtime {

struct PressureLoads {
  core::Vec3 force_n = core::Vec3::Zero();    // earth axes
  core::Vec3 moment_nm = core::Vec3::Zero();  // earth axes, about the reference point
  double wetted_area_m2 = 0.0;
  std::size_t wet_panels = 0;                 // panels wholly or partly under the surface
};

// The hull (ship frame, closed and outward, as the hydrostatics take it) prepared once: panels as
// triangles (a flat quad as two, a warped one as the four joining its edges to its vertex mean, as
// the hydrostatics integrate a warped quad), their vertices shared, each then split `subdivision`
// times into four (0: none) for the dynamic pressure's exponential decay in short waves.
// InputError for a hull without panels or with a negative subdivision.
class HullPressure {
 public:
  explicit HullPressure(const core::Mesh& hull, int subdivision = 0);

  // F = -integral p n dA over the part of the hull under the wave surface, and its moment about
  // `reference_ship` (a ship-frame point), the hull placed by x_earth = earth_from_ship.Apply(x).
  // Each triangle is clipped against z = eta(x, y, t): the surface's crossing on each cut edge is
  // found on the edge itself (secant steps on z - eta along the edge, to 1e-9 m), so the wetted
  // polygon's corners lie on the wave surface, where the total pressure is 0. The pressure is
  // taken linear between its values at the wetted part's corners (the vertices under the surface
  // and the crossings) and integrated exactly: exact for the hydrostatic part and its moment
  // (linear in x), second order in the panel size for the wave part. Clusters of triangles wholly
  // above the highest possible crest are skipped.
  PressureLoads Evaluate(const Sea& sea, double t_s, const core::RigidTransform& earth_from_ship, const core::Vec3& reference_ship) const;

  std::size_t triangles() const { return tri_.size(); }

 private:
  // Triangles in spatial clusters (consecutive in Morton order of their centroids), each with a
  // bounding sphere: a cluster wholly above the highest possible crest is skipped without
  // touching its vertices.
  struct Cluster {
    core::Vec3 centre = core::Vec3::Zero();
    double radius = 0.0;
    std::size_t first = 0, count = 0;  // triangles [first, first + count) of tri_
    std::size_t first_vertex = 0, vertex_count = 0;  // into cluster_vertices_
  };
  std::vector<Cluster> clusters_;
  std::vector<int> cluster_vertices_;

  std::vector<core::Vec3> vertices_;
  std::vector<std::array<int, 3>> tri_;
  struct TriangleWeights {
    core::Vec3 area_vector_3 = core::Vec3::Zero();  // A n / 3, ship frame
    std::array<core::Vec3, 3> moment{};             // about the ship origin, ship frame
    double area = 0.0;
  };
  std::vector<TriangleWeights> weights_;
  std::vector<std::array<int, 2>> edges_;      // vertex pairs, the lower index first
  std::vector<std::array<int, 3>> tri_edges_;  // per triangle: its edges ab, bc, ca
};

}  // namespace breach::runtime
