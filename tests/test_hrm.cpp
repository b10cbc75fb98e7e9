// Hull Reshaped Method and damaged stability: closed forms for box barges, agreement of the
// lost-buoyancy and added-weight methods, the reshaped mesh's validity, merging and determinism.
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <random>

#include "breach/core/case_file.h"
#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/hrm/auto_lid.h"
#include "breach/hrm/boolean.h"
#include "breach/hrm/damage.h"
#include "breach/hrm/lid.h"
#include "breach/hrm/remesh.h"
#include "breach/loading/condition.h"
#include "breach/meshtool/hydrostatics.h"
#include "breach/loading/damage.h"
#include "breach/meshtool/check.h"
#include "breach/meshtool/generate.h"
#include "breach/meshtool/io.h"
#include "test_util.h"

using namespace breach;
using Catch::Matchers::Contains;
using core::Vec3;

namespace {

constexpr double kL = 100, kB = 20, kD = 12, kT = 5, kKG = 7, kRho = 1025;

core::Mesh Barge() { return meshtool::GenerateBox({0, -kB / 2, 0}, {kL, kB / 2, kD}, 10, 4, 3); }

core::Case CaseWith(const std::string& extra, double shell_thickness = 0.0) {
  const std::string text = "[ship]\nmesh = \"barge.gdf\"\nmass_kg = " + std::to_string(kRho * kL * kB * kT) +
                           "\ncog_m = [50.0, 0.0, 7.0]\nlength_m = 100.0\nbeam_m = 20.0\ndepth_m = 12.0\nshell_thickness_m = " +
                           std::to_string(shell_thickness) + "\n" + extra;
  return core::ParseCase(text, "/cases/barge/case.toml");
}

meshtool::HydrostaticsOptions Intact() {
  meshtool::HydrostaticsOptions o;
  o.rho_kg_m3 = kRho;
  o.reference_point_m = o.pivot_m = {kL / 2, 0, 0};
  o.mass_kg = kRho * kL * kB * kT;
  o.cog_m = {kL / 2, 0, kKG};
  return o;
}

meshtool::FloatingPosition Start() {
  meshtool::FloatingPosition p;
  p.z_m = kT;
  return p;
}

double Rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

const char* kCentral =
    "[[compartment]]\nname = \"hold\"\nbox = { x_m = [45.0, 55.0], y_m = [-10.0, 10.0], z_m = [0.0, 12.0] }\npermeability = 0.9\n"
    "[[opening]]\nname = \"damage\"\nsolas_position_x_m = 50.0\n";

}  // namespace

TEST_CASE("Box barge, central full-breadth compartment: draft and GM exact", "[verification][hrm]") {
  const auto hull = Barge();
  const auto model = hrm::BuildDamageModel(loading::DamageSpecOf(CaseWith(kCentral)), hull);
  REQUIRE(model.compartments.size() == 1);
  CHECK(model.compartments[0].flooded);
  CHECK(Rel(model.compartments[0].volume_m3, 10.0 * kB * kD) < 1e-12);
  auto o = Intact();
  o.lost_spaces = hrm::LostSpaces(model);
  const auto eq = meshtool::SolveEquilibrium(hull, o, Start());
  const double mu = 0.9, l = 10.0;
  const double t_new = kT + mu * l * kB * kT / (kB * (kL - mu * l));
  CHECK(Rel(eq.position.z_m, t_new) < 1e-9);
  CHECK(std::abs(eq.position.heel_rad) < 1e-12);
  CHECK(std::abs(eq.position.trim_rad) < 1e-12);
  // Lost waterplane: I = (L - mu l) B^3 / 12 about the centreline, over the displacement L B T.
  const double gm = t_new / 2 + (kL - mu * l) * std::pow(kB, 3) / 12 / (kL * kB * kT) - kKG;
  CHECK(Rel(*eq.hydrostatics.gm_t_m, gm) < 1e-9);
  CHECK(Rel(eq.hydrostatics.waterplane_area_m2, (kL - mu * l) * kB) < 1e-12);
}

TEST_CASE("Off-centre side compartment: lost buoyancy = added weight, and the hand calculation", "[verification][hrm]") {
  const auto hull = Barge();
  const auto c = CaseWith(
      "[[compartment]]\nname = \"wing\"\nbox = { x_m = [45.0, 55.0], y_m = [-10.0, -8.0], z_m = [0.0, 12.0] }\npermeability = 0.95\n"
      "[[opening]]\nname = \"damage\"\nsolas_position_x_m = 50.0\n");
  const auto model = hrm::BuildDamageModel(loading::DamageSpecOf(c), hull);
  auto o = Intact();
  o.lost_spaces = hrm::LostSpaces(model);
  const auto lb = meshtool::SolveEquilibrium(hull, o, Start());
  const auto aw = hrm::SolveAddedWeight(hull, model, Intact(), Start());
  const auto& p = lb.position;
  const auto& q = aw.equilibrium.position;
  CHECK(std::abs(p.heel_rad - q.heel_rad) < 1e-6);
  CHECK(std::abs(p.trim_rad - q.trim_rad) < 1e-6);
  CHECK(std::abs(p.z_m - q.z_m) < 1e-6);
  CHECK(aw.floodwater_kg > 0);
  // Hand calculation (linear, lost buoyancy): sinkage over the intact waterplane, B shifts by the
  // lost volume's moment, tan(heel) = -(y_B - y_G) / GM' (B to port heels her to starboard? no:
  // the lost buoyancy is to starboard, so B moves to port and she lists to starboard, heel > 0).
  const double mu = 0.95, l = 10, b = 2, yc = -9;
  const double a_lost = mu * l * b, a_int = kL * kB - a_lost;
  const double t1 = kT + mu * l * b * kT / a_int;
  const double v0 = kL * kB * kT;
  const double y_b = -(mu * l * b * t1 * yc) / v0;
  const double y_f = -(a_lost * yc) / a_int;
  const double i_t = kL * std::pow(kB, 3) / 12 + kL * kB * y_f * y_f - (mu * l * std::pow(b, 3) / 12 + a_lost * (yc - y_f) * (yc - y_f));
  const double gm = t1 / 2 + i_t / v0 - kKG;
  const double heel_hand = std::atan(y_b / gm);
  CHECK(p.heel_rad > 0);
  CHECK(std::abs(std::tan(p.heel_rad) - std::tan(heel_hand)) / std::tan(heel_hand) < 0.01);
  CHECK(std::abs(p.z_m - t1) < 0.01);
}

TEST_CASE("The reshaped hull is closed, outward and has the right volume", "[verification][hrm]") {
  const auto hull = Barge();
  const auto c = CaseWith(
      "[[compartment]]\nname = \"wing\"\nbox = { x_m = [40.0, 60.0], y_m = [-10.0, -4.0], z_m = [0.0, 8.0] }\npermeability = 0.95\n"
      "[[opening]]\nname = \"damage\"\nsolas_position_x_m = 50.0\n");
  const auto model = hrm::BuildDamageModel(loading::DamageSpecOf(c), hull);
  const auto reshaped = hrm::ReshapeHull(hull, model);
  const auto report = meshtool::CheckMesh(reshaped);
  CHECK(report.passed());
  CHECK(report.stats.boundary_edges == 0);
  const double v_hull = kL * kB * kD, v_comp = model.compartments[0].volume_m3;
  CHECK(Rel(v_comp, 20.0 * 6.0 * 8.0) < 1e-12);
  CHECK(Rel(report.stats.volume, v_hull - v_comp) < 1e-9);
  std::size_t walls = 0;
  for (auto t : reshaped.tags) walls += t == hrm::kTagCompartmentWall;
  CHECK(walls > 0);
  // With plating (the default 0.02 m), the shell stays except at the opening: a smaller hole.
  const auto plated = hrm::BuildDamageModel(loading::DamageSpecOf(CaseWith(
      "[[compartment]]\nname = \"wing\"\nbox = { x_m = [40.0, 60.0], y_m = [-10.0, -4.0], z_m = [0.0, 8.0] }\n"
      "[[opening]]\nname = \"damage\"\nsolas_position_x_m = 50.0\n", 0.02)), hull);
  const auto plated_mesh = hrm::ReshapeHull(hull, plated);
  CHECK(meshtool::CheckMesh(plated_mesh).passed());
  CHECK(Rel(plated.compartments[0].volume_m3, 20.0 * 5.98 * 7.98) < 1e-12);
}

TEST_CASE("Two connected adjacent compartments equal one compartment of their union", "[verification][hrm]") {
  const auto hull = Barge();
  const auto two = hrm::BuildDamageModel(loading::DamageSpecOf(CaseWith(
      "[[compartment]]\nname = \"a\"\nbox = { x_m = [40.0, 50.0], y_m = [-10.0, -4.0], z_m = [0.0, 8.0] }\nconnected_to = [\"b\"]\n"
      "[[compartment]]\nname = \"b\"\nbox = { x_m = [50.0, 60.0], y_m = [-10.0, -4.0], z_m = [0.0, 8.0] }\n"
      "[[opening]]\nname = \"damage\"\npolygon_m = [[44.0, -10.0, 1.0], [46.0, -10.0, 1.0], [46.0, -10.0, 3.0]]\n")), hull);
  const auto one = hrm::BuildDamageModel(loading::DamageSpecOf(CaseWith(
      "[[compartment]]\nname = \"ab\"\nbox = { x_m = [40.0, 60.0], y_m = [-10.0, -4.0], z_m = [0.0, 8.0] }\n"
      "[[opening]]\nname = \"damage\"\npolygon_m = [[44.0, -10.0, 1.0], [46.0, -10.0, 1.0], [46.0, -10.0, 3.0]]\n")), hull);
  REQUIRE(two.compartments[1].flooded);  // flooded through the connection
  auto o2 = Intact(), o1 = Intact();
  o2.lost_spaces = hrm::LostSpaces(two);
  o1.lost_spaces = hrm::LostSpaces(one);
  const auto e2 = meshtool::SolveEquilibrium(hull, o2, Start());
  const auto e1 = meshtool::SolveEquilibrium(hull, o1, Start());
  CHECK(std::abs(e2.position.z_m - e1.position.z_m) < 1e-9);
  CHECK(std::abs(e2.position.heel_rad - e1.position.heel_rad) < 1e-9);
  CHECK(std::abs(e2.position.trim_rad - e1.position.trim_rad) < 1e-9);
  const double v2 = meshtool::CheckMesh(hrm::ReshapeHull(hull, two)).stats.volume;
  const double v1 = meshtool::CheckMesh(hrm::ReshapeHull(hull, one)).stats.volume;
  CHECK(Rel(v2, v1) < 1e-9);
}

TEST_CASE("Reshaping is deterministic: identical bytes", "[unit][hrm]") {
  const auto hull = Barge();
  const auto model = hrm::BuildDamageModel(loading::DamageSpecOf(CaseWith(kCentral, 0.02)), hull);
  test::TempDir tmp;
  meshtool::WriteMesh(tmp.File("a.gdf"), hrm::ReshapeHull(hull, model));
  meshtool::WriteMesh(tmp.File("b.gdf"), hrm::ReshapeHull(hull, hrm::BuildDamageModel(loading::DamageSpecOf(CaseWith(kCentral, 0.02)), hull)));
  CHECK(test::ReadText(tmp.File("a.gdf")) == test::ReadText(tmp.File("b.gdf")));
}

// Issue 22: the damaged ro-ro's panel mesh differed between machines (4250, 4262, 4270 body
// panels from three) and the sweep caches missed. The remesher's choices are discontinuous in
// its input: coordinates moved by up to two units in the last place (what one processor's libm
// gives against another's) changed the 1691 panels of the bundled ro-ro's reshaped body into
// 1671-1685 before its input was rounded (hrm::kRemeshQuantumM). The same for the lid's
// triangulation of the waterline (near-cocircular grid points).
TEST_CASE("Remeshing and the waterplane lid do not follow the last bits of their input", "[unit][hrm]") {
  const loading::LoadingCondition st = loading::LoadCondition(std::string(BREACH_SOURCE_DIR) + "/data/cases/roro-demo/case.toml");
  const loading::DamagedCondition d = loading::AnalyseDamage(st);
  const hrm::ThinReshapedHull reshaped = hrm::ReshapeHullThin(st.hull, d.model);
  const auto pos = d.lost_buoyancy.position;
  const meshtool::WettedSurface body = meshtool::ExtractWettedSurface(reshaped.body, pos, d.options);
  auto nudge = [](double x, int n) {
    for (; n > 0; --n) x = std::nextafter(x, 1e300);
    for (; n < 0; ++n) x = std::nextafter(x, -1e300);
    return x;
  };
  const core::Mesh reference = hrm::RemeshForPanels(body.mesh, 3.27, "ro-ro body");
  const auto wl = d.lost_buoyancy.hydrostatics.waterline_segments;
  const core::Mesh lid = hrm::TriangulateWaterplane(wl, pos, d.options.reference_point_m, 8.0);
  for (int trial = 1; trial <= 3; ++trial) {
    core::Mesh m = body.mesh;
    std::size_t i = 0;
    for (auto& v : m.vertices)
      for (int k = 0; k < 3; ++k, ++i)
        if (v[k] != 0.0) v[k] = nudge(v[k], static_cast<int>((i * 7 + static_cast<std::size_t>(trial) * 3) % 5) - 2);
    const core::Mesh r = hrm::RemeshForPanels(m, 3.27, "ro-ro body");
    INFO("trial " << trial << ": " << r.num_panels() << " panels against " << reference.num_panels());
    CHECK(core::GeometryHash({&r}) == core::GeometryHash({&reference}));
    auto moved = wl;
    for (auto& s : moved)
      for (auto& x : s)
        for (int k = 0; k < 3; ++k) x[k] = nudge(x[k], static_cast<int>((i++ + static_cast<std::size_t>(trial)) % 5) - 2);
    auto p2 = pos;
    p2.heel_rad = nudge(p2.heel_rad, trial);
    const core::Mesh l2 = hrm::TriangulateWaterplane(moved, p2, d.options.reference_point_m, 8.0);
    REQUIRE(l2.num_panels() == lid.num_panels());
    CHECK(l2.panels == lid.panels);
    double gap = 0.0;
    for (std::size_t j = 0; j < lid.num_vertices(); ++j) gap = std::max(gap, (l2.vertices[j] - lid.vertices[j]).norm());
    CHECK(gap < 1e-9);
  }
}

// Issue 22: `breach run` gave the bundled ro-ro's damaged body 4262 panels in one run and 4270 in
// the next (its sweep caches missed). CGAL's corefinement, given the same operands, renumbered
// its result now and then (one call in a hundred on the reshaped hull: 14 vertices and 179 panels
// in another order, the same geometry), and the remesher's choices follow its input's order. Now
// the Booleans' results and the remesher's input are put in the geometry's own order
// (core::SortCanonically): a surface numbered otherwise gives the same bytes from both.
TEST_CASE("The Booleans and the remesher do not follow the numbering of their input", "[unit][hrm]") {
  const loading::LoadingCondition st = loading::LoadCondition(std::string(BREACH_SOURCE_DIR) + "/data/cases/roro-demo/case.toml");
  const loading::DamagedCondition d = loading::AnalyseDamage(st);
  // The same surface numbered otherwise: vertices and panels in a shuffled order, each triangle's
  // cycle started at another corner (its normal kept; a quad's start is its diagonal, kept).
  auto renumbered = [](const core::Mesh& m, unsigned seed) {
    std::mt19937 rng(seed);
    std::vector<std::int32_t> perm(m.num_vertices());
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    core::Mesh out;
    out.vertices.resize(m.num_vertices());
    for (std::size_t i = 0; i < perm.size(); ++i) out.vertices[static_cast<std::size_t>(perm[i])] = m.vertices[i];
    std::vector<std::size_t> order(m.num_panels());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::shuffle(order.begin(), order.end(), rng);
    for (std::size_t i : order) {
      core::Panel p = m.panels[i];
      const int n = p.size();
      for (int k = 0; k < n; ++k) p.v[static_cast<std::size_t>(k)] = perm[static_cast<std::size_t>(p.v[static_cast<std::size_t>(k)])];
      if (n == 3) std::rotate(p.v.begin(), p.v.begin() + static_cast<long>(rng() % 3u), p.v.begin() + 3);
      out.panels.push_back(p);
      if (!m.tags.empty()) out.tags.push_back(m.tags[i]);
    }
    return out;
  };
  const core::Mesh& hull = st.hull;
  const core::Mesh& cutter = d.model.compartments.front().cutter;
  const core::Mesh difference = hrm::Boolean(hull, cutter, hrm::BooleanOp::kDifference, "reference");
  const hrm::ThinReshapedHull reshaped = hrm::ReshapeHullThin(hull, d.model);
  const meshtool::WettedSurface body = meshtool::ExtractWettedSurface(reshaped.body, d.lost_buoyancy.position, d.options);
  const core::Mesh remeshed = hrm::RemeshForPanels(body.mesh, 3.27, "ro-ro body");
  for (unsigned seed : {1u, 2u}) {
    INFO("renumbering " << seed);
    const core::Mesh other_hull = renumbered(hull, seed);
    REQUIRE(core::GeometryHash({&other_hull}) != core::GeometryHash({&hull}));
    const core::Mesh diff2 = hrm::Boolean(other_hull, renumbered(cutter, seed + 10), hrm::BooleanOp::kDifference, "renumbered");
    CHECK(core::GeometryHash({&diff2}) == core::GeometryHash({&difference}));
    const core::Mesh other_body = renumbered(body.mesh, seed + 20);
    REQUIRE(core::GeometryHash({&other_body}) != core::GeometryHash({&body.mesh}));
    const core::Mesh m2 = hrm::RemeshForPanels(other_body, 3.27, "ro-ro body");
    INFO(m2.num_panels() << " panels against " << remeshed.num_panels());
    CHECK(core::GeometryHash({&m2}) == core::GeometryHash({&remeshed}));
  }
}

TEST_CASE("SOLAS damage length and survival factor", "[unit][hrm]") {
  CHECK(hrm::SolasDamageLength(170) == Approx(8.1));
  CHECK(hrm::SolasDamageLength(400) == Approx(11.0));
  meshtool::GzCurve curve;
  for (int d = 0; d <= 40; ++d) {
    meshtool::GzPoint p;
    p.heel_rad = core::DegToRad(d);
    p.converged = true;
    p.gz_m = 0.01 * (d - 5) * (d < 30 ? 1.0 : -1.0) + (d >= 30 ? 0.5 : 0.0);  // positive from 5 to ~35 deg
    curve.points.push_back(p);
  }
  const auto s = hrm::SolasSurvivalFactor(curve, core::DegToRad(5));
  CHECK(s.k == 1.0);
  CHECK(s.gz_max_m >= 0.12);
  CHECK(s.range_deg >= 16.0);
  CHECK(s.s == Approx(1.0));
  const auto s2 = hrm::SolasSurvivalFactor(curve, core::DegToRad(11));
  CHECK(s2.k == Approx(std::sqrt((15.0 - 11.0) / 8.0)));
  CHECK(s2.ship_type == "passenger");
}

TEST_CASE("SOLAS Reg. 7-2 by hand: ship type limits, GZmax inside the range only, down-flooding either side (issue 16)",
          "[unit][hrm]") {
  // A triangle GZ: 0 at 10 deg, 0.06 m at 20 deg, 0 at 30 deg, negative to 40, then positive again
  // from 50 deg (beyond the range: must not count). theta_e = 10 deg, range 20 deg.
  auto make = [](double side) {
    meshtool::GzCurve curve;
    for (int d = -10; d <= 70; ++d) {
      meshtool::GzPoint p;
      p.heel_rad = side * core::DegToRad(d);
      p.converged = true;
      const double gz = d <= 20 ? 0.006 * (d - 10) : d <= 40 ? 0.06 - 0.006 * (d - 20) : -0.06 + 0.02 * (d - 40);
      p.gz_m = side * gz;
      curve.points.push_back(p);
    }
    return curve;
  };
  for (double side : {1.0, -1.0}) {
    INFO("side " << side);
    auto curve = make(side);
    const auto p = hrm::SolasSurvivalFactor(curve, side * core::DegToRad(10), "passenger", 0.34);
    CHECK(p.range_deg == Approx(20.0).margin(1e-9));
    CHECK(p.range_end == "GZ vanishes");
    CHECK(p.range_end_deg == Approx(side * 30.0).margin(1e-9));
    CHECK(p.gz_max_m == Approx(0.06).margin(1e-12));  // not the 0.6 m beyond the range
    const double k = std::sqrt((15.0 - 10.0) / 8.0);
    CHECK(p.k == Approx(k));
    CHECK(p.s == Approx(k * std::pow(0.06 / 0.12 * 1.0, 0.25)));
    CHECK(p.gm_m == 0.34);
    // A cargo ship: K = 1 up to 25 deg.
    const auto c = hrm::SolasSurvivalFactor(curve, side * core::DegToRad(10), "cargo");
    CHECK(c.k == 1.0);
    CHECK(c.theta_min_deg == 25.0);
    CHECK(c.theta_max_deg == 30.0);
    CHECK(c.s == Approx(std::pow(0.5, 0.25)));
    // Down-flooding at 25 deg on this side ends the range there; GZmax still 0.06 m at 20 deg.
    (side > 0 ? curve.criteria.downflooding_angle_rad : curve.criteria.downflooding_angle_negative_rad) = side * core::DegToRad(25);
    const auto f = hrm::SolasSurvivalFactor(curve, side * core::DegToRad(10));
    CHECK(f.range_deg == Approx(15.0).margin(1e-9));
    CHECK(f.range_end == "down-flooding");
    // Down-flooding on the other side does not count.
    meshtool::GzCurve other = make(side);
    (side > 0 ? other.criteria.downflooding_angle_negative_rad : other.criteria.downflooding_angle_rad) = -side * core::DegToRad(25);
    CHECK(hrm::SolasSurvivalFactor(other, side * core::DegToRad(10)).range_deg == Approx(20.0).margin(1e-9));
  }
  meshtool::GzCurve curve;
  CHECK_THROWS_AS(hrm::SolasSurvivalFactor(curve, 0.0, "tanker"), core::InputError);
}

TEST_CASE("Damage bad input names the item", "[unit][hrm]") {
  const auto hull = Barge();
  auto err = [&](const std::string& extra) {
    try {
      hrm::BuildDamageModel(loading::DamageSpecOf(CaseWith(extra)), hull);
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(err("[[compartment]]\nname = \"out\"\nbox = { x_m = [200.0, 210.0], y_m = [0.0, 1.0], z_m = [0.0, 1.0] }\n"),
             Contains("compartment 'out'") && Contains("outside the hull"));
  CHECK_THAT(err("[[compartment]]\nname = \"c\"\nbox = { x_m = [40.0, 50.0], y_m = [-10.0, -4.0], z_m = [0.0, 8.0] }\n"
                 "[[opening]]\nname = \"far\"\npolygon_m = [[90.0, -10.0, 1.0], [92.0, -10.0, 1.0], [92.0, -10.0, 2.0]]\n"),
             Contains("opening 'far'") && Contains("reaches no compartment"));
  CHECK_THAT(err("[[compartment]]\nname = \"c\"\nbox = { x_m = [40.0, 50.0], y_m = [-10.0, -4.0], z_m = [0.0, 8.0] }\n"
                 "[[opening]]\nname = \"high\"\npolygon_m = [[44.0, -10.0, 13.0], [46.0, -10.0, 13.0], [46.0, -10.0, 14.0]]\n"),
             Contains("opening 'high'") && Contains("above the deck"));
  CHECK_THAT(err("[[compartment]]\nname = \"c\"\nbox = { x_m = [40.0, 50.0], y_m = [-10.0, -4.0], z_m = [0.0, 8.0] }\n"
                 "connected_to = [\"nowhere\"]\n"),
             Contains("unknown compartment 'nowhere'"));
  CHECK_THROWS_WITH(CaseWith("[[compartment]]\nbox = { x_m = [40.0, 50.0], y_m = [-10.0, -4.0], z_m = [0.0, 8.0] }\npermeability = 0.0\n"),
                    Contains("permeability"));
  // A self-intersecting hull (two overlapping boxes, not merged) is refused by the Boolean step.
  auto bad = Barge();
  bad.Append(meshtool::GenerateBox({40, -12, 2}, {60, -5, 6}, 1, 1, 1));
  try {
    hrm::BuildDamageModel(loading::DamageSpecOf(CaseWith("[[compartment]]\nname = \"c\"\nbox = { x_m = [40.0, 50.0], y_m = [-10.0, -4.0], z_m = [0.0, 8.0] }\n")), bad);
    FAIL("no error for a self-intersecting hull");
  } catch (const core::InputError& e) {
    CHECK_THAT(std::string(e.what()), Contains("intersects itself") || Contains("not"));
  }
}

TEST_CASE("Waterplane lid and flooded free surface of a plated box", "[verification][hrm]") {
  const auto hull = Barge();
  const double t = 0.02;
  const auto model = hrm::BuildDamageModel(loading::DamageSpecOf(CaseWith(kCentral, t)), hull);
  auto o = Intact();
  o.lost_spaces = hrm::LostSpaces(model);
  const auto eq = meshtool::SolveEquilibrium(hull, o, Start());
  const core::Mesh lid = hrm::TriangulateWaterplane(eq.hydrostatics.waterline_segments, eq.position, o.reference_point_m, 1.0);
  auto co = Intact();
  co.mass_kg.reset();
  const auto hc = meshtool::ComputeHydrostatics(model.compartments[0].mesh, eq.position, co);
  const core::Mesh free_surface = hrm::TriangulateWaterplane(hc.waterline_segments, eq.position, o.reference_point_m, 1.0);
  // The compartment inside the plating: 10 m x (B - 2 t); the lid is the rest of L x B.
  const double a_free = 10.0 * (kB - 2 * t);
  CHECK(Rel(core::Integrate(free_surface).area, a_free) < 1e-9);
  CHECK(Rel(core::Integrate(lid).area, kL * kB - a_free) < 1e-9);
  for (std::size_t i = 0; i < lid.num_panels(); ++i) REQUIRE(lid.Geometry(i).normal.z() > 0.999);
  // Interior points at 1 m spacing: panels of about the grid size (mean area under 1 m^2).
  CHECK(core::Integrate(lid).area / static_cast<double>(lid.num_panels()) < 1.0);
  const auto lid_check = meshtool::CheckMesh(lid);
  // A valid flat patch: no defect beyond being open along the waterline and enclosing no volume.
  // (The panel method's quality warnings, size jumps of the constrained Delaunay triangulation
  // along the 2 cm plating, are advice on the mesh, not defects of the patch.)
  for (const auto& f : lid_check.findings) {
    INFO(f.code << ": " << f.message);
    CHECK((f.code == "open_at_waterline" || f.code == "zero_volume" || f.code == "aspect_ratio" || f.code == "neighbour_area_ratio"));
  }
  for (const auto& x : lid.vertices) CHECK(std::abs(x.z() - eq.position.z_m) < 1e-9);
}

TEST_CASE("Compartments from mesh files, deck openings as down-flooding points", "[unit][hrm]") {
  const auto hull = Barge();
  test::TempDir tmp;
  meshtool::WriteMesh(tmp.File("wing.gdf"), meshtool::GenerateBox({40, -9, 1}, {60, -4, 8}, 2, 1, 1));
  meshtool::WriteMesh(tmp.File("outside.gdf"), meshtool::GenerateBox({40, -12, 1}, {60, -4, 8}, 2, 1, 1));
  const std::string base = "[ship]\nmesh = \"barge.gdf\"\nmass_kg = 1.0e7\ncog_m = [50.0, 0.0, 7.0]\ndepth_m = 12.0\n";
  const auto c = core::ParseCase(base + "[[compartment]]\nname = \"wing\"\nmesh = \"wing.gdf\"\n"
                                        "[[opening]]\nname = \"hatch\"\nkind = \"deck\"\npolygon_m = [[50.0, -6.0, 12.0], [51.0, -6.0, 12.0], [51.0, -5.0, 12.0]]\n"
                                        "connects = [\"wing\"]\n",
                                 tmp.File("case.toml"));
  const auto model = hrm::BuildDamageModel(loading::DamageSpecOf(c), hull);
  CHECK(Rel(model.compartments[0].volume_m3, 20.0 * 5.0 * 7.0) < 1e-12);
  CHECK_FALSE(model.compartments[0].flooded);  // a deck opening does not flood by itself
  const auto out = core::ParseCase(base + "[[compartment]]\nname = \"bad\"\nmesh = \"outside.gdf\"\n", tmp.File("case.toml"));
  CHECK_THROWS_WITH(hrm::BuildDamageModel(loading::DamageSpecOf(out), hull), Contains("compartment 'bad'") && Contains("outside the hull"));
}

TEST_CASE("The automatic lid leaves out a strake's open waterline chain and says so (issue 16)", "[unit][hrm]") {
  // A vertical cylinder R = 2 cut at z = 0, and a zero-thickness strake's waterline cut: a segment
  // from a waterline vertex outward, and one beside the hull altogether. The lid is the disc alone
  // (its area as without them), and the note names the open chains.
  const auto cylinder = meshtool::GenerateCylinder(2.0, -3.0, 1.0, 48, 4, 6);
  meshtool::FloatingPosition pos;
  const auto wet = meshtool::ExtractWettedSurface(cylinder, pos, meshtool::HydrostaticsOptions{});
  std::string note;
  const double area = core::Integrate(hrm::AutoLid(wet, false, false, &note)).area;
  CHECK(note.empty());
  // The 48-gon, its corners rounded to 1 um (hrm::kRemeshQuantumM): at most 0.71 um times its
  // 12.5 m perimeter, 7e-7 of the area.
  CHECK(area == Approx(0.5 * 48 * 4.0 * std::sin(2 * core::kPi / 48)).epsilon(1e-6));
  auto with_strake = wet;
  const core::Vec3 root = wet.waterline.front()[0];
  with_strake.waterline.push_back({root, root + 0.8 * core::Vec3(root.x(), root.y(), 0).normalized()});
  with_strake.waterline.push_back({core::Vec3(5, 0, 0), core::Vec3(6, 0, 0)});
  const double area2 = core::Integrate(hrm::AutoLid(with_strake, false, false, &note)).area;
  CHECK(area2 == Approx(area).epsilon(1e-9));
  CHECK_THAT(note, Catch::Matchers::Contains("2 waterline segment(s) of open chains") && Catch::Matchers::Contains("strake"));
  // Nothing but open chains: no lid, said plainly.
  meshtool::WettedSurface strakes_only = wet;
  strakes_only.waterline = {{core::Vec3(5, 0, 0), core::Vec3(6, 0, 0)}};
  CHECK_THROWS_WITH(hrm::AutoLid(strakes_only, false, false), Catch::Matchers::Contains("no closed loop that encloses area"));
}

TEST_CASE("A compartment meeting a curved shell at a grazing angle still gives a closed reshaped hull", "[verification][hrm]") {
  // Found by the tutorial: the generated ro-ro at 4 m panels, a full-breadth engine room forward
  // of the parallel midbody (x 40-56 m, z 1.5-9.5 m, where the bilge and the flare curve). The
  // exact Boolean rounded to doubles left a sliver with coincident corners and two copies of a
  // vertex 0.1 mm apart: `breach hrm` refused its own output. Now the reshaped hull passes its
  // check, and its volume is the hull's less the space.
  meshtool::RoroParticulars p;
  const core::Mesh hull = meshtool::GenerateRoro(p, 4.0);
  const std::string text =
      "[ship]\nmesh = \"roro.gdf\"\nmass_kg = 2.1487e7\ncog_m = [77.79, 0.0, 10.5]\n"
      "[[compartment]]\nname = \"engine-room\"\nbox = { x_m = [40.0, 56.0], y_m = [-13.5, 13.5], z_m = [1.5, 9.5] }\npermeability = 0.85\n"
      "[[opening]]\nname = \"side-damage\"\nsolas_position_x_m = 48.0\n";
  const auto model = hrm::BuildDamageModel(loading::DamageSpecOf(core::ParseCase(text, "/cases/roro/case.toml")), hull);
  const auto reshaped = hrm::ReshapeHull(hull, model);
  const auto report = meshtool::CheckMesh(reshaped);
  INFO(report.findings.size() << " findings; volume " << report.stats.volume);
  CHECK(report.passed());
  CHECK(report.stats.boundary_edges == 0);
  // The hull less the space (inside its 0.02 m plating) and the opening's hole through the plating
  // (a few m^3 of some 50,000).
  CHECK(Rel(report.stats.volume, core::Integrate(hull).volume.x() - model.compartments[0].volume_m3) < 1e-4);
}
