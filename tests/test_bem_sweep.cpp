// The frequency sweep and its observers: the sweep reports what the solver computes, a store's
// records replace solves, a stop request ends it, the checkpoint resumes it bit for bit.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <vector>

#include "breach/bem/limits.h"
#include "breach/bem/sweep.h"
#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/database/bem_checkpoint.h"
#include "breach/dynamics/rigid_body.h"
#include "breach/meshtool/generate.h"

using namespace breach;

namespace {

bem::SweepSpec Spec() {
  bem::SweepSpec spec;
  spec.options.headings_rad = {0.0, 0.6};
  spec.omega_rad_s = {1.0, 1.5, 2.0};
  spec.field_points_m = {{-4.0, 0.5, 0.0}};
  // A floating hemisphere R = 1 (rho = 1025): mass = displaced mass, radii of gyration 0.5 m.
  const double m = 1025.0 * 2.0 / 3.0 * core::kPi;
  spec.mass = dynamics::RigidBodyMass(m, core::Vec3(0, 0, -0.2), core::Vec3(0.5, 0.5, 0.5));
  core::Matrix66 c = core::Matrix66::Zero();
  c(2, 2) = 1025.0 * 9.80665 * core::kPi;
  c(3, 3) = c(4, 4) = 1e3;
  spec.stiffness = c;
  return spec;
}

// Counts what it is told; optionally stops after the first solved frequency.
struct Recorder : bem::SweepObserver {
  bool stop = false;
  std::size_t limits = 0, stored = 0, solved = 0, finished = 0;
  void OnLimits(const bem::FrequencyLimits&, bool s, double) override { limits += s ? 0 : 1; }
  void OnFrequency(const bem::FrequencyRecord&, bool s, std::size_t, std::size_t) override {
    (s ? stored : solved) += 1;
  }
  bool StopRequested() const override { return stop; }
  void OnFinished(const bem::SweepResult&) override { ++finished; }
};

bool Same(const bem::FrequencyRecord& a, const bem::FrequencyRecord& b) {
  return a.result.added_mass == b.result.added_mass && a.result.damping == b.result.damping &&
         a.result.excitation == b.result.excitation && a.result.haskind == b.result.haskind && *a.rao == *b.rao &&
         a.field->p_free == b.field->p_free && a.field->eta_fixed == b.field->eta_fixed;
}

}  // namespace

TEST_CASE("Sweep: each frequency is the solver's, the RAO the equation of motion's, the limits AddedMassLimit's",
          "[unit][bem]") {
  const auto hull = meshtool::GenerateHemisphere(1.0, 6, 24, false);
  const bem::Sweep sweep(hull, core::Mesh{}, Spec());
  CHECK(sweep.symmetry().Name() == "x = 0, y = 0");
  Recorder rec;
  bem::SweepObserver* obs[] = {&rec};
  const bem::SweepResult r = sweep.Run(obs);
  REQUIRE(r.complete);
  REQUIRE(r.frequencies.size() == 3);
  CHECK(rec.limits == 1);
  CHECK(rec.solved == 3);
  CHECK(rec.finished == 1);
  const core::Matrix66 a_inf = bem::AddedMassLimit(hull, bem::FrequencyLimit::kInfinite, sweep.spec().options);
  CHECK((r.limits.infinite - a_inf).cwiseAbs().maxCoeff() < 1e-12 * a_inf.cwiseAbs().maxCoeff());
  for (const auto& f : r.frequencies) {
    const bem::FrequencyResult direct = sweep.solver().Solve(f.result.omega_rad_s);
    // Equal to round-off (the threaded assembly sums in no fixed order; two solves differ there).
    CHECK((f.result.added_mass - direct.added_mass).cwiseAbs().maxCoeff() <
          1e-12 * direct.added_mass.cwiseAbs().maxCoeff());
    CHECK((f.result.excitation - direct.excitation).cwiseAbs().maxCoeff() <
          1e-12 * direct.excitation.cwiseAbs().maxCoeff());
    // The RAO solves the equation of motion: its residual is round-off.
    const std::complex<double> i(0.0, 1.0);
    const double w = f.result.omega_rad_s;
    const Eigen::Matrix<std::complex<double>, 6, 6> h =
        (-w * w * (*sweep.spec().mass + direct.added_mass) + *sweep.spec().stiffness).cast<std::complex<double>>() +
        i * w * direct.damping.cast<std::complex<double>>();
    const auto residual = (h * *f.rao - direct.excitation).cwiseAbs().maxCoeff();
    CHECK(residual < 1e-9 * direct.excitation.cwiseAbs().maxCoeff());
    // Far upstream the fixed body's elevation is close to the incident wave's (1 m per m).
    CHECK(std::abs(std::abs(f.field->eta_fixed(0, 0)) - 1.0) < 0.1);
  }
}

TEST_CASE("Sweep: a stop request ends it; the checkpoint resumes it bit for bit and removes itself", "[unit][bem]") {
  const auto hull = meshtool::GenerateHemisphere(1.0, 6, 24, false);
  const bem::Sweep sweep(hull, core::Mesh{}, Spec());
  const std::string path = (std::filesystem::temp_directory_path() / "breach-sweep-test.checkpoint").string();
  std::filesystem::remove(path);
  const auto key = database::SweepKey(sweep, "breach test");
  bem::SweepResult first;
  {
    database::BemCheckpoint ck(path, key, false);
    Recorder rec;
    rec.stop = true;
    bem::SweepObserver* obs[] = {&rec, &ck};
    first = sweep.Run(obs);
    CHECK_FALSE(first.complete);
    CHECK(first.frequencies.size() == 1);
    CHECK(rec.finished == 0);
    CHECK(std::filesystem::exists(path));
  }
  database::BemCheckpoint ck(path, key, false);
  CHECK(ck.loaded_frequencies() == 1);
  CHECK(ck.has_limits());
  Recorder rec;
  bem::SweepObserver* obs[] = {&rec, &ck};
  const bem::SweepResult second = sweep.Run(obs);
  REQUIRE(second.complete);
  CHECK(rec.limits == 0);  // taken from the checkpoint
  CHECK(rec.stored == 1);
  CHECK(rec.solved == 2);
  CHECK(second.from_store == std::vector<bool>{true, false, false});
  CHECK(Same(second.frequencies[0], first.frequencies[0]));
  CHECK(second.limits.zero == first.limits.zero);
  CHECK_FALSE(std::filesystem::exists(path));
  // Another run's checkpoint is refused, naming what differs.
  {
    database::BemCheckpoint keep(path, key, false);
    Recorder stopper;
    stopper.stop = true;
    bem::SweepObserver* o2[] = {&stopper, &keep};
    sweep.Run(o2);
  }
  auto other = key;
  other["rho_kg_m3"] = 1000.0;
  CHECK_THROWS_WITH(database::BemCheckpoint(path, other, false), Catch::Contains("rho_kg_m3"));
  std::filesystem::remove(path);
}

TEST_CASE("Options validate themselves and name the field and the bound", "[unit][bem][bad-input]") {
  bem::SweepSpec spec = Spec();
  spec.omega_rad_s = {1.0, -2.0};
  CHECK_THROWS_WITH(spec.Validate(), Catch::Contains("omega_rad_s must be positive"));
  spec = Spec();
  spec.stiffness.reset();
  CHECK_THROWS_WITH(spec.Validate(), Catch::Contains("mass and stiffness come together"));
  bem::BemOptions o;
  o.rho_kg_m3 = 0.0;
  CHECK_THROWS_WITH(o.Validate(), Catch::Contains("rho_kg_m3 must be positive and finite"));
  o = {};
  o.gravity_m_s2 = -9.8;
  CHECK_THROWS_WITH(o.Validate(), Catch::Contains("gravity_m_s2 must be positive"));
  o = {};
  o.headings_rad = {0.0, std::nan("")};
  CHECK_THROWS_WITH(o.Validate(), Catch::Contains("headings_rad must be finite"));
  o = {};
  o.far_ratio = 0.5;
  CHECK_THROWS_WITH(o.Validate(), Catch::Contains("far_ratio must be at least 1"));
  // A plane of symmetry the mesh does not have is refused by the solver and the limits.
  core::Mesh shifted = meshtool::GenerateHemisphere(1.0, 4, 16, false);
  for (auto& v : shifted.vertices) v.x() += 2.0;
  const bem::SymmetryPlanes both{true, true};
  CHECK_THROWS_WITH(bem::BemSolver(shifted, bem::BemOptions{}, core::Mesh{}, both),
                    Catch::Contains("not mirrored in the plane x = 0"));
  CHECK_THROWS_WITH(bem::AddedMassLimit(shifted, bem::FrequencyLimit::kZero, bem::BemOptions{}, both),
                    Catch::Contains("not mirrored in the plane x = 0"));
  CHECK(bem::DetectSymmetry(shifted, core::Mesh{}, bem::BemOptions{}).Name() == "y = 0");
}
