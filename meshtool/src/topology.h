// Edge adjacency of a panel mesh (internal to meshtool), built by sorting the panel edges, which
// is far cheaper than a hash map of vectors for million-panel meshes.
#pragma once

#include <cstdint>
#include <vector>

#include "breach/core/mesh.h"

namespace breach::meshtool::detail {

// One use of an undirected edge (a, b), a < b, by a panel; forward if the panel runs a -> b.
struct EdgeUse {
  std::uint64_t key;  // (a << 32) | b
  std::int32_t panel;
  std::int32_t forward;
};

struct EdgeMap {
  std::vector<EdgeUse> uses;          // sorted by key; equal keys are adjacent
  std::vector<std::size_t> group_begin;  // start of each distinct edge in `uses`, plus uses.size()

  std::size_t num_edges() const { return group_begin.size() - 1; }
  std::size_t group_size(std::size_t e) const { return group_begin[e + 1] - group_begin[e]; }
  const EdgeUse& use(std::size_t e, std::size_t k) const { return uses[group_begin[e] + k]; }
  static std::int32_t First(std::uint64_t key) { return static_cast<std::int32_t>(key >> 32); }
  static std::int32_t Second(std::uint64_t key) { return static_cast<std::int32_t>(key & 0xffffffffu); }
};

EdgeMap BuildEdgeMap(const core::Mesh& mesh);

}  // namespace breach::meshtool::detail
