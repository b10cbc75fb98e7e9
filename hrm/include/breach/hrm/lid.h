// Waterplane panels: the intact remainder's waterplane (the lid for irregular-frequency removal in
// the BEM) and the flooded spaces' free surface (for resonance analysis), triangulated from the
// waterline segments of a floating position (CGAL constrained Delaunay, hrm/src/lid.cpp only).
#pragma once

#include <array>
#include <vector>

#include "breach/core/mesh.h"
#include "breach/meshtool/hydrostatics.h"

namespace breach::hrm {

// Triangulates the region bounded by `segments` (ship frame, all in the waterplane of `position`)
// less the regions bounded by `holes` (e.g. the flooded spaces' waterline within the hull's, which
// may share edges with it): a point is inside a set of closed waterlines when a ray from it crosses
// them an odd number of times. Normals point up (out of the water into the air, +z' earth-aligned).
// Constrained Delaunay triangulation of the waterline points plus interior points on a grid of
// spacing max_edge_m (0: none) kept 0.4 spacing clear of the waterlines. Throws NumericalError if
// the segments do not bound an area.
core::Mesh TriangulateWaterplane(const std::vector<std::array<core::Vec3, 2>>& segments, const meshtool::FloatingPosition& position,
                                 const core::Vec3& reference_point_m, double max_edge_m,
                                 const std::vector<std::array<core::Vec3, 2>>& holes = {});

}  // namespace breach::hrm
