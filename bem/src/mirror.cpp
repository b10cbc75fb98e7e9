// Mirror partners of panels in the planes x = 0 and y = 0 (the solver's and the limits' symmetry).
#include "mirror.h"

#include <array>
#include <cmath>
#include <map>
#include <algorithm>

#include "breach/bem/solver.h"
#include "breach/bem/symmetry.h"

namespace breach::bem {
namespace detail {

using core::Vec3;

std::optional<std::vector<std::size_t>> MirrorPartners(const std::vector<FlatPanel>& panels, int axis, double tol) {
  std::map<std::array<long long, 3>, std::vector<std::size_t>> grid;
  auto key = [&](const Vec3& c) {
    return std::array<long long, 3>{std::llround(c.x() / (4.0 * tol)), std::llround(c.y() / (4.0 * tol)), std::llround(c.z() / (4.0 * tol))};
  };
  for (std::size_t i = 0; i < panels.size(); ++i) grid[key(panels[i].centroid)].push_back(i);
  std::vector<std::size_t> partner(panels.size());
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const FlatPanel& p = panels[i];
    if (std::abs(p.centroid[axis]) <= tol) return std::nullopt;
    Vec3 c = p.centroid, nrm = p.normal;
    c[axis] = -c[axis];
    nrm[axis] = -nrm[axis];
    const auto k = key(c);
    bool found = false;
    for (long long dx = -1; dx <= 1 && !found; ++dx)
      for (long long dy = -1; dy <= 1 && !found; ++dy)
        for (long long dz = -1; dz <= 1 && !found; ++dz) {
          const auto it = grid.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it == grid.end()) continue;
          for (std::size_t j : it->second) {
            const FlatPanel& q = panels[j];
            if ((q.centroid - c).norm() <= tol && std::abs(q.area - p.area) <= 1e-6 * p.area && (q.normal - nrm).norm() <= 1e-6) {
              partner[i] = j;
              found = true;
              break;
            }
          }
        }
    if (!found) return std::nullopt;
  }
  return partner;
}


std::vector<int> GroupElements(bool mirror_x, bool mirror_y) {
  std::vector<int> e{0};
  if (mirror_y) e.push_back(1);
  if (mirror_x) e.push_back(2);
  if (mirror_x && mirror_y) e.push_back(3);
  return e;
}

double MirrorTolerance(const std::vector<FlatPanel>& body) {
  double size = 0.0;
  for (const FlatPanel& p : body) size = std::max(size, p.centroid.norm() + p.diameter);
  return 1e-6 * size;
}

std::vector<FlatPanel> FlatPanels(const core::Mesh& mesh) {
  std::vector<FlatPanel> out;
  out.reserve(mesh.num_panels());
  for (const auto& p : mesh.panels) {
    Vec3 c[4];
    for (int k = 0; k < p.size(); ++k) c[k] = mesh.vertex(p, k);
    out.push_back(MakePanel(c, p.size()));
  }
  return out;
}

SymmetryPlanes DetectPlanes(const std::vector<FlatPanel>& body, const std::vector<FlatPanel>& lid, const BemOptions& options) {
  if (!options.use_symmetry || options.formulation == Formulation::kSource) return {};
  const double tol = MirrorTolerance(body);
  bool ok[2];
  for (int axis = 0; axis < 2; ++axis)
    ok[axis] = MirrorPartners(body, axis, tol).has_value() && MirrorPartners(lid, axis, tol).has_value();
  return {ok[0], ok[1]};
}

}  // namespace detail

std::string SymmetryPlanes::Name() const {
  if (x0 && y0) return "x = 0, y = 0";
  if (y0) return "y = 0";
  if (x0) return "x = 0";
  return "none";
}

SymmetryPlanes DetectSymmetry(const core::Mesh& wetted, const core::Mesh& lid, const BemOptions& options) {
  if (!options.use_symmetry || options.formulation == Formulation::kSource) return {};
  return detail::DetectPlanes(detail::FlatPanels(wetted), detail::FlatPanels(lid), options);
}

namespace detail {

}  // namespace detail
}  // namespace breach::bem
