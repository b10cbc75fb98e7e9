// Internal to bem/: panels' mirror images in the planes of symmetry.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "breach/bem/rankine.h"
#include "breach/bem/solver.h"
#include "breach/bem/symmetry.h"
#include "breach/core/mesh.h"

namespace breach::bem::detail {

// For each panel, the index of its mirror image in the plane (axis 0: x = 0, axis 1: y = 0), or
// nothing if some panel has none or lies on the plane. tol: distance between centroids.
std::optional<std::vector<std::size_t>> MirrorPartners(const std::vector<FlatPanel>& panels, int axis, double tol);

// The distance within which mirrored centroids are taken to coincide: 1e-6 of the body's size.
double MirrorTolerance(const std::vector<FlatPanel>& body);

// The flat panels of a mesh (MakePanel of each).
std::vector<FlatPanel> FlatPanels(const core::Mesh& mesh);

// The planes x = 0, y = 0 in which every panel of `body` and of `lid` has a mirror image (none when
// the options turn symmetry off or use the source formulation): DetectSymmetry on panels already
// built.
SymmetryPlanes DetectPlanes(const std::vector<FlatPanel>& body, const std::vector<FlatPanel>& lid, const BemOptions& options);

// The group of the planes used: elements 0 identity, 1 mirror y (y -> -y), 2 mirror x, 3 both.
std::vector<int> GroupElements(bool mirror_x, bool mirror_y);

// Character chi_c(g) of the group of `order` elements: for Z2 x Z2 (generators mirror y, bit 0, and
// mirror x, bit 1) (-1)^popcount(c & g); for one plane the element 1 or 2 is the single generator.
inline double Character(int order, int c, int g) {
  if (order == 2) return (c == 1 && g != 0) ? -1.0 : 1.0;
  return (__builtin_popcount(static_cast<unsigned>(c & g)) % 2) ? -1.0 : 1.0;
}


}  // namespace breach::bem::detail
