// `mesh check` finds each defect class in a small crafted mesh; `mesh repair` fixes the fixable.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "breach/meshtool/check.h"
#include "breach/meshtool/generate.h"

using namespace breach;
using meshtool::CheckMesh;
using meshtool::Severity;

namespace {

const meshtool::Finding* Find(const meshtool::CheckReport& r, const std::string& code) {
  for (const auto& f : r.findings)
    if (f.code == code) return &f;
  return nullptr;
}

core::Mesh Box() { return meshtool::GenerateBox({0, 0, 0}, {4, 2, 1}, 4, 2, 1); }

}  // namespace

TEST_CASE("A clean closed box passes with no findings", "[unit][check]") {
  const auto r = CheckMesh(Box());
  CHECK(r.passed());
  CHECK(r.findings.empty());
  CHECK(r.stats.volume == Approx(8.0));
  CHECK(r.stats.quads == r.stats.panels);
}

TEST_CASE("check: a hole is reported with its boundary edges", "[unit][check]") {
  auto m = Box();
  m.panels.erase(m.panels.begin() + 3);
  const auto r = CheckMesh(m);
  CHECK_FALSE(r.passed());
  const auto* f = Find(r, "boundary_edges");
  REQUIRE(f);
  CHECK(f->count == 4);
  CHECK(f->edges.size() == 4);
  CHECK(r.stats.boundary_loops == 1);
}

TEST_CASE("check: a hull cut at the waterline is recognised, not a hole", "[unit][check]") {
  const auto r = CheckMesh(meshtool::GenerateCylinder(1.0, -0.5, 0.0, 32, 2, 3, true));
  CHECK(r.passed());
  REQUIRE(Find(r, "open_at_waterline"));
  CHECK(r.stats.open_at_waterline);
  CHECK(r.stats.waterline_z == Approx(0.0).margin(1e-12));
  CHECK(r.stats.volume > 0);
}

TEST_CASE("check: non-manifold edges", "[unit][check]") {
  auto m = Box();
  // A fin sharing one edge of the top face: that edge now has three panels.
  const auto& top = m.panels.back();
  const auto a = top.v[0], b = top.v[1];
  m.vertices.push_back(core::Vec3(0.5, 0.5, 3.0));
  m.panels.push_back(core::Panel::Triangle(a, b, static_cast<std::int32_t>(m.vertices.size() - 1)));
  const auto r = CheckMesh(m);
  const auto* f = Find(r, "non_manifold_edges");
  REQUIRE(f);
  CHECK(f->count >= 1);
  CHECK_FALSE(r.passed());
}

TEST_CASE("check: inconsistent orientation names the edges", "[unit][check]") {
  auto m = Box();
  std::swap(m.panels[5].v[1], m.panels[5].v[3]);
  const auto r = CheckMesh(m);
  const auto* f = Find(r, "inconsistent_orientation");
  REQUIRE(f);
  CHECK(f->count == 4);
  CHECK_FALSE(r.passed());
}

TEST_CASE("check: inward normals from the signed volume", "[unit][check]") {
  auto m = Box();
  m.FlipAll();
  const auto r = CheckMesh(m);
  REQUIRE(Find(r, "inward_normals"));
  CHECK(r.stats.volume == Approx(-8.0));
  CHECK_FALSE(r.passed());
}

TEST_CASE("check: degenerate panels", "[unit][check]") {
  auto m = Box();
  // A zero-area sliver: three collinear points on an existing edge line, away from the box.
  const auto n = static_cast<std::int32_t>(m.vertices.size());
  m.vertices.push_back({10, 0, 0});
  m.vertices.push_back({11, 0, 0});
  m.vertices.push_back({12, 0, 0});
  m.panels.push_back(core::Panel::Triangle(n, n + 1, n + 2));
  const auto r = CheckMesh(m);
  const auto* f = Find(r, "degenerate_panels");
  REQUIRE(f);
  CHECK(f->panels == std::vector<std::int64_t>{static_cast<std::int64_t>(m.num_panels() - 1)});
}

TEST_CASE("check: non-planar quads", "[unit][check]") {
  auto m = Box();
  // Move one corner of the top off its plane; its four neighbours warp.
  const auto v = m.panels.back().v[2];
  m.vertices[static_cast<std::size_t>(v)].z() += 0.1;
  const auto r = CheckMesh(m);
  const auto* f = Find(r, "non_planar_panels");
  REQUIRE(f);
  CHECK(f->severity == Severity::kWarning);
  CHECK(f->count >= 1);
}

TEST_CASE("check: duplicate vertices", "[unit][check]") {
  auto m = Box();
  // Give one panel its own copy of a shared corner: a crack of zero width.
  m.vertices.push_back(m.vertex(m.panels[0], 0));
  m.panels[0].v[0] = static_cast<std::int32_t>(m.vertices.size() - 1);
  const auto r = CheckMesh(m);
  const auto* f = Find(r, "duplicate_vertices");
  REQUIRE(f);
  CHECK(f->count == 1);
  CHECK_FALSE(r.passed());
}

TEST_CASE("check: NaN and infinite coordinates", "[unit][check]") {
  auto m = Box();
  m.vertices[3].y() = std::numeric_limits<double>::quiet_NaN();
  m.vertices[4].x() = std::numeric_limits<double>::infinity();
  const auto r = CheckMesh(m);
  const auto* f = Find(r, "non_finite_coordinates");
  REQUIRE(f);
  CHECK(f->vertices == std::vector<std::int64_t>{3, 4});
  CHECK_FALSE(f->panels.empty());
  CHECK_FALSE(r.passed());
}

TEST_CASE("check: panel statistics and panels per wavelength", "[unit][check]") {
  const auto m = meshtool::GenerateBox({0, 0, 0}, {10, 10, 10}, 2, 2, 2);  // 5 m panels, diameter 7.07 m
  meshtool::CheckOptions o;
  o.omega_max_rad_s = 2.0;  // deep-water wavelength 2 pi g / w^2 = 15.4 m: about 2 panels
  const auto r = CheckMesh(m, o);
  CHECK(r.stats.panel_size_max == Approx(std::sqrt(50.0)));
  CHECK(r.stats.aspect_ratio_max == Approx(1.0));
  CHECK(r.stats.panels_per_wavelength == Approx(2 * 3.141592653589793 * 9.80665 / 4.0 / std::sqrt(50.0)));
  const auto* f = Find(r, "panels_per_wavelength");
  REQUIRE(f);
  CHECK(f->count == m.num_panels());
  CHECK(r.passed());  // a warning, not an error
}

TEST_CASE("repair fixes duplicates, orientation, inward normals and degenerate panels", "[unit][check]") {
  auto m = Box();
  const auto clean_volume = core::Integrate(m).volume[0];
  m.vertices.push_back(m.vertex(m.panels[0], 0) + core::Vec3(1e-9, 0, 0));  // near-duplicate
  m.panels[0].v[0] = static_cast<std::int32_t>(m.vertices.size() - 1);
  std::swap(m.panels[5].v[1], m.panels[5].v[3]);  // one panel flipped
  m.FlipAll();                                     // and all inward
  const auto n = static_cast<std::int32_t>(m.vertices.size());
  m.vertices.push_back({1.5, 1.5, 0.5});  // not a box vertex
  m.panels.push_back(core::Panel::Triangle(n, n, n));  // degenerate
  REQUIRE_FALSE(CheckMesh(m).passed());

  const auto rep = meshtool::RepairMesh(m);
  CHECK(rep.merged_vertices == 1);
  CHECK(rep.dropped_degenerate == 1);
  CHECK(rep.flipped_for_consistency == 1);
  CHECK(rep.flipped_outward == m.num_panels());
  const auto after = CheckMesh(m);
  CHECK(after.passed());
  CHECK(after.findings.empty());
  CHECK(core::Integrate(m).volume[0] == Approx(clean_volume));
}

TEST_CASE("repair leaves a hole it cannot fill reported", "[unit][check]") {
  auto m = Box();
  m.panels.pop_back();
  meshtool::RepairMesh(m);
  CHECK_FALSE(CheckMesh(m).passed());
}

TEST_CASE("check: the panel method's view: slivers, abrupt size changes, facing thin skins", "[unit][check]") {
  {  // a 1 m cube cut in 18 along x: side panels 1/18 x 1 m (aspect 18, below 20) next to
     // 1 m^2 end panels (area ratio 18 > 16)
    const auto r = CheckMesh(meshtool::GenerateBox({0, 0, 0}, {1, 1, 1}, 18, 1, 1));
    CHECK(Find(r, "aspect_ratio") == nullptr);
    const auto* f = Find(r, "neighbour_area_ratio");
    REQUIRE(f != nullptr);
    CHECK(f->count == 4 * 2);  // the four long faces' end panels, at both ends
    CHECK(r.stats.neighbour_area_ratio_max == Approx(18.0));
    CHECK(Find(r, "facing_surfaces") == nullptr);
  }
  {  // a 30 m x 1 m x 1 m bar in one panel per face: aspect 30
    const auto r = CheckMesh(meshtool::GenerateBox({0, 0, 0}, {30, 1, 1}, 1, 1, 1));
    const auto* f = Find(r, "aspect_ratio");
    REQUIRE(f != nullptr);
    CHECK(f->count == 4);
  }
  {  // a plate 2 m x 2 m, 1 cm thick, panels 0.5 m: its two skins face each other 1 cm apart
    const auto r = CheckMesh(meshtool::GenerateBox({0, 0, 0}, {2, 2, 0.01}, 4, 4, 1));
    const auto* f = Find(r, "facing_surfaces");
    REQUIRE(f != nullptr);
    CHECK(f->count == 2 * 16);  // every panel of both skins (edge panels touch only their rim)
    CHECK(f->message.find("closest 0.01 m") != std::string::npos);
    CHECK(r.passed());  // warnings only
  }
  {  // the same plate 2 m thick: the skins are farther apart than a panel
    const auto r = CheckMesh(meshtool::GenerateBox({0, 0, 0}, {2, 2, 2}, 4, 4, 4));
    CHECK(Find(r, "facing_surfaces") == nullptr);
    CHECK(r.findings.empty());
  }
}
