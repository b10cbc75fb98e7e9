// The compressed (H-matrix) solver against the dense one on the same meshes, the error falling
// with the tolerance, the WAMIT and exact-solution cases solved with it, bad input (issue 20).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "breach/bem/solver.h"
#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/loading/condition.h"
#include "breach/loading/damage.h"
#include "breach/meshtool/generate.h"
#include "breach/meshtool/io.h"
#include "test_util.h"
#include "wamit_out.h"

using namespace breach;
using test::TopPanels;

namespace {

const std::string kData = BREACH_TEST_DATA_DIR;
constexpr double kG = 9.80665;

struct Errors {
  double a = 0.0, b = 0.0, x = 0.0;
  double max() const { return std::max({a, b, x}); }
};

// The largest difference of `h` from `d` over the frequencies, relative to each coefficient's peak
// over them: A_ij and B_ij against sqrt(peak |A_ii| peak |A_jj|), X_i against the peak |X_i| over
// frequencies and headings. DOFs whose peak is below 1e-6 of the largest (rotations divided by
// L^2) carry nothing but noise (a hemisphere's rotations about its centre) and are left out.
Errors Compare(const std::vector<bem::FrequencyResult>& h, const std::vector<bem::FrequencyResult>& d, double length) {
  Errors e;
  auto matrix = [&](auto get) {
    std::array<double, 6> peak{};
    for (const auto& r : d)
      for (int i = 0; i < 6; ++i) peak[static_cast<std::size_t>(i)] = std::max(peak[static_cast<std::size_t>(i)], std::abs(get(r)(i, i)));
    double big = 0.0;
    auto scaled = [&](int i) { return peak[static_cast<std::size_t>(i)] / (i < 3 ? 1.0 : length * length); };
    for (int i = 0; i < 6; ++i) big = std::max(big, scaled(i));
    double err = 0.0;
    for (std::size_t f = 0; f < d.size(); ++f)
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
          if (scaled(i) < 1e-6 * big || scaled(j) < 1e-6 * big) continue;
          const double s = std::sqrt(peak[static_cast<std::size_t>(i)] * peak[static_cast<std::size_t>(j)]);
          err = std::max(err, std::abs(get(h[f])(i, j) - get(d[f])(i, j)) / s);
        }
    return err;
  };
  e.a = matrix([](const bem::FrequencyResult& r) -> const core::Matrix66& { return r.added_mass; });
  e.b = matrix([](const bem::FrequencyResult& r) -> const core::Matrix66& { return r.damping; });
  std::array<double, 6> peak{};
  for (const auto& r : d)
    for (int i = 0; i < 6; ++i) peak[static_cast<std::size_t>(i)] = std::max(peak[static_cast<std::size_t>(i)], r.excitation.row(i).cwiseAbs().maxCoeff());
  double big = 0.0;
  for (int i = 0; i < 6; ++i) big = std::max(big, peak[static_cast<std::size_t>(i)] / (i < 3 ? 1.0 : length));
  for (std::size_t f = 0; f < d.size(); ++f)
    for (int i = 0; i < 6; ++i) {
      if (peak[static_cast<std::size_t>(i)] / (i < 3 ? 1.0 : length) < 1e-6 * big) continue;
      e.x = std::max(e.x, (h[f].excitation.row(i) - d[f].excitation.row(i)).cwiseAbs().maxCoeff() / peak[static_cast<std::size_t>(i)]);
    }
  return e;
}

std::vector<bem::FrequencyResult> Sweep(const bem::BemSolver& s, const std::vector<double>& omegas) {
  std::vector<bem::FrequencyResult> out;
  for (double w : omegas) out.push_back(s.Solve(w));
  return out;
}

double Rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

}  // namespace

TEST_CASE("H-matrix solver against the dense one: hemisphere with its lid, whole or by symmetry, deep and finite depth", "[verification][bem]") {
  // 2304 body + 288 lid panels, three frequencies (K R = 0.5, 1.5, 4), two headings. At the
  // default tolerance (1e-6) A, B and X within 10 times it of each coefficient's peak (observed
  // 1e-8 to 1e-7). The whole body (2592 unknowns in one system) and its two planes of symmetry
  // (four systems of 648) go through the same compressed solve.
  const double radius = 5.0;
  const auto closed = meshtool::GenerateHemisphere(radius, 24, 96, true, 12);
  const auto hull = TopPanels(closed, false), lid = TopPanels(closed, true);
  for (double depth : {std::numeric_limits<double>::infinity(), 12.0}) {
    for (bool symmetry : {false, true}) {
      bem::BemOptions o;
      o.depth_m = depth;
      o.use_symmetry = symmetry;
      o.headings_rad = {0.0, 0.25 * core::kPi};
      o.reference_point_m = {1.0, 0.5, -1.0};  // off the centre: every DOF carries something
      o.solver = bem::LinearSolver::kDense;
      const bem::BemSolver dense(hull, o, lid);
      o.solver = bem::LinearSolver::kHMatrix;
      const bem::BemSolver compressed(hull, o, lid);
      REQUIRE(compressed.compressed());
      REQUIRE_FALSE(dense.compressed());
      const std::vector<double> omegas = std::isfinite(depth) ? std::vector<double>{0.7, 1.4} : std::vector<double>{0.99, 1.72, 2.8};
      const auto rd = Sweep(dense, omegas), rh = Sweep(compressed, omegas);
      const Errors e = Compare(rh, rd, radius);
      INFO("depth " << depth << ", symmetry " << symmetry << ": A " << e.a << ", B " << e.b << ", X " << e.x);
      CHECK(e.max() < 10.0 * o.compression_tolerance);
      for (const auto& r : rh) {
        CHECK(r.solver == "hmatrix");
        CHECK(r.compression_tolerance == o.compression_tolerance);
        CHECK(r.max_rank > 0);
        CHECK(r.operator_bytes > 0.0);
        CHECK(r.residual < 1e-4);
      }
      CHECK(rd.front().solver == "dense");
    }
  }
}

TEST_CASE("H-matrix solver: the error falls as the tolerance is tightened", "[verification][bem]") {
  // The floating hemisphere, 4096 panels, no lid, whole: at 1e-2, 1e-4, 1e-6 and 1e-8 the
  // difference to the dense solve falls (each at least 5 times smaller than the last) and stays
  // within 10 times the tolerance; the compressed operator grows as the tolerance tightens.
  const double radius = 5.0;
  const auto hull = meshtool::GenerateHemisphere(radius, 32, 128, false);
  bem::BemOptions o;
  o.use_symmetry = false;
  o.reference_point_m = {1.0, 0.5, -1.0};
  o.solver = bem::LinearSolver::kDense;
  const std::vector<double> omegas{1.5};
  const auto rd = Sweep(bem::BemSolver(hull, o), omegas);
  double last = std::numeric_limits<double>::infinity(), last_bytes = 0.0;
  for (double tol : {1e-2, 1e-4, 1e-6, 1e-8}) {
    o.solver = bem::LinearSolver::kHMatrix;
    o.compression_tolerance = tol;
    const auto rh = Sweep(bem::BemSolver(hull, o), omegas);
    const Errors e = Compare(rh, rd, radius);
    INFO("tolerance " << tol << ": A " << e.a << ", B " << e.b << ", X " << e.x << "; rank " << rh[0].max_rank << ", "
                      << rh[0].operator_bytes / 1048576.0 << " MiB");
    CHECK(e.max() < 10.0 * tol);
    CHECK(e.max() < last / 5.0);
    CHECK(rh[0].operator_bytes > last_bytes);
    last = e.max();
    last_bytes = rh[0].operator_bytes;
  }
}

TEST_CASE("H-matrix solver: WAMIT test01 and test02 and Hulme's hemisphere pass with it", "[regression][bem]") {
  // The same assertions as tests/test_bem_solver.cpp's dense runs, with --solver hmatrix.
  bem::BemOptions o;
  o.rho_kg_m3 = 1.0;
  o.solver = bem::LinearSolver::kHMatrix;
  {
    const auto ref = test::ReadWamitOut(kData + "/bem/wamit-test01.out");
    const bem::BemSolver solver(meshtool::ReadGdf(kData + "/wamit-test01/test01.gdf"), o);
    for (const auto& w : ref) {
      if (w.period_s < 2.0) continue;  // K = 4 is this body's irregular frequency (test02 has the lid)
      const double omega = 2.0 * core::kPi / w.period_s;
      const auto r = solver.Solve(omega);
      INFO("test01 T = " << w.period_s);
      REQUIRE(r.solver == "hmatrix");
      for (auto [i, j] : {std::pair{0, 0}, {2, 2}, {3, 3}, {4, 4}, {0, 4}, {1, 3}}) CHECK(Rel(r.added_mass(i, j), w.a[i][j]) < 0.01);
      for (auto [i, j] : {std::pair{0, 0}, {2, 2}, {4, 4}, {0, 4}}) CHECK(Rel(r.damping(i, j) / omega, w.b[i][j]) < 0.01);
      for (int i : {0, 2, 4}) CHECK(Rel(std::abs(r.haskind(i, 0)) / kG, w.haskind_mod[static_cast<std::size_t>(i)]) < 0.01);
    }
  }
  {
    const auto ref = test::ReadWamitOut(kData + "/bem/wamit-test02.out");
    const auto lid = TopPanels(meshtool::GenerateCylinder(1.0, -0.5, 0.0, 64, 2, 8), true);
    const bem::BemSolver solver(meshtool::ReadGdf(kData + "/bem/wamit-test02.gdf"), o, lid);
    const auto& w = ref.front();  // K = 2.88: heave's first irregular frequency, removed by the lid
    const double omega = 2.0 * core::kPi / w.period_s;
    const auto r = solver.Solve(omega);
    INFO("test02 T = " << w.period_s);
    CHECK(Rel(r.added_mass(2, 2), w.a[2][2]) < 0.01);
  }
  {
    // Hulme (1982), the 2304-panel hemisphere with its lid: A33 within 0.5 %, B33 within 2 % to
    // K R = 2.5, as the dense run.
    const auto hulme = test::ReadRows3(kData + "/bem/hulme-1982-hemisphere-heave.dat");
    const double radius = 5.0, volume = 2.0 / 3.0 * core::kPi * radius * radius * radius;
    const auto closed = meshtool::GenerateHemisphere(radius, 24, 96, true, 12);
    const bem::BemSolver solver(TopPanels(closed, false), o, TopPanels(closed, true));
    for (const auto& row : hulme) {
      const double kr = row[0];
      if (kr != 0.2 && kr != 1.0 && kr != 2.5 && kr != 5.0) continue;
      const double omega = std::sqrt(kr / radius * kG);
      const auto r = solver.Solve(omega);
      INFO("Hulme K R = " << kr);
      CHECK(Rel(r.added_mass(2, 2) / volume, row[1]) < 0.005);
      if (kr <= 2.5) CHECK(Rel(r.damping(2, 2) / (omega * volume), row[2]) < 0.02);
    }
  }
}

TEST_CASE("H-matrix solver: bad input", "[unit][bem]") {
  const auto hull = meshtool::GenerateHemisphere(5.0, 8, 32, false);
  bem::BemOptions o;
  for (double tol : {0.0, -1e-6, 0.02, std::numeric_limits<double>::quiet_NaN()}) {
    o.compression_tolerance = tol;
    INFO("tolerance " << tol);
    CHECK_THROWS_WITH(bem::BemSolver(hull, o), Catch::Contains("compression_tolerance") && Catch::Contains("(0, 1e-2]"));
  }
  o.compression_tolerance = bem::kDefaultCompressionTolerance;
  o.solver = bem::LinearSolver::kHMatrix;
  o.formulation = bem::Formulation::kSource;
  CHECK_THROWS_WITH(bem::BemSolver(hull, o), Catch::Contains("potential formulation only"));
  // Too large for the memory even compressed: refused before anything is built, with the estimate.
  o.formulation = bem::Formulation::kPotential;
  const double gib = 1024.0 * 1024.0 * 1024.0;
  CHECK_THROWS_WITH(bem::CheckMemoryFits(4'000'000, o, 24.0 * gib),
                    Catch::Contains("4000000 unknowns") && Catch::Contains("GiB with the H-matrix solver (even compressed)") &&
                        Catch::Contains("24 GiB are available"));
  CHECK_NOTHROW(bem::CheckMemoryFits(40'000, o, 24.0 * gib));
  o.solver = bem::LinearSolver::kDense;
  CHECK_THROWS_WITH(bem::CheckMemoryFits(40'000, o, 24.0 * gib), Catch::Contains("dense solver") && Catch::Contains("--solver hmatrix"));
  // auto takes the H-matrix for large systems and the dense LU for small ones.
  o.solver = bem::LinearSolver::kAuto;
  CHECK_NOTHROW(bem::CheckMemoryFits(40'000, o, 24.0 * gib));
  CHECK(bem::EstimateMemoryBytes(40'000, 1, bem::Formulation::kPotential, bem::LinearSolver::kAuto) <
        bem::EstimateMemoryBytes(40'000, 1, bem::Formulation::kPotential, bem::LinearSolver::kDense) / 4);
  CHECK_FALSE(bem::BemSolver(hull, o).compressed());
}

TEST_CASE("H-matrix solver against the dense one: HAMS's OC4 semi-submersible and the bundled damaged ro-ro", "[slow][bem]") {
  // Peer and production meshes: the OC4 DeepCwind semi-submersible on HAMS's mesh (200 m depth,
  // its lid, whole: 3234 unknowns, gaps accepted as in test_bem_nemoh.cpp) and the bundled ro-ro's
  // damaged hull with its plating as thin walls and the intact part's lid (breach run's mesh).
  // At the default tolerance (1e-6): OC4 within 10 times it of each coefficient's peak over the
  // frequencies (observed A 4e-7, B 1.8e-6, X 7e-7); the ro-ro within 1e-4, the figure
  // (observed A 8.5e-6, B 3.4e-6, X 5.1e-6: within 10 times the tolerance too, but set by its
  // compartment's resonance at 0.4 rad/s, where A22 and A44 dip to 1/25 of their neighbours' and
  // the system is near-singular, so asserted with margin; at 1e-5 the ro-ro gives 1.4e-4).
  const double tol = bem::kDefaultCompressionTolerance;
  {
    const std::string dir = kData + "/bem/hams-deepcwind/";
    const auto hull = meshtool::ReadMesh(dir + "HullMesh.pnl");
    const auto lid = meshtool::ReadMesh(dir + "WaterplaneMesh.pnl");
    bem::BemOptions o;
    o.depth_m = 200.0;
    o.accept_gaps = true;
    o.use_symmetry = false;
    o.headings_rad = {0.0, 0.5 * core::kPi};
    o.compression_tolerance = tol;
    o.solver = bem::LinearSolver::kDense;
    const bem::BemSolver dense(hull, o, lid);
    o.solver = bem::LinearSolver::kHMatrix;
    const bem::BemSolver compressed(hull, o, lid);
    const std::vector<double> omegas{0.4, 0.9};
    const Errors e = Compare(Sweep(compressed, omegas), Sweep(dense, omegas), 30.0);
    INFO("OC4: A " << e.a << ", B " << e.b << ", X " << e.x);
    CHECK(e.max() < 10.0 * tol);
  }
  {
    const loading::LoadingCondition st = loading::LoadCondition(std::string(BREACH_SOURCE_DIR) + "/data/cases/roro-demo/case.toml");
    REQUIRE(st.case_file);
    REQUIRE(st.case_file->bem);
    const core::BemSpec& spec = *st.case_file->bem;  // the panel sizes breach run remeshes to
    const loading::DamagedBody body =
        loading::DamagedBodyOf(st, loading::AnalyseDamage(st), spec.damaged_panel_size_m, 40'000, nullptr, spec.damaged_fine_panel_size_m);
    bem::BemOptions o;
    o.headings_rad = {0.5 * core::kPi};
    o.reference_point_m = body.body.reference_point_m;
    o.compression_tolerance = tol;
    o.solver = bem::LinearSolver::kDense;
    const bem::BemSolver dense(body.body.wet.mesh, o, body.lid, bem::SymmetryPlanes{}, body.plating);
    o.solver = bem::LinearSolver::kHMatrix;
    const bem::BemSolver compressed(body.body.wet.mesh, o, body.lid, bem::SymmetryPlanes{}, body.plating);
    const std::vector<double> omegas{0.3, 0.4, 0.8};  // below, at and above the compartment's piston resonance
    const auto rd = Sweep(dense, omegas);
    const auto rh = Sweep(compressed, omegas);
    const Errors e = Compare(rh, rd, 20.0);
    INFO("damaged ro-ro (" << compressed.num_panels() << " body and thin panels, " << compressed.num_lid_panels() << " lid): A " << e.a << ", B " << e.b
                           << ", X " << e.x << "; dense " << rd[1].assembly_s + rd[1].factor_s + rd[1].solve_s << " s, H-matrix "
                           << rh[1].assembly_s + rh[1].factor_s + rh[1].solve_s << " s");
    CHECK(e.max() < 1e-4);
  }
}
