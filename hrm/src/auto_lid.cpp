#include "breach/hrm/auto_lid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "breach/hrm/lid.h"

namespace breach::hrm {
namespace {

using core::Vec3;
using Segment = std::array<Vec3, 2>;

// The part of the waterline on the side coordinate[axis] >= 0, closed along the plane: kept pieces
// whose ends on the plane occur an odd number of times are where the loop crosses it; sorted along
// the plane, consecutive pairs bound the inside (even-odd) and are joined by closing segments.
std::vector<Segment> ClipToHalf(const std::vector<Segment>& segs, int axis, double tol) {
  std::vector<Segment> out;
  std::vector<Vec3> ends;
  for (Segment s : segs) {
    for (auto& p : s)
      if (std::abs(p[axis]) <= tol) p[axis] = 0.0;
    const double a = s[0][axis], b = s[1][axis];
    if (a < 0.0 && b < 0.0) continue;
    if (a < 0.0 || b < 0.0) {
      const double t = a / (a - b);
      Vec3 c = s[0] + t * (s[1] - s[0]);
      c[axis] = 0.0;
      if (a < 0.0)
        s[0] = c;
      else
        s[1] = c;
    }
    if (a == 0.0 && b == 0.0) continue;  // along the plane: the closing segments replace it
    out.push_back(s);
    for (const auto& p : s)
      if (p[axis] == 0.0) ends.push_back(p);
  }
  const int other = 1 - axis;
  std::sort(ends.begin(), ends.end(), [&](const Vec3& p, const Vec3& q) { return p[other] < q[other]; });
  std::vector<Vec3> crossing;
  for (std::size_t i = 0; i < ends.size();) {
    std::size_t j = i;
    while (j < ends.size() && std::abs(ends[j][other] - ends[i][other]) <= tol) ++j;
    if ((j - i) % 2 == 1) crossing.push_back(ends[i]);
    i = j;
  }
  for (std::size_t i = 0; i + 1 < crossing.size(); i += 2) out.push_back({crossing[i], crossing[i + 1]});
  return out;
}

}  // namespace

core::Mesh AutoLid(const meshtool::WettedSurface& wet, bool mirror_x, bool mirror_y) {
  double area = 0.0, extent = 0.0;
  for (std::size_t i = 0; i < wet.mesh.num_panels(); ++i) area += wet.mesh.Geometry(i).area;
  for (const auto& v : wet.mesh.vertices) extent = std::max(extent, v.norm());
  double seg = 0.0;
  for (const auto& sg : wet.waterline) seg += (sg[1] - sg[0]).norm();
  seg /= static_cast<double>(std::max<std::size_t>(1, wet.waterline.size()));
  const double spacing =
      2.0 * std::max(seg, std::sqrt(area / static_cast<double>(std::max<std::size_t>(1, wet.mesh.num_panels()))));
  const double tol = 1e-7 * std::max(extent, 1.0);
  std::vector<Segment> segs = wet.waterline;
  if (mirror_y) segs = ClipToHalf(segs, 1, tol);
  if (mirror_x) segs = ClipToHalf(segs, 0, tol);
  core::Mesh lid = TriangulateWaterplane(segs, meshtool::FloatingPosition{}, Vec3::Zero(), spacing);
  if (mirror_x) lid.Append(lid.Mirrored(0));
  if (mirror_y) lid.Append(lid.Mirrored(1));
  return lid;
}

}  // namespace breach::hrm
