#include "breach/runtime/flooding.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "breach/core/error.h"
#include "breach/meshtool/hydrostatics.h"
#include "text.h"

namespace breach::runtime {

using core::InputError;
using core::Vec3;
using detail::Num;

namespace {

// Vector area of a polygon (half the sum of the corners' cross products).
Vec3 VectorArea(const std::vector<Vec3>& p) {
  Vec3 s = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) s += p[i].cross(p[(i + 1) % p.size()]);
  return 0.5 * s;
}

}  // namespace

OpeningFlow::OpeningFlow(const std::string& name, std::vector<Vec3> polygon_earth, double discharge_coefficient)
    : name_(name), polygon_(std::move(polygon_earth)), cd_(discharge_coefficient) {
  if (polygon_.size() < 3) throw InputError("opening '" + name_ + "': expected a polygon of at least 3 corners, found " + std::to_string(polygon_.size()));
  if (!(cd_ > 0.0) || !(cd_ <= 1.0)) throw InputError("opening '" + name_ + "': expected a discharge coefficient in (0, 1], found " + Num(cd_));
  const Vec3 va = VectorArea(polygon_);
  area_ = va.norm();
  if (!(area_ > 0.0)) throw InputError("opening '" + name_ + "': its polygon has no area");
  normal_ = va / area_;
  z_lo_ = z_hi_ = polygon_[0].z();
  Vec3 c = Vec3::Zero();
  for (const auto& p : polygon_) {
    z_lo_ = std::min(z_lo_, p.z());
    z_hi_ = std::max(z_hi_, p.z());
    c += p;
  }
  // Area centroid height: the polygon fanned from its first corner.
  double zc = 0.0;
  for (std::size_t i = 1; i + 1 < polygon_.size(); ++i) {
    const double a = 0.5 * (polygon_[i] - polygon_[0]).cross(polygon_[i + 1] - polygon_[0]).dot(normal_);
    zc += a * (polygon_[0].z() + polygon_[i].z() + polygon_[i + 1].z()) / 3.0;
  }
  z_centroid_ = zc / area_;
  // Horizontal within round-off of its size: the strip integral has no height to run over.
  horizontal_ = (z_hi_ - z_lo_) <= 1e-9 * std::sqrt(area_);
}

double OpeningFlow::AreaBelow(double z) const {
  if (z <= z_lo_) return 0.0;
  if (z >= z_hi_) return area_;
  // Sutherland-Hodgman against the half-space below z.
  std::vector<Vec3> clipped;
  clipped.reserve(polygon_.size() + 2);
  for (std::size_t i = 0; i < polygon_.size(); ++i) {
    const Vec3& a = polygon_[i];
    const Vec3& b = polygon_[(i + 1) % polygon_.size()];
    const bool ia = a.z() <= z, ib = b.z() <= z;
    if (ia) clipped.push_back(a);
    if (ia != ib) clipped.push_back(a + ((z - a.z()) / (b.z() - a.z())) * (b - a));
  }
  if (clipped.size() < 3) return 0.0;
  return std::max(0.0, VectorArea(clipped).dot(normal_));
}

double OpeningFlow::Flow(double level_a, double level_b, double g, bool small) const {
  const double hi = std::max(level_a, level_b), lo = std::min(level_a, level_b);
  const double sign = level_a >= level_b ? 1.0 : -1.0;
  if (hi <= lo) return 0.0;
  if (small || horizontal_) {
    if (z_centroid_ >= hi) return 0.0;
    const double head = z_centroid_ <= lo ? hi - lo : hi - z_centroid_;
    return sign * cd_ * area_ * std::sqrt(2.0 * g * head);
  }
  if (z_lo_ >= hi) return 0.0;
  // Breakpoints: the corners' heights and the two levels. Between two of them the area
  // distribution a(z) = dA/dz is linear, so A(z) is quadratic there and three values fix it.
  std::vector<double> zs{z_lo_, z_hi_};
  for (const auto& p : polygon_) zs.push_back(p.z());
  zs.push_back(std::clamp(lo, z_lo_, z_hi_));
  zs.push_back(std::clamp(hi, z_lo_, z_hi_));
  std::sort(zs.begin(), zs.end());
  zs.erase(std::unique(zs.begin(), zs.end()), zs.end());
  const double v_full = std::sqrt(2.0 * g * (hi - lo));
  double q = 0.0;
  for (std::size_t i = 0; i + 1 < zs.size(); ++i) {
    const double za = zs[i], zb = zs[i + 1];
    if (zb <= za || za >= hi) continue;
    const double aa = AreaBelow(za), am = AreaBelow(0.5 * (za + zb)), ab = AreaBelow(zb);
    if (zb <= lo) {  // under both levels: the level difference is the head
      q += v_full * (ab - aa);
      continue;
    }
    // Under the higher level only: head hi - z. A(z) = aa + alpha (z - za) + beta (z - za)^2 / 2
    // over [za, zb], so a(z) = alpha + beta (z - za); integral of a(z) sqrt(2 g (hi - z)) dz in
    // closed form with u = hi - z.
    const double d = zb - za;
    // From A at za, the middle and zb: A(mid) - aa = alpha d/2 + beta d^2/8, ab - aa = alpha d + beta d^2/2.
    const double beta = 4.0 * ((ab - aa) - 2.0 * (am - aa)) / (d * d);
    const double alpha = (ab - aa) / d - beta * d / 2.0;
    // a(z) = c0 + c1 u with u = hi - z: c1 = -beta, c0 = alpha + beta (hi - za).
    const double c0 = alpha + beta * (hi - za), c1 = -beta;
    auto primitive = [&](double u) { return c0 * (2.0 / 3.0) * std::pow(u, 1.5) + c1 * (2.0 / 5.0) * std::pow(u, 2.5); };
    const double ua = hi - za, ub = std::max(0.0, hi - zb);
    q += std::sqrt(2.0 * g) * (primitive(ua) - primitive(ub));
  }
  return sign * cd_ * q;
}

LumpCompartment::LumpCompartment(std::string name, core::Mesh mesh, double permeability) : name_(std::move(name)), mesh_(std::move(mesh)), mu_(permeability) {
  if (!(mu_ > 0.0) || !(mu_ <= 1.0)) throw InputError("compartment '" + name_ + "': expected a permeability in (0, 1], found " + Num(mu_));
  const auto integrals = core::Integrate(mesh_);
  if (!(integrals.volume.x() > 0.0)) throw InputError("compartment '" + name_ + "': its mesh encloses no volume (closed and outward expected)");
  capacity_ = mu_ * integrals.volume.x();
  centroid_ = integrals.volume_centroid;
}

namespace {

// Heel and trim of R = Rz(yaw) Ry(trim) Rx(heel): the vertical, all a level needs.
meshtool::FloatingPosition PositionAt(const core::RigidTransform& earth_from_ship, double level) {
  const auto& r = earth_from_ship.rotation;
  meshtool::FloatingPosition p;
  p.trim_rad = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  p.heel_rad = std::atan2(r(2, 1), r(2, 2));
  // The ship origin's height is the translation's z; the level above it along the vertical.
  p.z_m = level - earth_from_ship.translation.z();
  return p;
}

}  // namespace

std::pair<double, double> LumpCompartment::HeightRange(const core::RigidTransform& earth_from_ship) const {
  double lo = 1e300, hi = -1e300;
  for (const auto& v : mesh_.vertices) {
    const double z = earth_from_ship.Apply(v).z();
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  return {lo, hi};
}

double LumpCompartment::WaterBelow(const core::RigidTransform& earth_from_ship, double level) const {
  const auto [lo, hi] = HeightRange(earth_from_ship);
  if (level <= lo) return 0.0;
  if (level >= hi) return capacity_;
  meshtool::HydrostaticsOptions o;
  try {
    return mu_ * meshtool::ComputeHydrostatics(mesh_, PositionAt(earth_from_ship, level), o).volume_m3;
  } catch (const core::NumericalError&) {
    return 0.0;  // nothing under the level (a sliver of height)
  }
}

LumpState LumpCompartment::State(const core::RigidTransform& earth_from_ship, double water_m3) const {
  const double tol = 1e-12 * capacity_;
  if (!std::isfinite(water_m3)) throw core::NumericalError("compartment '" + name_ + "': its water volume is not finite (" + Num(water_m3) + ")");
  LumpState s;
  s.water_m3 = std::clamp(water_m3, 0.0, capacity_);
  const auto [lo, hi] = HeightRange(earth_from_ship);
  if (s.water_m3 <= tol) {
    s.empty = true;
    s.level_z_earth_m = lo;
    // The lowest point: where the first water will lie.
    for (const auto& v : mesh_.vertices)
      if (earth_from_ship.Apply(v).z() <= lo) s.centroid_ship_m = v;
    return s;
  }
  meshtool::HydrostaticsOptions o;
  if (s.water_m3 >= capacity_ - tol) {
    s.full = true;
    s.level_z_earth_m = hi;
    const auto integrals = core::Integrate(mesh_);
    s.centroid_ship_m = integrals.volume_centroid;
    return s;
  }
  // The level: safeguarded Newton on mu V(z) - water (increasing in z, slope mu A_wp), kept
  // inside the bracket [a, b] that holds the root, bisection when a step leaves it.
  double a = lo, b = hi;
  double z = lo + (hi - lo) * (s.water_m3 / capacity_);
  meshtool::Hydrostatics h;
  for (int it = 0; it < 100; ++it) {
    h = meshtool::ComputeHydrostatics(mesh_, PositionAt(earth_from_ship, z), o);
    const double f = mu_ * h.volume_m3 - s.water_m3;
    if (std::abs(f) <= tol) break;
    if (f < 0.0) a = z; else b = z;
    const double slope = mu_ * h.waterplane_area_m2;
    double next = slope > 0.0 ? z - f / slope : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    if (b - a <= 1e-12 * (hi - lo)) break;
    z = next;
  }
  s.level_z_earth_m = z;
  s.centroid_ship_m = h.centre_of_buoyancy_m;
  s.free_surface_area_m2 = mu_ * h.waterplane_area_m2;
  s.i_xx_m4 = mu_ * h.i_xx_m4;
  s.i_yy_m4 = mu_ * h.i_yy_m4;
  return s;
}

FloodingModel::FloodingModel(std::vector<LumpCompartment> compartments, std::vector<FloodOpening> openings)
    : compartments_(std::move(compartments)), openings_(std::move(openings)) {
  const int n = static_cast<int>(compartments_.size());
  for (const auto& o : openings_) {
    for (int side : {o.side_a, o.side_b})
      if (side < -1 || side >= n)
        throw InputError("opening '" + o.name + "': expected a side that is the sea or one of the " + std::to_string(n) + " compartments, found index " +
                         std::to_string(side));
    if (o.side_a == o.side_b) throw InputError("opening '" + o.name + "': it has the same " + std::string(o.side_a < 0 ? "sea" : "compartment") + " on both sides");
    // Checks the polygon and the coefficient (in the ship frame; flows use the earth frame).
    OpeningFlow(o.name, o.polygon_ship_m, o.discharge_coefficient);
  }
}

FloodingModel::Rates FloodingModel::Evaluate(const Sea& sea, double t_s, const core::RigidTransform& earth_from_ship,
                                             const std::vector<double>& water_m3) const {
  Rates r;
  const std::size_t n = compartments_.size();
  r.dvdt_m3_s.assign(n, 0.0);
  r.states.reserve(n);
  for (std::size_t i = 0; i < n; ++i) r.states.push_back(compartments_[i].State(earth_from_ship, water_m3.at(i)));
  r.opening_m3_s.reserve(openings_.size());
  for (const auto& o : openings_) {
    std::vector<Vec3> poly;
    poly.reserve(o.polygon_ship_m.size());
    Vec3 centroid = Vec3::Zero(), centroid_ship = Vec3::Zero();
    for (const auto& p : o.polygon_ship_m) {
      poly.push_back(earth_from_ship.Apply(p));
      centroid += poly.back();
      centroid_ship += p;
    }
    centroid /= static_cast<double>(poly.size());
    centroid_ship /= static_cast<double>(poly.size());
    // The opening's normal in the ship frame, from side a to side b (towards b's compartment, or
    // away from a's when b is the sea).
    Vec3 normal = VectorArea(o.polygon_ship_m).normalized();
    const Vec3 towards = o.side_b >= 0 ? Vec3(compartments_[static_cast<std::size_t>(o.side_b)].centroid_ship() - centroid_ship)
                                       : Vec3(centroid_ship - compartments_[static_cast<std::size_t>(o.side_a)].centroid_ship());
    if (normal.dot(towards) < 0.0) normal = -normal;
    const OpeningFlow flow(o.name, std::move(poly), o.discharge_coefficient);
    double outside = std::numeric_limits<double>::quiet_NaN();
    auto level = [&](int side) {
      if (side < 0) {
        outside = sea.Elevation(centroid.x(), centroid.y(), t_s);
        return outside;
      }
      return r.states[static_cast<std::size_t>(side)].level_z_earth_m;
    };
    const double la = level(o.side_a), lb = level(o.side_b);
    double q = flow.Flow(la, lb, sea.g(), o.small);
    // A full compartment takes no more water, an empty one gives none.
    auto blocked = [&](int into, int from) {
      return (into >= 0 && r.states[static_cast<std::size_t>(into)].full) || (from >= 0 && r.states[static_cast<std::size_t>(from)].empty);
    };
    if ((q > 0.0 && blocked(o.side_b, o.side_a)) || (q < 0.0 && blocked(o.side_a, o.side_b))) q = 0.0;
    r.opening_m3_s.push_back(q);
    r.outside_level_m.push_back(outside);
    const double wet = flow.AreaBelow(std::max(la, lb));
    r.jet_speed_m_s.push_back(wet > 0.0 ? std::abs(q) / (o.discharge_coefficient * wet) : 0.0);
    r.jet_direction_ship.push_back(normal);
    r.opening_centroid_ship.push_back(centroid_ship);
    if (o.side_a >= 0) r.dvdt_m3_s[static_cast<std::size_t>(o.side_a)] -= q;
    if (o.side_b >= 0) r.dvdt_m3_s[static_cast<std::size_t>(o.side_b)] += q;
    if (o.side_a < 0) r.from_sea_m3_s += q;
    if (o.side_b < 0) r.from_sea_m3_s -= q;
  }
  return r;
}

}  // namespace breach::runtime
