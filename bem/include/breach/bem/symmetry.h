// Planes of symmetry of a wetted surface (and its lid), detected once and passed as a value to the
// solver and the frequency limits, which split the problem by them (docs/theory/bem.md).
#pragma once

#include <string>

#include "breach/core/mesh.h"

namespace breach::bem {

struct BemOptions;

struct SymmetryPlanes {
  bool x0 = false;  // mirrored in the plane x = 0
  bool y0 = false;  // mirrored in the plane y = 0
  // Elements of the symmetry group: 1, 2 or 4.
  int order() const { return (x0 ? 2 : 1) * (y0 ? 2 : 1); }
  bool any() const { return x0 || y0; }
  // "x = 0, y = 0", "y = 0", "x = 0" or "none" (the text of the result files).
  std::string Name() const;
  friend bool operator==(const SymmetryPlanes&, const SymmetryPlanes&) = default;
};

// The planes x = 0 and y = 0 in which every panel of `wetted` and of `lid` has a mirror image
// (centroid within 1e-6 of the body's size, same area and mirrored normal) and no panel lies on
// the plane. None when the options turn symmetry off (use_symmetry = false) or use the source
// formulation, which solves the whole body.
SymmetryPlanes DetectSymmetry(const core::Mesh& wetted, const core::Mesh& lid, const BemOptions& options);

}  // namespace breach::bem
