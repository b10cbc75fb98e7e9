// The NEMOH test cases against the peer codes' results shipped with them (tests/data/bem):
// - 1_Cylinder (R = 5, draft 10, NEMOH's 600-panel mesh) against Aquaplus (Cw.tec, Fex.tec),
//   rotations and moments about (0, 0, -7.5);
// - 3_NonSymmetrical (NEMOH's 280-panel mesh) against HydroStar (AddedMass_ij, Damping_ij,
//   f?f1st.rao), rotations about the origin, wave phases referred to (3.3333, 1.6667).
// Both in deep water, rho = 1000, g = 9.81. Tolerance: 3 % of each curve's peak over the compared
// frequencies (the figure; the two codes' own meshes and panel schemes differ from ours).
// At the end, HAMS's OC4 DeepCwind semi-submersible benchmark in 200 m on HAMS's own mesh.
#include <catch2/catch.hpp>
#include <array>
#include <cmath>
#include <limits>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "breach/bem/limits.h"
#include "breach/bem/solver.h"
#include "breach/core/units.h"
#include "breach/hrm/lid.h"
#include "breach/meshtool/generate.h"
#include "breach/meshtool/hydrostatics.h"
#include "breach/meshtool/io.h"
#include "support/convergence.h"
#include "source_method.h"
#include "test_util.h"

using namespace breach;

namespace {

const std::string kData = BREACH_TEST_DATA_DIR;

// Aquaplus Cw.tec: zones "Force sur 1- Mvt de 1 ij" with rows (omega, damping, added mass, -).
std::map<int, std::vector<std::array<double, 3>>> ReadAquaplusCoefficients(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  std::map<int, std::vector<std::array<double, 3>>> zones;
  std::string line;
  int current = -1;
  while (std::getline(in, line)) {
    const auto p = line.find("Mvt de");
    if (p != std::string::npos) {
      std::istringstream s(line.substr(p + 6));
      int body;
      s >> body >> current;
      continue;
    }
    std::istringstream s(line);
    double w, b, a, ainf;
    if (current > 0 && (s >> w >> b >> a >> ainf)) zones[current].push_back({w, a, b});
  }
  return zones;
}

// Aquaplus Fex.tec: per period, |F| of the six components then their phases (degrees).
std::vector<std::array<double, 13>> ReadAquaplusExcitation(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  std::string line;
  for (int i = 0; i < 3; ++i) std::getline(in, line);  // VARIABLES header
  std::vector<std::array<double, 13>> rows;
  std::array<double, 13> r{};
  while (true) {
    bool ok = true;
    for (double& v : r) ok = ok && static_cast<bool>(in >> v);
    if (!ok) break;
    rows.push_back(r);
  }
  return rows;
}

// HydroStar .dat / .rao: rows (omega, amplitude, phase in degrees) after '#' comments.
std::vector<std::array<double, 3>> ReadHydroStar(const std::string& path) {
  INFO(path);
  auto rows = test::ReadRows3(path);
  REQUIRE(!rows.empty());
  return rows;
}

struct Curve {
  std::vector<double> ours, ref;
  double Peak() const {
    double p = 0.0;
    for (double v : ref) p = std::max(p, std::abs(v));
    return p;
  }
  double WorstOfPeak() const {
    double w = 0.0;
    for (std::size_t i = 0; i < ours.size(); ++i)
      if (!std::isnan(ours[i])) w = std::max(w, std::abs(ours[i] - ref[i]));
    return w / std::max(Peak(), 1e-300);
  }
};

}  // namespace

namespace {

// The NEMOH cylinder against Aquaplus with either formulation; returns the worst difference.
double CheckAquaplusCylinder(bem::Formulation formulation) {
  const auto coef = ReadAquaplusCoefficients(kData + "/bem/aquaplus-cylinder/Cw.tec");
  const auto fex = ReadAquaplusExcitation(kData + "/bem/aquaplus-cylinder/Fex.tec");
  REQUIRE(coef.size() == 12);
  REQUIRE(fex.size() == 150);
  const auto mesh = meshtool::ReadNemoh(kData + "/nemoh/Cylinder.dat");
  bem::BemOptions o;
  o.rho_kg_m3 = 1000.0;
  o.gravity_m_s2 = 9.81;
  o.reference_point_m = {0, 0, -7.5};
  o.formulation = formulation;
  const bem::BemSolver solver(mesh, o);
  // Aquaplus has no irregular-frequency removal: its first spike is at omega = 2.74-2.78 (ours,
  // on this mesh and without a lid, nearby); the comparison stays below it.
  const double omegas[] = {0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0, 2.2, 2.4};
  std::map<int, Curve> a, b;
  std::array<Curve, 6> x;
  for (double w : omegas) {
    const auto r = solver.Solve(w);
    for (const auto& [ij, rows] : coef) {
      const int i = ij / 10 - 1, j = ij % 10 - 1;
      const auto row = std::find_if(rows.begin(), rows.end(), [&](const auto& q) { return std::abs(q[0] - w) < 1e-6; });
      REQUIRE(row != rows.end());
      a[ij].ours.push_back(r.added_mass(i, j));
      a[ij].ref.push_back((*row)[1]);
      b[ij].ours.push_back(r.damping(i, j));
      b[ij].ref.push_back((*row)[2]);
    }
    const auto row = std::find_if(fex.begin(), fex.end(), [&](const auto& q) { return std::abs(2.0 * core::kPi / q[0] - w) < 1e-4; });
    REQUIRE(row != fex.end());
    for (int k = 0; k < 6; ++k) {
      x[static_cast<std::size_t>(k)].ours.push_back(std::abs(r.excitation(k, 0)));
      x[static_cast<std::size_t>(k)].ref.push_back((*row)[static_cast<std::size_t>(1 + k)]);
    }
  }
  // Curves that vanish for this axisymmetric body (couplings such as A13, and yaw damping, whose
  // peak is round-off of either code) are skipped: peak below 1e-3 of the largest diagonal peak.
  double a_scale = 0.0, b_scale = 0.0;
  for (int ii : {11, 22, 33}) {
    a_scale = std::max(a_scale, a.at(ii).Peak());
    b_scale = std::max(b_scale, b.at(ii).Peak());
  }
  double worst = 0.0;
  for (const auto& [ij, c] : a) {
    if (c.Peak() < 1e-3 * a_scale) continue;
    INFO("A" << ij << " worst " << c.WorstOfPeak() << " of its peak " << c.Peak());
    CHECK(c.WorstOfPeak() < 0.03);
    worst = std::max(worst, c.WorstOfPeak());
  }
  for (const auto& [ij, c] : b) {
    if (c.Peak() < 1e-3 * b_scale) continue;
    INFO("B" << ij << " worst " << c.WorstOfPeak() << " of its peak " << c.Peak());
    CHECK(c.WorstOfPeak() < 0.03);
    worst = std::max(worst, c.WorstOfPeak());
  }
  for (int k : {0, 2, 4}) {
    INFO("|X" << k + 1 << "| worst " << x[static_cast<std::size_t>(k)].WorstOfPeak());
    CHECK(x[static_cast<std::size_t>(k)].WorstOfPeak() < 0.03);
    worst = std::max(worst, x[static_cast<std::size_t>(k)].WorstOfPeak());
  }
  return worst;
}

}  // namespace

TEST_CASE("NEMOH cylinder R = 5, draft 10 against Aquaplus: 6x6 A, B and excitation", "[regression][bem]") {
  const double worst = CheckAquaplusCylinder(bem::Formulation::kPotential);
  WARN("NEMOH cylinder against Aquaplus: worst difference " << worst << " of a curve's peak");
}

TEST_CASE("NEMOH cylinder against Aquaplus, source formulation (Aquaplus's scheme)", "[regression][bem]") {
  const double worst = CheckAquaplusCylinder(bem::Formulation::kSource);
  WARN("NEMOH cylinder against Aquaplus, source formulation: worst difference " << worst << " of a curve's peak");
}

namespace {

// The NEMOH non-symmetrical prism against HydroStar, in three parts so that each stays short under
// the sanitizers: part 0 and 1 solve alternate ones of the compared frequencies (the peaks that
// scale the differences come from all of HydroStar's compared values in both), part 2 the
// long-wave heave checks.
void CheckNonSymmetrical(int part) {
  const std::string dir = kData + "/bem/hydrostar-nonsymmetrical/";
  // NEMOH's 280-panel mesh of this sharp-edged body is too coarse for 3 %: against HydroStar our
  // A66 is 6.5 % high on it, 2.0 % on the mesh refined once (1120 panels, same surface) and 0.3 %
  // refined twice (4480 panels); sway and yaw damping and forces likewise (B66 at omega = 1.62:
  // +6.3, +3.9, +2.4 %). The comparison uses the twice-refined mesh.
  const auto mesh = meshtool::Refine(meshtool::ReadNemoh(kData + "/nemoh/NonSymmetrical.dat"), 2);
  bem::BemOptions o;
  o.rho_kg_m3 = 1000.0;
  o.gravity_m_s2 = 9.81;
  // The prism's first irregular frequency (interior Dirichlet mode (2, 1) of the right-angled
  // triangle with 10 m legs: k = sqrt(5) pi / 10, omega^2 = g k coth(10 k)) is 2.62 rad/s, above
  // HydroStar's range; the waterplane is lidded as HydroStar does.
  const auto wet = meshtool::ExtractWettedSurface(mesh, meshtool::FloatingPosition{}, meshtool::HydrostaticsOptions{});
  const auto lid = hrm::TriangulateWaterplane(wet.waterline, meshtool::FloatingPosition{}, core::Vec3::Zero(), 0.5);
  const bem::BemSolver solver(mesh, o, lid);
  std::map<int, std::vector<std::array<double, 3>>> ra, rb;
  for (int i = 1; i <= 6; ++i)
    for (int j = 1; j <= i; ++j) {
      ra[10 * i + j] = ReadHydroStar(dir + "AddedMass_" + std::to_string(10 * i + j) + ".dat");
      rb[10 * i + j] = ReadHydroStar(dir + "Damping_" + std::to_string(10 * i + j) + ".dat");
    }
  const char* names[] = {"fxf1st.rao", "fyf1st.rao", "fzf1st.rao", "mxf1st.rao", "myf1st.rao", "mzf1st.rao"};
  std::array<std::vector<std::array<double, 3>>, 6> rx;
  for (int k = 0; k < 6; ++k) rx[static_cast<std::size_t>(k)] = ReadHydroStar(dir + names[k]);
  REQUIRE(ra[11].size() == 41);
  // Every fourth HydroStar frequency (0.1 ... 2.0 rad/s in steps of 0.0475: 0.19 apart).
  std::map<int, Curve> a, b;
  std::array<Curve, 6> xre, xim;
  const double x0 = 10.0 / 3.0;  // HydroStar's wave reference point (10/3, 5/3); its y does not enter at heading 0
  for (std::size_t f = 0; f < ra[11].size() && part < 2; f += 4) {
    const double w = ra[11][f][0];
    const bool solve = static_cast<int>((f / 4) % 2) == part;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    bem::FrequencyResult r;
    if (solve) r = solver.Solve(w);
    else {
      r.added_mass.setConstant(nan);
      r.damping.setConstant(nan);
      r.excitation = core::Matrix6Xcd::Constant(6, 1, std::complex<double>(nan, nan));
      r.wavenumber_per_m = w * w / o.gravity_m_s2;
    }
    for (const auto& [ij, rows] : ra) {
      const int i = ij / 10 - 1, j = ij % 10 - 1;
      // HydroStar writes each coefficient as amplitude and phase 0 or 180 deg.
      a[ij].ours.push_back(r.added_mass(i, j));
      a[ij].ref.push_back(rows[f][1] * std::cos(core::DegToRad(rows[f][2])));
      b[ij].ours.push_back(r.damping(i, j));
      b[ij].ref.push_back(rb[ij][f][1] * std::cos(core::DegToRad(rb[ij][f][2])));
    }
    // Our phases refer to the wave crest at the origin; HydroStar's to (x0, 5/3): the incident
    // elevation there is e^{-i k x0} for heading 0, so X_hs = X e^{+i k x0}. Time convention: the
    // comparison below finds HydroStar's e^{+i omega t} phases equal to ours (no conjugation).
    const double k = r.wavenumber_per_m;
    for (int c = 0; c < 6; ++c) {
      const auto& row = rx[static_cast<std::size_t>(c)][f];
      REQUIRE(std::abs(row[0] - w) < 1e-6);
      const std::complex<double> ours = r.excitation(c, 0) * std::exp(std::complex<double>(0.0, k * x0));
      const std::complex<double> ref = std::polar(row[1], core::DegToRad(row[2]));
      xre[static_cast<std::size_t>(c)].ours.push_back(ours.real());
      xre[static_cast<std::size_t>(c)].ref.push_back(ref.real());
      xim[static_cast<std::size_t>(c)].ours.push_back(ours.imag());
      xim[static_cast<std::size_t>(c)].ref.push_back(ref.imag());
    }
  }
  // Our potential formulation on the refined mesh against HydroStar (the like-for-like
  // comparison, HydroStar's scheme on its mesh, is "our source formulation on NEMOH's mesh
  // against HydroStar" below: within 0.5 %). Not within 3 %: heave is 5 % (A33) and 7 % (B33) below
  // HydroStar at every frequency, the heave couplings up to 22 % of their scale; at omega 1.8-2.0
  // (not the irregular frequency, which is at 2.62; the lid moves B66 there by 0.1 %) Im X6 4.6 %,
  // B66 and Im X2 3.1 % of their peaks. HydroStar's numbers are those of a constant-panel source
  // method on NEMOH's 280-panel mesh: a second panel method of that kind (tests/source_method.h)
  // reproduces all of them within 0.5 % of peak on that mesh, and refined it converges to the
  // values of ours (the tests below). So these differences are the reference's discretisation
  // (8 % in its long-wave heave damping, which breaks the energy balance with its own X3 by
  // 8.4 %; ours meets it), not ours. They are held at their present level so that they cannot get
  // worse unnoticed; everything else at 3 % (observed at most 2.8 %).
  const std::map<std::string, double> open = {{"A31", 0.19}, {"A32", 0.12}, {"A33", 0.055}, {"A43", 0.07}, {"A53", 0.04}, {"A63", 0.07},
                                              {"B31", 0.23}, {"B32", 0.18}, {"B33", 0.08}, {"B43", 0.185}, {"B53", 0.09}, {"B63", 0.225},
                                              {"B66", 0.035}, {"Im X2", 0.035}, {"Im X6", 0.05}};
  double worst = 0.0, worst_closed = 0.0;
  auto check = [&](const std::string& what, const Curve& c, double scale) {
    const double e = [&] {
      double m = 0.0;
      for (std::size_t i = 0; i < c.ours.size(); ++i)
        if (!std::isnan(c.ours[i])) m = std::max(m, std::abs(c.ours[i] - c.ref[i]));
      return m / scale;
    }();
    INFO(what << " worst " << e << " of the peak " << scale);
    const auto it = open.find(what);
    CHECK(e < (it == open.end() ? 0.03 : it->second));
    worst = std::max(worst, e);
    if (it == open.end()) worst_closed = std::max(worst_closed, e);
  };
  if (part < 2) {
    for (const auto& [ij, c] : a) {
      // Couplings far below the diagonal terms are compared against the geometric mean of the
      // diagonal peaks (their own peak is round-off-sized for some, e.g. A31).
      const double scale = std::max(c.Peak(), 0.05 * std::sqrt(a[ij / 10 * 11].Peak() * a[ij % 10 * 11].Peak()));
      check("A" + std::to_string(ij), c, scale);
    }
    for (const auto& [ij, c] : b) {
      const double scale = std::max(c.Peak(), 0.05 * std::sqrt(b[ij / 10 * 11].Peak() * b[ij % 10 * 11].Peak()));
      check("B" + std::to_string(ij), c, scale);
    }
    for (int c = 0; c < 6; ++c) {
      const double scale = std::max(xre[static_cast<std::size_t>(c)].Peak(), xim[static_cast<std::size_t>(c)].Peak());
      check("Re X" + std::to_string(c + 1), xre[static_cast<std::size_t>(c)], scale);
      check("Im X" + std::to_string(c + 1), xim[static_cast<std::size_t>(c)], scale);
    }
    WARN("NEMOH non-symmetrical body against HydroStar, part " << part << ": worst difference " << worst << " of a curve's peak; "
                                                                  << worst_closed << " outside the open heave/yaw/sway list");
    return;
  }
  // Heave damping against HydroStar's own heave excitation: at omega = 0.1 (k L = 0.01) X3 does not
  // depend on the heading, and the radiated energy gives B33 = k omega |X3|^2 / (2 rho g^2) (deep
  // water). Ours meets it to 0.1 %, HydroStar's B33 exceeds it by 8.4 %: the heave difference
  // above is HydroStar's.
  {
    const auto r = solver.Solve(0.1);
    const double k = r.wavenumber_per_m, x3 = rx[2][0][1];
    const double b33 = k * 0.1 * x3 * x3 / (2.0 * 1000.0 * 9.81 * 9.81);
    WARN("B33 at omega = 0.1 from HydroStar's |X3| by the energy flux " << b33 << ": ours " << r.damping(2, 2) << ", HydroStar's " << rb[33][0][1]);
    CHECK(std::abs(r.damping(2, 2) / b33 - 1.0) < 0.01);
  }
  // The long-wave limit, exact for any body in deep water: X3 -> rho g Awp whatever the heading,
  // so B33 -> rho omega^3 Awp^2 / (2 g). At omega = 0.02-0.06 (k T <= 0.004) ours is within 1 %.
  // Aquaplus's run of this body (its Cw.tec, tests/data/bem/aquaplus-nonsymmetrical) exceeds the
  // limit by 7-8 %, as HydroStar's B33 exceeds its own energy balance by 8.4 % at omega = 0.1:
  // both references' heave damping is off, by the amount that separates them from us.
  {
    double awp = 0.0;
    for (std::size_t i = 0; i < mesh.num_panels(); ++i) awp -= mesh.Geometry(i).area * mesh.Geometry(i).normal.z();
    CHECK(awp == Approx(50.0).epsilon(1e-9));  // a right triangle with 10 m legs
    const auto aquaplus = ReadAquaplusCoefficients(kData + "/bem/aquaplus-nonsymmetrical/Cw.tec");
    for (const auto& row : aquaplus.at(33)) {
      const double omega = row[0];
      if (omega > 0.065) continue;
      const double limit = 1000.0 * omega * omega * omega * awp * awp / (2.0 * 9.81);
      const auto r = solver.Solve(omega);
      INFO("omega = " << omega << ": long-wave B33 " << limit << ", ours " << r.damping(2, 2) << ", Aquaplus's " << row[2]);
      CHECK(std::abs(r.damping(2, 2) / limit - 1.0) < 0.01);
      CHECK(row[2] / limit - 1.0 > 0.05);  // the reference's excess, recorded (docs/theory/bem.md)
    }
  }
}

}  // namespace

TEST_CASE("NEMOH non-symmetrical body against HydroStar: 6x6 A, B and excitation, part 1", "[regression][bem]") { CheckNonSymmetrical(0); }
TEST_CASE("NEMOH non-symmetrical body against HydroStar: 6x6 A, B and excitation, part 2", "[regression][bem]") { CheckNonSymmetrical(1); }
TEST_CASE("NEMOH non-symmetrical body: long-wave heave damping against the references' own", "[regression][bem]") { CheckNonSymmetrical(2); }

// What the references computed. HydroStar's and Aquaplus's prism coefficients are those of a
// constant-panel source method on NEMOH's 280-panel mesh: tests/source_method.h (a second panel
// method, source formulation, written apart from bem/'s potential formulation) reproduces them.
namespace {

struct HydroStarPrism {
  std::map<int, std::vector<std::array<double, 3>>> a, b;
  std::array<std::vector<std::array<double, 3>>, 6> x;
};

HydroStarPrism ReadHydroStarPrism() {
  const std::string dir = kData + "/bem/hydrostar-nonsymmetrical/";
  HydroStarPrism h;
  for (int i = 1; i <= 6; ++i)
    for (int j = 1; j <= i; ++j) {
      h.a[10 * i + j] = ReadHydroStar(dir + "AddedMass_" + std::to_string(10 * i + j) + ".dat");
      h.b[10 * i + j] = ReadHydroStar(dir + "Damping_" + std::to_string(10 * i + j) + ".dat");
    }
  const char* names[] = {"fxf1st.rao", "fyf1st.rao", "fzf1st.rao", "mxf1st.rao", "myf1st.rao", "mzf1st.rao"};
  for (int k = 0; k < 6; ++k) h.x[static_cast<std::size_t>(k)] = ReadHydroStar(dir + names[k]);
  return h;
}

// The largest difference of a named curve ("A31", "B66", "Re X2", ...) of HydroStar's prism, over
// its scale: its own peak, at least 5 % of the geometric mean of the two diagonal peaks for a
// coupling (a small coupling's own peak is round-off-sized), the larger of the real and imaginary
// parts' peaks for a force.
double WorstOfScale(const std::map<std::string, Curve>& curves, const std::string& name) {
  double scale = 0.0;
  if (name[0] == 'A' || name[0] == 'B') {
    const int ij = std::stoi(name.substr(1));
    const auto diag = [&](int d) { return curves.at(name.substr(0, 1) + std::to_string(11 * d)).Peak(); };
    scale = std::max(curves.at(name).Peak(), 0.05 * std::sqrt(diag(ij / 10) * diag(ij % 10)));
  } else {
    const std::string k = name.substr(4);
    scale = std::max(curves.at("Re X" + k).Peak(), curves.at("Im X" + k).Peak());
  }
  const Curve& c = curves.at(name);
  double m = 0.0;
  for (std::size_t i = 0; i < c.ours.size(); ++i) m = std::max(m, std::abs(c.ours[i] - c.ref[i]));
  return m / scale;
}

}  // namespace

TEST_CASE("NEMOH prism: a source method on NEMOH's 280 panels reproduces HydroStar", "[regression][bem]") {
  // Every tenth HydroStar frequency (0.1, 0.575, 1.05, 1.525, 2.0 rad/s), the full 6x6 A and B and
  // the six forces (real and imaginary parts), each against its curve's peak over these
  // frequencies as in the comparison above. Tolerance 1 %: the two source codes differ only in
  // quadrature details (HydroStar's wave term on a panel, ours at its centroid); observed 0.4 %.
  const auto ref = ReadHydroStarPrism();
  const auto mesh = meshtool::ReadNemoh(kData + "/nemoh/NonSymmetrical.dat");
  const auto wet = meshtool::ExtractWettedSurface(mesh, meshtool::FloatingPosition{}, meshtool::HydrostaticsOptions{});
  REQUIRE(wet.mesh.num_panels() == 280);
  bem::BemOptions o;  // our potential formulation on the same mesh, for the record
  o.rho_kg_m3 = 1000.0;
  o.gravity_m_s2 = 9.81;
  const bem::BemSolver potential(wet.mesh, o);
  bem::BemOptions os = o;
  os.formulation = bem::Formulation::kSource;
  const bem::BemSolver source(wet.mesh, os);
  std::map<std::string, Curve> source_curves, potential_curves;
  const double x0 = 10.0 / 3.0;  // HydroStar's wave reference point (see CheckNonSymmetrical)
  for (std::size_t f = 0; f < ref.a.at(11).size(); f += 10) {
    const double w = ref.a.at(11)[f][0];
    const auto s = test::SolveSourceMethod(wet.mesh, w, 1000.0, 9.81, {0.0}, core::Vec3::Zero());
    const auto p = potential.Solve(w);
    // bem::Formulation::kSource is the same scheme: the two implementations agree to round-off.
    const auto q = source.Solve(w);
    CHECK((q.added_mass - s.added_mass).cwiseAbs().maxCoeff() < 1e-9 * s.added_mass.cwiseAbs().maxCoeff());
    CHECK((q.damping - s.damping).cwiseAbs().maxCoeff() < 1e-9 * s.damping.cwiseAbs().maxCoeff());
    CHECK((q.excitation - s.excitation).cwiseAbs().maxCoeff() < 1e-9 * s.excitation.cwiseAbs().maxCoeff());
    for (const auto& [ij, rows] : ref.a) {
      const int i = ij / 10 - 1, j = ij % 10 - 1;
      for (auto [name, value, pvalue, rrows] : {std::tuple{"A", s.added_mass(i, j), p.added_mass(i, j), &rows},
                                                 std::tuple{"B", s.damping(i, j), p.damping(i, j), &ref.b.at(ij)}}) {
        const double rv = (*rrows)[f][1] * std::cos(core::DegToRad((*rrows)[f][2]));
        source_curves[name + std::to_string(ij)].ours.push_back(value);
        source_curves[name + std::to_string(ij)].ref.push_back(rv);
        potential_curves[name + std::to_string(ij)].ours.push_back(pvalue);
        potential_curves[name + std::to_string(ij)].ref.push_back(rv);
      }
    }
    const std::complex<double> shift = std::exp(std::complex<double>(0.0, w * w / 9.81 * x0));
    for (int c = 0; c < 6; ++c) {
      const auto& row = ref.x[static_cast<std::size_t>(c)][f];
      REQUIRE(std::abs(row[0] - w) < 1e-6);
      const std::complex<double> rv = std::polar(row[1], core::DegToRad(row[2]));
      const std::complex<double> sv = s.excitation(c, 0) * shift, pv = p.excitation(c, 0) * shift;
      for (auto [part, a, b, r] : {std::tuple{"Re X", sv.real(), pv.real(), rv.real()}, std::tuple{"Im X", sv.imag(), pv.imag(), rv.imag()}}) {
        source_curves[part + std::to_string(c + 1)].ours.push_back(a);
        source_curves[part + std::to_string(c + 1)].ref.push_back(r);
        potential_curves[part + std::to_string(c + 1)].ours.push_back(b);
        potential_curves[part + std::to_string(c + 1)].ref.push_back(r);
      }
    }
  }
  double worst_source = 0.0, worst_potential = 0.0;
  std::string where_potential;
  for (const auto& [name, c] : source_curves) {
    const double e = WorstOfScale(source_curves, name), ep = WorstOfScale(potential_curves, name);
    INFO(name << ": source method " << e << ", potential formulation " << ep << " of the peak");
    CHECK(e < 0.01);
    worst_source = std::max(worst_source, e);
    if (ep > worst_potential) {
      worst_potential = ep;
      where_potential = name;
    }
  }
  WARN("NEMOH prism on NEMOH's 280 panels against HydroStar: source method within " << worst_source << " of each curve's peak; our potential formulation on the same mesh "
                                                                                     << worst_potential << " (" << where_potential << ")");
}

TEST_CASE("NEMOH prism: the source method's long-wave heave error is its flux error", "[verification][bem]") {
  // At omega = 0.1 (k T = 0.01) heave radiates as a point source: exact sources sum to
  // Awp / (4 pi) (the flux of n_z through the body leaves through the far field), and the damping
  // is linear in that sum. A collocated source distribution does not conserve the flux on a
  // coarse mesh of a sharp-edged body: on NEMOH's 280 panels the sum is 8.3 % high, and so are the
  // source method's B33 against the energy balance with its own X3 and HydroStar's B33 (8.4 %).
  // Both fall at first order with refinement; our potential formulation meets the balance on every
  // mesh (its far field is the exact n_z flux whatever the mesh).
  const double w = 0.1, k = w * w / 9.81, awp = 50.0;
  std::vector<double> flux_error, balance_error;
  bem::BemOptions o;
  o.rho_kg_m3 = 1000.0;
  o.gravity_m_s2 = 9.81;
  for (int levels : {0, 1}) {
    const auto mesh = meshtool::Refine(meshtool::ReadNemoh(kData + "/nemoh/NonSymmetrical.dat"), levels);
    const auto s = test::SolveSourceMethod(mesh, w, 1000.0, 9.81, {0.0}, core::Vec3::Zero());
    flux_error.push_back(4.0 * core::kPi * s.heave_source_sum.real() / awp - 1.0);
    balance_error.push_back(s.damping(2, 2) / (k * w * std::norm(s.excitation(2, 0)) / (2.0 * 1000.0 * 9.81 * 9.81)) - 1.0);
    const auto p = bem::BemSolver(mesh, o).Solve(w);
    const double potential_balance = p.damping(2, 2) / (k * w * std::norm(p.excitation(2, 0)) / (2.0 * 1000.0 * 9.81 * 9.81)) - 1.0;
    INFO(mesh.num_panels() << " panels: source sum error " << flux_error.back() << ", source B33 balance " << balance_error.back()
                           << ", potential B33 balance " << potential_balance);
    CHECK(std::abs(potential_balance) < 0.002);
    CHECK(std::abs(balance_error.back() - flux_error.back()) < 0.005);  // the damping error is the flux error
  }
  INFO("source sum error " << flux_error[0] << ", " << flux_error[1] << "; B33 balance " << balance_error[0] << ", " << balance_error[1]);
  CHECK(flux_error[0] > 0.07);  // 8.3 % on NEMOH's mesh, where HydroStar's B33 is 8.4 % above its own balance
  CHECK(test::ObservedOrder(flux_error[0], flux_error[1]) > 0.8);  // first order
}

TEST_CASE("NEMOH prism: source and potential formulations converge to the same coefficients", "[verification][bem]") {
  // 280, 1120, 4480 panels (NEMOH's mesh refined, same surface) at omega = 1.05: A33, B33, A66, B66
  // of both formulations, each extrapolated from its three meshes (Richardson with the observed
  // ratio of successive differences). The two limits agree within 1 % (observed 0.2-0.4 %),
  // while on NEMOH's mesh the two differ by 4 % (A33) to 6 % (A66): the references' heave and yaw
  // differences from our refined-mesh values are their mesh and formulation, not a physics term.
  const double w = 1.05;
  bem::BemOptions o;
  o.rho_kg_m3 = 1000.0;
  o.gravity_m_s2 = 9.81;
  std::array<std::vector<double>, 4> src, pot;  // A33, B33, A66, B66
  for (int levels : {0, 1, 2}) {
    const auto mesh = meshtool::Refine(meshtool::ReadNemoh(kData + "/nemoh/NonSymmetrical.dat"), levels);
    const auto s = test::SolveSourceMethod(mesh, w, 1000.0, 9.81, {}, core::Vec3::Zero());
    const auto p = bem::BemSolver(mesh, o).Solve(w);
    for (auto [q, i] : {std::pair{0, 2}, {2, 5}}) {
      src[static_cast<std::size_t>(q)].push_back(s.added_mass(i, i));
      src[static_cast<std::size_t>(q) + 1].push_back(s.damping(i, i));
      pot[static_cast<std::size_t>(q)].push_back(p.added_mass(i, i));
      pot[static_cast<std::size_t>(q) + 1].push_back(p.damping(i, i));
    }
  }
  auto extrapolate = [](const std::vector<double>& v) {
    const double d1 = v[1] - v[0], d2 = v[2] - v[1], ratio = d1 / d2;
    REQUIRE(ratio > 1.3);  // converging, monotone
    return v[2] + d2 / (ratio - 1.0);
  };
  const char* names[] = {"A33", "B33", "A66", "B66"};
  for (std::size_t q = 0; q < 4; ++q) {
    const double ls = extrapolate(src[q]), lp = extrapolate(pot[q]);
    INFO(names[q] << ": source " << src[q][0] << " " << src[q][1] << " " << src[q][2] << " -> " << ls << "; potential " << pot[q][0] << " "
                  << pot[q][1] << " " << pot[q][2] << " -> " << lp);
    CHECK(std::abs(ls / lp - 1.0) < 0.01);
  }
}

TEST_CASE("NEMOH prism: the yaw moment's phase at omega = 2 is HydroStar's mesh", "[regression][bem]") {
  // HydroStar's yaw moment at omega = 2 is 3-5 degrees in phase from ours on every mesh (126.1
  // against 120.4-121.6 degrees, 280 to 4480 panels). The source method gives HydroStar's phase on
  // NEMOH's 280 panels (126.2) and moves to ours with refinement (122.9, 122.0): the gap between
  // the two formulations halves with each refinement, 4.5, 2.5, 1.2 degrees.
  const double w = 2.0;
  const auto ref = ReadHydroStarPrism();
  const auto& last = ref.x[5].back();
  REQUIRE(std::abs(last[0] - w) < 1e-9);
  bem::BemOptions o;
  o.rho_kg_m3 = 1000.0;
  o.gravity_m_s2 = 9.81;
  const std::complex<double> shift = std::exp(std::complex<double>(0.0, w * w / 9.81 * 10.0 / 3.0));
  std::vector<double> gap;
  for (int levels : {0, 1, 2}) {
    const auto mesh = meshtool::Refine(meshtool::ReadNemoh(kData + "/nemoh/NonSymmetrical.dat"), levels);
    const auto s = test::SolveSourceMethod(mesh, w, 1000.0, 9.81, {0.0}, core::Vec3::Zero());
    const auto p = bem::BemSolver(mesh, o).Solve(w);
    const double phase_s = core::RadToDeg(std::arg(s.excitation(5, 0) * shift)), phase_p = core::RadToDeg(std::arg(p.excitation(5, 0) * shift));
    INFO(mesh.num_panels() << " panels: X6 phase, source method " << phase_s << ", potential " << phase_p << ", HydroStar " << last[2] << " deg");
    if (levels == 0) CHECK(std::abs(phase_s - last[2]) < 0.5);
    CHECK(std::abs(phase_p - last[2]) > 3.0);
    gap.push_back(std::abs(phase_s - phase_p));
  }
  INFO("source - potential phase gap " << gap[0] << ", " << gap[1] << ", " << gap[2] << " deg");
  CHECK(gap[0] / gap[1] > 1.5);
  CHECK(gap[1] / gap[2] > 1.5);
  CHECK(gap[2] < 1.5);
}

TEST_CASE("NEMOH prism: our source formulation on NEMOH's mesh against HydroStar", "[regression][bem]") {
  // The comparison like for like, as WAMIT's runs are compared on WAMIT's meshes: the
  // scheme HydroStar used (bem::Formulation::kSource) on the mesh it used, at all 41 of its
  // frequencies (0.1 to 2.0 rad/s), full 6x6 A and B and the six forces (real and imaginary parts
  // with its phase reference), each within 3 % of its curve's peak (observed at most 0.5 %).
  const auto ref = ReadHydroStarPrism();
  const auto mesh = meshtool::ReadNemoh(kData + "/nemoh/NonSymmetrical.dat");
  bem::BemOptions o;
  o.rho_kg_m3 = 1000.0;
  o.gravity_m_s2 = 9.81;
  o.formulation = bem::Formulation::kSource;
  const bem::BemSolver solver(mesh, o);
  std::map<std::string, Curve> curves;
  for (std::size_t f = 0; f < ref.a.at(11).size(); ++f) {
    const double w = ref.a.at(11)[f][0];
    const auto r = solver.Solve(w);
    for (const auto& [ij, rows] : ref.a) {
      const int i = ij / 10 - 1, j = ij % 10 - 1;
      curves["A" + std::to_string(ij)].ours.push_back(r.added_mass(i, j));
      curves["A" + std::to_string(ij)].ref.push_back(rows[f][1] * std::cos(core::DegToRad(rows[f][2])));
      const auto& b = ref.b.at(ij)[f];
      curves["B" + std::to_string(ij)].ours.push_back(r.damping(i, j));
      curves["B" + std::to_string(ij)].ref.push_back(b[1] * std::cos(core::DegToRad(b[2])));
    }
    const std::complex<double> shift = std::exp(std::complex<double>(0.0, r.wavenumber_per_m * 10.0 / 3.0));
    for (int c = 0; c < 6; ++c) {
      const auto& row = ref.x[static_cast<std::size_t>(c)][f];
      REQUIRE(std::abs(row[0] - w) < 1e-6);
      const std::complex<double> rv = std::polar(row[1], core::DegToRad(row[2])), ov = r.excitation(c, 0) * shift;
      curves["Re X" + std::to_string(c + 1)].ours.push_back(ov.real());
      curves["Re X" + std::to_string(c + 1)].ref.push_back(rv.real());
      curves["Im X" + std::to_string(c + 1)].ours.push_back(ov.imag());
      curves["Im X" + std::to_string(c + 1)].ref.push_back(rv.imag());
    }
  }
  double worst = 0.0;
  std::string where;
  for (const auto& [name, c] : curves) {
    const double e = WorstOfScale(curves, name);
    INFO(name << " worst " << e << " of its scale");
    CHECK(e < 0.03);
    if (e > worst) {
      worst = e;
      where = name;
    }
  }
  CHECK(curves.size() == 21 + 21 + 12);
  WARN("NEMOH prism, source formulation on NEMOH's 280 panels against HydroStar at 41 frequencies: worst " << worst << " of a curve's peak (" << where << ")");
}

TEST_CASE("HAMS's OC4 DeepCwind semi-submersible on HAMS's mesh: added mass and its limits", "[regression][bem]") {
  // HAMS (constant panels, potential formulation, waterplane lid: our scheme) on its own mesh of
  // the OC4 semi-submersible (tests/data/bem/hams-deepcwind: 2958 panels by its y = 0 symmetry,
  // 276 lid panels, depth 200 m; Buoy.1 in WAMIT's form A / rho, B / (rho omega); rows 0 and -1 are
  // omega = 0 and infinity, the others finite-depth wavenumbers k = 0.5, 1, 1.5 1/m). The mesh has
  // gaps of up to 0.39 m where the pontoons meet the base columns, solved as meshed (accept_gaps).
  // Like for like, the diagonal terms and the surge-pitch and sway-roll couplings of A(0), A(inf)
  // and A(k) within 1 % (observed: limits 0.02-0.4 %, A(k) 0.0-0.8 %), A33(0) within 1.5 % (1.0 %).
  // Not compared: B and X at these wavenumbers, which neither code resolves on this mesh (3 to 8
  // panels of about 1.5 m per wavelength; refining every panel in four moves our A by 2 % and our
  // X by 3-10 %, towards HAMS's X), docs/theory/bem.md.
  const std::string dir = kData + "/bem/hams-deepcwind/";
  const auto hull = meshtool::ReadMesh(dir + "HullMesh.pnl");
  const auto lid = meshtool::ReadMesh(dir + "WaterplaneMesh.pnl");
  std::map<std::tuple<double, int, int>, double> a_ref;
  {
    std::ifstream in(dir + "Buoy.1");
    REQUIRE(in);
    for (std::string line; std::getline(in, line);) {
      std::istringstream row(line);
      double key, a;
      int i, j;
      if (row >> key >> i >> j >> a) a_ref[{key, i, j}] = a;
    }
  }
  REQUIRE(a_ref.size() == 5 * 36);
  const double depth = 200.0, g = 9.80665;
  auto compare = [&](const core::Matrix66& a, double key) {
    for (int i = 1; i <= 6; ++i)
      for (int j = 1; j <= 6; ++j) {
        const double ref = a_ref.at({key, i, j});
        const bool coupling = (i == 1 && j == 5) || (i == 5 && j == 1) || (i == 2 && j == 4) || (i == 4 && j == 2);
        if (i != j && !coupling) continue;
        INFO("row " << key << ": A" << i << j << " ours " << a(i - 1, j - 1) << ", HAMS " << ref);
        // A33 at omega = 0 in finite depth depends on the constant of the zero-frequency Green
        // function (docs/theory/bem.md, frequency limits; the hemisphere's is 1.1 % from WAMIT's).
        CHECK(std::abs(a(i - 1, j - 1) / ref - 1.0) < (key == 0.0 && i == 3 && j == 3 ? 0.015 : 0.01));
      }
  };
  bem::BemOptions lo;
  lo.rho_kg_m3 = 1.0;
  lo.depth_m = depth;
  compare(bem::AddedMassLimit(hull, bem::FrequencyLimit::kZero, lo), 0.0);
  compare(bem::AddedMassLimit(hull, bem::FrequencyLimit::kInfinite, lo), -1.0);
  bem::BemOptions o;
  o.rho_kg_m3 = 1.0;
  o.gravity_m_s2 = g;
  o.depth_m = depth;
  o.accept_gaps = true;
  const bem::BemSolver solver(hull, o, lid);
  CHECK(solver.symmetry().Name() == "y = 0");
  CHECK_THAT(solver.mesh_note(), Catch::Contains("78 free edge(s)"));
  for (double k : {0.5, 1.0, 1.5}) {
    const auto r = solver.Solve(std::sqrt(g * k * std::tanh(k * depth)));
    CHECK(r.wavenumber_per_m == Approx(k).epsilon(1e-9));
    compare(r.added_mass, k);
  }
}
