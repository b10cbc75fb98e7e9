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
  // Its surface as triangles, as core::Integrate takes it.
  std::vector<Vec3> vertices = mesh_.vertices;
  for (const auto& t : core::SurfaceTriangles(mesh_, vertices))
    triangles_.push_back({vertices[static_cast<std::size_t>(t[0])], vertices[static_cast<std::size_t>(t[1])], vertices[static_cast<std::size_t>(t[2])]});
}

namespace {

// The compartment's triangles in the earth frame, per thread, reused between calls.
std::vector<std::array<Vec3, 3>>& EarthTriangles(const std::vector<std::array<Vec3, 3>>& ship, const core::RigidTransform& earth_from_ship) {
  thread_local std::vector<std::array<Vec3, 3>> earth;
  earth.resize(ship.size());
  for (std::size_t i = 0; i < ship.size(); ++i)
    for (std::size_t k = 0; k < 3; ++k) earth[i][k] = earth_from_ship.Apply(ship[i][k]);
  return earth;
}

}  // namespace

LumpCompartment::Cut LumpCompartment::Below(const std::vector<std::array<Vec3, 3>>& earth, double level) {
  // The part of the surface under z = level, its triangles' fans integrated with fields that
  // vanish on the plane (so the plane's own face, the free surface, needs no polygon): by the
  // divergence theorem V = int (z - L) n_z dA, int x dV = int x (z - L) n_z dA, int z dV =
  // int (z^2 - L^2) / 2 n_z dA; and the free surface's moments from int_S f n_z dA = 0 for any f
  // independent of z: int_fs f dA = -int_wet f n_z dA. Every integrand is at most quadratic: the
  // edge-midpoint rule is exact.
  Cut c;
  auto add = [&](const Vec3& a, const Vec3& b, const Vec3& d) {
    const double sz = 0.5 * ((b - a).cross(d - a)).z() / 3.0;  // A n_z / 3
    for (const Vec3& m : {Vec3(0.5 * (a + b)), Vec3(0.5 * (b + d)), Vec3(0.5 * (d + a))}) {
      const double h = m.z() - level;
      c.volume += h * sz;
      c.first += Vec3(m.x() * h, m.y() * h, 0.5 * (m.z() * m.z() - level * level)) * sz;
      c.area -= sz;
      c.fx -= m.x() * sz;
      c.fy -= m.y() * sz;
      c.fxx -= m.x() * m.x() * sz;
      c.fyy -= m.y() * m.y() * sz;
    }
  };
  for (const auto& x : earth) {
    const std::array<double, 3> f{x[0].z() - level, x[1].z() - level, x[2].z() - level};
    if (f[0] >= 0.0 && f[1] >= 0.0 && f[2] >= 0.0) continue;
    if (f[0] < 0.0 && f[1] < 0.0 && f[2] < 0.0) {
      add(x[0], x[1], x[2]);
      continue;
    }
    std::array<Vec3, 4> poly;
    int np = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::size_t j = (k + 1) % 3;
      if (f[k] < 0.0) poly[static_cast<std::size_t>(np++)] = x[k];
      if ((f[k] < 0.0) != (f[j] < 0.0)) {
        Vec3 q = x[k] + (f[k] / (f[k] - f[j])) * (x[j] - x[k]);
        q.z() = level;
        poly[static_cast<std::size_t>(np++)] = q;
      }
    }
    for (int k = 1; k + 1 < np; ++k) add(poly[0], poly[static_cast<std::size_t>(k)], poly[static_cast<std::size_t>(k + 1)]);
  }
  return c;
}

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
  return std::clamp(mu_ * Below(EarthTriangles(triangles_, earth_from_ship), level).volume, 0.0, capacity_);
}

LumpState LumpCompartment::State(const core::RigidTransform& earth_from_ship, double water_m3, double level_guess) const {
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
  if (s.water_m3 >= capacity_ - tol) {
    s.full = true;
    s.level_z_earth_m = hi;
    s.centroid_ship_m = centroid_;
    return s;
  }
  // The level: safeguarded Newton on mu V(z) - water (increasing in z, slope mu A_fs), kept
  // inside the bracket [a, b] that holds the root, bisection when a step leaves it; from the
  // guess when it lies inside (the caller's last level), else from the linear estimate.
  double a = lo, b = hi;
  double z = std::isfinite(level_guess) && level_guess > lo && level_guess < hi ? level_guess : lo + (hi - lo) * (s.water_m3 / capacity_);
  Cut cut;
  const auto& earth = EarthTriangles(triangles_, earth_from_ship);
  for (int it = 0; it < 100; ++it) {
    cut = Below(earth, z);
    const double f = mu_ * cut.volume - s.water_m3;
    if (std::abs(f) <= tol) break;
    if (f < 0.0) a = z; else b = z;
    const double slope = mu_ * cut.area;
    double next = slope > 0.0 ? z - f / slope : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    if (b - a <= 1e-12 * (hi - lo)) break;
    z = next;
  }
  s.level_z_earth_m = z;
  const Vec3 centre_earth = cut.volume > 0.0 ? Vec3(cut.first / cut.volume) : Vec3(earth_from_ship.Apply(centroid_));
  s.centroid_ship_m = earth_from_ship.rotation.transpose() * (centre_earth - earth_from_ship.translation);
  s.free_surface_area_m2 = mu_ * cut.area;
  if (cut.area > 0.0) {
    const double cx = cut.fx / cut.area, cy = cut.fy / cut.area;
    s.i_xx_m4 = mu_ * (cut.fyy - cut.area * cy * cy);
    s.i_yy_m4 = mu_ * (cut.fxx - cut.area * cx * cx);
  }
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

void LumpCompartment::SetAir(const AirSpec& air) {
  if (!(air.vent_area_m2 >= 0.0) || !(air.vent_cd > 0.0 && air.vent_cd <= 1.0))
    throw InputError("compartment '" + name_ + "': expected a vent area >= 0 and a discharge coefficient in (0, 1], found " + Num(air.vent_area_m2) +
                     " m^2 and " + Num(air.vent_cd));
  air_ = air;
}

FloodingModel::Rates FloodingModel::Evaluate(const Sea& sea, double t_s, const core::RigidTransform& earth_from_ship,
                                             const std::vector<double>& water_m3, std::vector<double>* levels, const std::vector<double>* air_m3) const {
  Rates r;
  const std::size_t n = compartments_.size();
  r.dvdt_m3_s.assign(n, 0.0);
  r.states.reserve(n);
  const bool guessed = levels && levels->size() == n;
  for (std::size_t i = 0; i < n; ++i)
    r.states.push_back(compartments_[i].State(earth_from_ship, water_m3.at(i), guessed ? (*levels)[i] : std::numeric_limits<double>::quiet_NaN()));
  if (levels) {
    levels->resize(n);
    for (std::size_t i = 0; i < n; ++i) (*levels)[i] = r.states[i].level_z_earth_m;
  }
  // The openings at this attitude: earth polygons, centroids, the levels on both sides.
  struct Placed {
    std::vector<Vec3> poly;
    Vec3 centroid = Vec3::Zero(), centroid_ship = Vec3::Zero();
    double top = -1e300, la = 0.0, lb = 0.0, outside = std::numeric_limits<double>::quiet_NaN();
  };
  std::vector<Placed> placed(openings_.size());
  for (std::size_t k = 0; k < openings_.size(); ++k) {
    const auto& o = openings_[k];
    auto& pl = placed[k];
    pl.poly.reserve(o.polygon_ship_m.size());
    for (const auto& p : o.polygon_ship_m) {
      pl.poly.push_back(earth_from_ship.Apply(p));
      pl.centroid += pl.poly.back();
      pl.centroid_ship += p;
      pl.top = std::max(pl.top, pl.poly.back().z());
    }
    pl.centroid /= static_cast<double>(pl.poly.size());
    pl.centroid_ship /= static_cast<double>(pl.poly.size());
    auto level = [&](int side) {
      if (side < 0) {
        pl.outside = sea.Elevation(pl.centroid.x(), pl.centroid.y(), t_s);
        return pl.outside;
      }
      return r.states[static_cast<std::size_t>(side)].level_z_earth_m;
    };
    pl.la = level(o.side_a);
    pl.lb = level(o.side_b);
  }
  // The air: trapped in a compartment with an air law while none of its openings rises above the
  // water on both sides; its gauge pressure from its amount and the volume left to it.
  r.air_gauge_pa.assign(n, 0.0);
  r.dair_m3_s.assign(n, 0.0);
  std::vector<bool> trapped(n, false);
  const bool with_air = air_m3 && air_m3->size() == n;
  if (with_air) {
    for (std::size_t i = 0; i < n; ++i) trapped[i] = compartments_[i].air().law != AirSpec::Law::kNone;
    for (std::size_t k = 0; k < openings_.size(); ++k)
      if (placed[k].top > std::max(placed[k].la, placed[k].lb))
        for (int side : {openings_[k].side_a, openings_[k].side_b})
          if (side >= 0) trapped[static_cast<std::size_t>(side)] = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (!trapped[i]) continue;
      const AirSpec& air = compartments_[i].air();
      const double volume = std::max(compartments_[i].capacity_m3() - r.states[i].water_m3, 1e-9 * compartments_[i].capacity_m3());
      const double ratio = std::max((*air_m3)[i], 0.0) / volume;  // density over the atmosphere's
      const double exponent = air.law == AirSpec::Law::kAdiabatic ? 1.4 : 1.0;
      r.air_gauge_pa[i] = AirSpec::kAtmosphere_pa * (std::pow(ratio, exponent) - 1.0);
    }
  }
  r.opening_m3_s.reserve(openings_.size());
  for (std::size_t k = 0; k < openings_.size(); ++k) {
    const auto& o = openings_[k];
    auto& pl = placed[k];
    // The opening's normal in the ship frame, from side a to side b (towards b's compartment, or
    // away from a's when b is the sea).
    Vec3 normal = VectorArea(o.polygon_ship_m).normalized();
    const Vec3 towards = o.side_b >= 0 ? Vec3(compartments_[static_cast<std::size_t>(o.side_b)].centroid_ship() - pl.centroid_ship)
                                       : Vec3(pl.centroid_ship - compartments_[static_cast<std::size_t>(o.side_a)].centroid_ship());
    if (normal.dot(towards) < 0.0) normal = -normal;
    // A trapped air's pressure acts as a higher water level on its side (the head it adds).
    auto head = [&](int side, double level) { return side >= 0 ? level + r.air_gauge_pa[static_cast<std::size_t>(side)] / (sea.rho() * sea.g()) : level; };
    const double la = head(o.side_a, pl.la), lb = head(o.side_b, pl.lb);
    const OpeningFlow flow(o.name, std::move(pl.poly), o.discharge_coefficient);
    double q = flow.Flow(la, lb, sea.g(), o.small);
    // A full compartment takes no more water, an empty one gives none.
    auto blocked = [&](int into, int from) {
      return (into >= 0 && r.states[static_cast<std::size_t>(into)].full) || (from >= 0 && r.states[static_cast<std::size_t>(from)].empty);
    };
    if ((q > 0.0 && blocked(o.side_b, o.side_a)) || (q < 0.0 && blocked(o.side_a, o.side_b))) q = 0.0;
    r.opening_m3_s.push_back(q);
    r.outside_level_m.push_back(pl.outside);
    const double wet = flow.AreaBelow(std::max(la, lb));
    r.jet_speed_m_s.push_back(wet > 0.0 ? std::abs(q) / (o.discharge_coefficient * wet) : 0.0);
    r.jet_direction_ship.push_back(normal);
    r.opening_centroid_ship.push_back(pl.centroid_ship);
    if (o.side_a >= 0) r.dvdt_m3_s[static_cast<std::size_t>(o.side_a)] -= q;
    if (o.side_b >= 0) r.dvdt_m3_s[static_cast<std::size_t>(o.side_b)] += q;
    if (o.side_a < 0) r.from_sea_m3_s += q;
    if (o.side_b < 0) r.from_sea_m3_s -= q;
  }
  // The air's amount: trapped, it leaves through the vent only (an orifice, rho_air the
  // compressed density); free, it follows the volume left to it (the water's inflow pushes it
  // out), relaxed to it over a second.
  if (with_air)
    for (std::size_t i = 0; i < n; ++i) {
      const AirSpec& air = compartments_[i].air();
      if (air.law == AirSpec::Law::kNone) continue;
      const double volume = compartments_[i].capacity_m3() - r.states[i].water_m3;
      if (trapped[i]) {
        const double dp = r.air_gauge_pa[i];
        const double rho_air = AirSpec::kDensity_kg_m3 * std::max((*air_m3)[i], 0.0) / std::max(volume, 1e-9 * compartments_[i].capacity_m3());
        if (air.vent_area_m2 > 0.0 && dp != 0.0 && rho_air > 0.0)
          r.dair_m3_s[i] = -(dp > 0.0 ? 1.0 : -1.0) * air.vent_cd * air.vent_area_m2 * std::sqrt(2.0 * std::abs(dp) * rho_air) / AirSpec::kDensity_kg_m3;
      } else {
        r.dair_m3_s[i] = -r.dvdt_m3_s[i] + (volume - (*air_m3)[i]) / 1.0;
      }
    }
  return r;
}

}  // namespace breach::runtime
