// Generated meshes: closed, outward, and converging at second order to the exact area and volume.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "breach/core/units.h"
#include "breach/meshtool/check.h"
#include "breach/meshtool/generate.h"
#include "support/convergence.h"

using namespace breach;
using core::kPi;

namespace {

struct Errors {
  double area, volume;
};

void RequireSecondOrder(const std::vector<Errors>& errs) {
  std::vector<double> ea, ev;
  for (const auto& e : errs) {
    ea.push_back(e.area);
    ev.push_back(e.volume);
  }
  for (double p : test::ObservedOrders(ea)) CHECK(p == Approx(2.0).margin(0.1));
  for (double p : test::ObservedOrders(ev)) CHECK(p == Approx(2.0).margin(0.1));
}

}  // namespace

TEST_CASE("Sphere area and volume converge at second order", "[verification][generate]") {
  const double r = 2.0;
  std::vector<Errors> errs;
  for (int n : {8, 16, 32, 64}) {
    const auto m = meshtool::GenerateSphere(r, core::Vec3(1, 2, 3), n, 2 * n);
    REQUIRE(meshtool::CheckMesh(m).passed());
    const auto in = core::Integrate(m);
    errs.push_back({std::abs(in.area - 4 * kPi * r * r) / (4 * kPi * r * r),
                    std::abs(in.volume[0] - 4.0 / 3.0 * kPi * r * r * r) / (4.0 / 3.0 * kPi * r * r * r)});
    CHECK(in.volume_centroid.isApprox(core::Vec3(1, 2, 3), 1e-12));
  }
  RequireSecondOrder(errs);
  CHECK(errs.back().volume < 2e-3);
}

TEST_CASE("Vertical cylinder area and volume converge at second order", "[verification][generate]") {
  const double r = 1.5, h = 3.0;
  std::vector<Errors> errs;
  for (int n : {12, 24, 48, 96}) {
    const auto m = meshtool::GenerateCylinder(r, -2.0, 1.0, n, n / 4, n / 8);
    REQUIRE(meshtool::CheckMesh(m).passed());
    const auto in = core::Integrate(m);
    const double area = 2 * kPi * r * h + 2 * kPi * r * r, vol = kPi * r * r * h;
    errs.push_back({std::abs(in.area - area) / area, std::abs(in.volume[0] - vol) / vol});
  }
  RequireSecondOrder(errs);
}

TEST_CASE("Box area and volume are exact at every resolution", "[verification][generate]") {
  // Flat faces are represented exactly, so the error is round-off at every h (stronger than a
  // convergence order, which would be undefined).
  for (int n : {1, 2, 4, 8}) {
    const auto m = meshtool::GenerateBox({-5, -2, -1}, {5, 2, 3}, 2 * n, n, n);
    REQUIRE(meshtool::CheckMesh(m).passed());
    const auto in = core::Integrate(m);
    CHECK(in.area == Approx(2 * (10 * 4 + 10 * 4 + 4 * 4)).epsilon(1e-13));
    for (int k = 0; k < 3; ++k) CHECK(in.volume[k] == Approx(160.0).epsilon(1e-13));
    CHECK(in.volume_centroid.isApprox(core::Vec3(0, 0, 1), 1e-12));
  }
}

TEST_CASE("Hemisphere, Wigley and ro-ro meshes are valid and outward", "[unit][generate]") {
  const auto open = meshtool::GenerateHemisphere(5.0, 16, 32, false);
  const auto rep = meshtool::CheckMesh(open);
  CHECK(rep.passed());
  CHECK(rep.stats.open_at_waterline);
  CHECK(core::Integrate(open).volume[0] == Approx(2.0 / 3.0 * kPi * 125).epsilon(0.01));
  CHECK(meshtool::CheckMesh(meshtool::GenerateHemisphere(5.0, 16, 32, true, 4)).stats.boundary_edges == 0);

  // Wigley: V = (4/9) L B T exactly for the parabolic hull; the panel mesh converges to it.
  const auto w = meshtool::GenerateWigley(100, 10, 6.25, 80, 20);
  CHECK(meshtool::CheckMesh(w).passed());
  CHECK(core::Integrate(w).volume[0] == Approx(4.0 / 9.0 * 100 * 10 * 6.25).epsilon(0.005));

  meshtool::RoroParticulars p;
  const auto roro = meshtool::GenerateRoro(p, 3.0);
  const auto rr = meshtool::CheckMesh(roro);
  CHECK(rr.passed());
  CHECK(rr.stats.boundary_edges == 0);
  core::Vec3 lo, hi;
  roro.BoundingBox(&lo, &hi);
  CHECK(hi.x() - lo.x() == Approx(p.length_m));
  CHECK(hi.y() - lo.y() == Approx(p.beam_m));
  CHECK(lo.z() == Approx(0.0).margin(1e-12));
  CHECK(hi.z() == Approx(p.top_m));
  CHECK(roro.tags.size() == roro.num_panels());
}

TEST_CASE("Refine splits every panel in four and keeps the surface and its watertightness", "[unit][generate]") {
  // Box (flat quads) and a closed sphere (quads and pole triangles): area and volume of the box
  // exactly, the sphere's from the same flat facets (its quads are planar), watertight after.
  const auto box = meshtool::GenerateBox({-5, -2, -1}, {5, 2, 3}, 4, 2, 2);
  const auto sphere = meshtool::GenerateSphere(2.0, core::Vec3(0, 0, -3), 6, 12);
  for (const auto* m : {&box, &sphere}) {
    const auto r = meshtool::Refine(*m, 2);
    CHECK(r.num_panels() == 16 * m->num_panels());
    REQUIRE(meshtool::CheckMesh(r).passed());
    const auto a = core::Integrate(*m), b = core::Integrate(r);
    CHECK(b.area == Approx(a.area).epsilon(1e-12));
    CHECK(b.volume[2] == Approx(a.volume[2]).epsilon(1e-12));
  }
  auto tagged = box;
  tagged.tags.assign(tagged.num_panels(), 7);
  const auto rt = meshtool::Refine(tagged, 1);
  REQUIRE(rt.tags.size() == rt.num_panels());
  CHECK(std::all_of(rt.tags.begin(), rt.tags.end(), [](int t) { return t == 7; }));
}
