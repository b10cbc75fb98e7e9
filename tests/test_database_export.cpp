// The database's exports read back (database/export.h): WAMIT's .1 / .3 / .hst of our run on
// WAMIT's test01 cylinder against WAMIT's own test01 output, and the BEMIO file through the BEMIO
// reader (the h5py read of a real database's exports is tests/cli_db.cmake).
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>

#include "breach/bem/solver.h"
#include "breach/core/units.h"
#include "breach/database/bemio.h"
#include "breach/database/export.h"
#include "breach/dynamics/rigid_body.h"
#include "breach/meshtool/io.h"
#include "test_util.h"
#include "wamit_out.h"

using namespace breach;

namespace {

const std::string kData = BREACH_TEST_DATA_DIR;
constexpr double kRho = 1025.0, kG = 9.80665;

double Rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

// Our run on WAMIT's own test01 mesh at its first two periods (the third lies on an irregular
// frequency of this body without a lid), as a database slice.
database::DatabaseSlice Test01Slice(const std::vector<double>& periods) {
  const auto mesh = meshtool::ReadGdf(kData + "/wamit-test01/test01.gdf");
  bem::BemOptions o;
  o.rho_kg_m3 = kRho;
  o.gravity_m_s2 = kG;
  o.headings_rad = {0.0};
  const bem::BemSolver solver(mesh, o);
  database::DatabaseSlice s;
  s.file = "test01";
  s.condition = "intact";
  s.rho_kg_m3 = kRho;
  s.g_m_s2 = kG;
  s.depth_m = std::numeric_limits<double>::infinity();
  s.headings_rad = {0.0};
  for (double t : periods) {  // longest first: omega ascends
    const double w = 2.0 * core::kPi / t;
    const auto r = solver.Solve(w);
    s.omega_rad_s.push_back(w);
    s.added_mass.push_back(r.added_mass);
    s.damping.push_back(r.damping);
    s.excitation.push_back(r.excitation);
    s.froude_krylov.push_back(r.froude_krylov);
    s.diffraction.push_back(r.diffraction);
  }
  s.added_mass_zero = 1.1 * s.added_mass.front();  // stand-ins: only their rows are checked
  s.added_mass_infinite = 0.9 * s.added_mass.back();
  s.stiffness = core::Matrix66::Zero();
  s.stiffness(2, 2) = kRho * kG * core::kPi;  // rho g S of the R = 1 waterplane
  s.mass = dynamics::RigidBodyMass(kRho * core::kPi * 0.5, core::Vec3(0, 0, -0.25), core::Vec3(0.5, 0.5, 0.7));
  s.displaced_volume_m3 = core::kPi * 0.5;
  s.centre_of_buoyancy_m = core::Vec3(0, 0, -0.25);
  return s;
}

}  // namespace

TEST_CASE("WAMIT export of the test01 cylinder, read back, matches WAMIT's own test01 output", "[regression][database]") {
  const auto ref = test::ReadWamitOut(kData + "/bem/wamit-test01.out");
  REQUIRE(ref.size() == 3);
  const std::vector<double> periods{ref[0].period_s, ref[1].period_s};
  const database::DatabaseSlice s = Test01Slice(periods);
  const test::TempDir dir;
  const auto files = database::WriteWamit(dir.File("test01"), s);
  CHECK(files.size() == 3);  // .1, .3, .hst (no RAOs in this slice)
  // .1: PER I J A B (A / rho, B / (rho omega), L = 1).
  std::map<std::tuple<double, int, int>, std::pair<double, double>> one;
  bool zero_row = false, infinite_row = false;
  {
    std::ifstream in(dir.File("test01.1"));
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      double per = 0, a = 0, b = 0;
      int i = 0, j = 0;
      ls >> per >> i >> j >> a;
      REQUIRE(ls);
      zero_row |= per < 0.0;
      infinite_row |= per == 0.0;
      if (per > 0.0) {
        ls >> b;
        REQUIRE(ls);
        one[{std::round(per * 1e5), i, j}] = {a, b};
      }
    }
  }
  CHECK(zero_row);      // PER = -1 (omega = 0) and PER = 0 (infinite omega): HydroDyn needs both
  CHECK(infinite_row);
  // .3: PER BETA I Mod Pha Re Im (X / (rho g A), phase in degrees, e^{+i omega t} as WAMIT's).
  std::map<std::pair<double, int>, std::pair<double, double>> three;
  {
    std::ifstream in(dir.File("test01.3"));
    double per, beta, mod, pha, re, im;
    int i;
    while (in >> per >> beta >> i >> mod >> pha >> re >> im) {
      CHECK(std::hypot(re, im) == Approx(mod).epsilon(1e-8));
      three[{std::round(per * 1e5), i}] = {mod, pha};
    }
  }
  // Against WAMIT within the tolerances of test_bem_solver's test01 case (1 %, 1 deg): the file
  // carries our values faithfully in WAMIT's normalisation.
  for (const auto& w : {ref[0], ref[1]}) {
    const double key = std::round(w.period_s * 1e5);
    INFO("T = " << w.period_s);
    for (auto [i, j] : {std::pair{0, 0}, {2, 2}, {3, 3}, {4, 4}, {0, 4}, {1, 3}}) {
      INFO("A" << i + 1 << j + 1);
      REQUIRE(one.count({key, i + 1, j + 1}));
      CHECK(Rel(one[{key, i + 1, j + 1}].first, w.a[i][j]) < 0.01);
    }
    for (auto [i, j] : {std::pair{0, 0}, {2, 2}, {4, 4}, {0, 4}}) {
      INFO("B" << i + 1 << j + 1);
      CHECK(Rel(one[{key, i + 1, j + 1}].second, w.b[i][j]) < 0.01);
    }
    for (int i : {0, 2, 4}) {
      INFO("X" << i + 1);
      REQUIRE(three.count({key, i + 1}));
      CHECK(Rel(three[{key, i + 1}].first, w.haskind_mod[static_cast<std::size_t>(i)]) < 0.01);
      CHECK(std::abs(three[{key, i + 1}].second - w.haskind_pha[static_cast<std::size_t>(i)]) < 1.0);
    }
  }
  // .hst: C / (rho g): the waterplane area pi in heave.
  std::ifstream hst(dir.File("test01.hst"));
  int i = 0, j = 0;
  double c = 0;
  bool heave = false;
  while (hst >> i >> j >> c)
    if (i == 3 && j == 3) heave = std::abs(c - core::kPi) < 1e-9;
  CHECK(heave);
}

TEST_CASE("BEMIO export read back by the BEMIO reader: our dimensional values", "[unit][database]") {
  const database::DatabaseSlice s = Test01Slice({8.971402, 2.006403});
  const test::TempDir dir;
  database::RadiationIrf irf;
  irf.t_s = {0.0, 0.5, 1.0};
  irf.k = {2.0 * s.damping[0], s.damping[1], 0.5 * s.damping[0]};
  database::WriteBemio(dir.File("body.h5"), s, database::BodyPropertiesOf(s, "cylinder"), &irf);
  const database::BemioBody b = database::ReadBemio(dir.File("body.h5"));
  CHECK(b.code == "breach");
  CHECK(b.rho_kg_m3 == kRho);
  REQUIRE(b.omega_rad_s.size() == 2);
  for (std::size_t w = 0; w < 2; ++w) {
    CHECK(b.omega_rad_s[w] == s.omega_rad_s[w]);
    CHECK((b.added_mass[w] - s.added_mass[w]).cwiseAbs().maxCoeff() <= 1e-12 * s.added_mass[w].cwiseAbs().maxCoeff());
    CHECK((b.damping[w] - s.damping[w]).cwiseAbs().maxCoeff() <= 1e-12 * s.damping[w].cwiseAbs().maxCoeff());
  }
  CHECK((b.added_mass_infinite - s.added_mass_infinite).cwiseAbs().maxCoeff() <= 1e-12 * s.added_mass_infinite.cwiseAbs().maxCoeff());
  CHECK(b.stiffness(2, 2) == Approx(s.stiffness(2, 2)).epsilon(1e-12));
  REQUIRE(b.irf.size() == 3);
  CHECK((b.irf[1] - irf.k[1]).cwiseAbs().maxCoeff() <= 1e-12 * irf.k[1].cwiseAbs().maxCoeff());
  // The centre of gravity back from the mass matrix.
  const auto p = database::BodyPropertiesOf(s, "cylinder");
  CHECK(p.cg.z() == Approx(-0.25).epsilon(1e-12));
  CHECK(p.cg.x() == Approx(0.0).margin(1e-12));
}
