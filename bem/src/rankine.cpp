#include "breach/bem/rankine.h"

#include <cmath>

namespace breach::bem {

using core::Vec3;

FlatPanel MakePanel(const Vec3* c, int n) {
  FlatPanel p;
  p.n = n;
  for (int k = 0; k < n; ++k) p.corner[static_cast<std::size_t>(k)] = c[k];
  const Vec3 va = n == 3 ? Vec3(0.5 * (c[1] - c[0]).cross(c[2] - c[0])) : Vec3(0.5 * (c[2] - c[0]).cross(c[3] - c[1]));
  p.area = va.norm();
  p.normal = p.area > 0 ? Vec3(va / p.area) : Vec3::Zero();
  // Area centroid of the triangle fan from corner `first`; a quad averages both diagonal splits,
  // so that the centroid of a warped quad does not depend on where its corner list starts (a
  // mirrored panel, listed in reverse, then has exactly the mirrored centroid).
  auto fan = [&](int first) {
    Vec3 sum = Vec3::Zero();
    double a = 0;
    for (int k = 1; k + 1 < n; ++k) {
      const Vec3& p0 = c[first];
      const Vec3& p1 = c[(first + k) % n];
      const Vec3& p2 = c[(first + k + 1) % n];
      const double t = 0.5 * (p1 - p0).cross(p2 - p0).norm();
      sum += t * (p0 + p1 + p2) / 3.0;
      a += t;
    }
    return a > 0 ? Vec3(sum / a) : c[first];
  };
  p.centroid = n == 4 ? Vec3(0.5 * (fan(0) + fan(1))) : fan(0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) p.diameter = std::max(p.diameter, (c[i] - c[j]).norm());
  return p;
}

SourceInfluence SourceIntegral(const FlatPanel& p, const Vec3& x, double far_ratio) {
  SourceInfluence out;
  const Vec3 rc = x - p.centroid;
  const double dist = rc.norm();
  if (dist > far_ratio * p.diameter) {
    out.s = p.area / dist;
    out.grad = -p.area * rc / (dist * dist * dist);
    out.omega = p.area * rc.dot(p.normal) / (dist * dist * dist);
    return out;
  }
  // The corners projected on the panel's mean plane (a warped quad is flattened).
  const Vec3& nrm = p.normal;
  const double z = (x - p.centroid).dot(nrm);  // height of x above the plane
  std::array<Vec3, 4> v;
  for (int k = 0; k < p.n; ++k) v[static_cast<std::size_t>(k)] = p.corner[static_cast<std::size_t>(k)] - (p.corner[static_cast<std::size_t>(k)] - p.centroid).dot(nrm) * nrm;
  double sum_dl = 0.0;
  Vec3 sum_ml = Vec3::Zero();
  double omega = 0.0;  // solid angle: integral of z / r^3 dS, positive on the normal's side
  const Vec3 xp = x - z * nrm;  // projection of x on the plane
  for (int k = 0; k < p.n; ++k) {
    const Vec3& a = v[static_cast<std::size_t>(k)];
    const Vec3& b = v[static_cast<std::size_t>((k + 1) % p.n)];
    const Vec3 e = b - a;
    const double s = e.norm();
    if (s <= 0.0) continue;
    const Vec3 t = e / s;
    const Vec3 m = t.cross(nrm);  // in-plane outward normal of the edge (counter-clockwise polygon)
    const double ra = (x - a).norm(), rb = (x - b).norm();
    // Line integral of 1/r along the edge: log((ra + rb + s) / (ra + rb - s)), with a guard for
    // x on the edge's line beyond its ends (where the denominator vanishes only on the edge).
    const double den = std::max(ra + rb - s, 1e-300);
    const double l = std::log((ra + rb + s) / den);
    const double d = (a - xp).dot(m);  // distance from the projection to the edge line (> 0 inside)
    sum_dl += d * l;
    sum_ml += m * l;
    // Solid angle of the triangle (x; a, b, projection) by the Van Oosterom-Strackee formula,
    // summed over the edges it is the polygon's (the projection point cancels out).
    const Vec3 pa = a - x, pb = b - x, pc = xp - x;
    const double la = pa.norm(), lb = pb.norm(), lc = pc.norm();
    const double num = pa.dot(pb.cross(pc));
    const double dn = la * lb * lc + pa.dot(pb) * lc + pb.dot(pc) * la + pc.dot(pa) * lb;
    if (lc > 0.0 || num != 0.0) omega += 2.0 * std::atan2(num, dn);
  }
  // Van Oosterom-Strackee with counter-clockwise corners gives the angle seen from below as
  // positive; flip so that omega > 0 on the normal's side.
  omega = -omega;
  if (std::abs(z) < 1e-14 * p.diameter) omega = 0.0;  // on the plane: principal value
  out.s = sum_dl - z * omega;
  out.grad = -sum_ml - omega * nrm;
  out.omega = omega;
  return out;
}

Vec3 DipoleGradient(const FlatPanel& p, const Vec3& x, double far_ratio) {
  const Vec3 rc = x - p.centroid;
  const double dist = rc.norm();
  if (dist > far_ratio * p.diameter) {
    const double inv2 = 1.0 / (dist * dist), inv3 = inv2 / dist;
    return p.area * inv3 * (p.normal - 3.0 * rc.dot(p.normal) * inv2 * rc);
  }
  // The corners on the panel's mean plane, as SourceIntegral takes them.
  const Vec3& nrm = p.normal;
  Vec3 sum = Vec3::Zero();
  for (int k = 0; k < p.n; ++k) {
    const Vec3& ca = p.corner[static_cast<std::size_t>(k)];
    const Vec3& cb = p.corner[static_cast<std::size_t>((k + 1) % p.n)];
    const Vec3 a = ca - (ca - p.centroid).dot(nrm) * nrm, b = cb - (cb - p.centroid).dot(nrm) * nrm;
    const Vec3 ua = x - a, ub = x - b;
    const double la = ua.norm(), lb = ub.norm();
    const double den = la * lb * (la * lb + ua.dot(ub));
    // den vanishes only with x on the segment itself (where the velocity is infinite).
    if (!(den > 1e-300 * (1.0 + la * la * lb * lb))) continue;
    sum += ua.cross(ub) * ((la + lb) / den);
  }
  return -sum;
}

}  // namespace breach::bem
