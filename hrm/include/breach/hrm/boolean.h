// Boolean operations on closed triangle meshes (CGAL corefinement behind a plain interface; only
// hrm/src/boolean.cpp includes CGAL). Quads are split into triangles on the way in; the result is
// a triangle mesh with outward normals.
#pragma once

#include "breach/core/mesh.h"

namespace breach::hrm {

enum class BooleanOp { kUnion, kIntersection, kDifference };

// Solid a op b. Both must be closed, non-self-intersecting and outward; otherwise InputError
// naming `what` (e.g. "compartment 'wing'"). Deterministic: the same inputs give the same output.
core::Mesh Boolean(const core::Mesh& a, const core::Mesh& b, BooleanOp op, const std::string& what);

}  // namespace breach::hrm
