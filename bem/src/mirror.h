// Internal to bem/: panels' mirror images in the planes of symmetry.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "breach/bem/rankine.h"

namespace breach::bem::detail {

// For each panel, the index of its mirror image in the plane (axis 0: x = 0, axis 1: y = 0), or
// nothing if some panel has none or lies on the plane. tol: distance between centroids.
std::optional<std::vector<std::size_t>> MirrorPartners(const std::vector<FlatPanel>& panels, int axis, double tol);

}  // namespace breach::bem::detail
