// Pieces of `breach bem` that are not the pipeline: the request's checks, its options, the memory
// estimate and the progress lines.
#pragma once

#include <chrono>
#include <cstdio>
#include <optional>

#include "breach/bem/sweep.h"
#include "breach/core/progress.h"
#include "breach/database/bem_checkpoint.h"
#include "breach/meshtool/hydrostatics.h"
#include "commands.h"

namespace breach::app {

// InputError for options that do not fit together (formulation and lid, output and picture
// extensions, --time-limit without -o or negative).
void CheckBemRequest(const BemRequest& a);
// --lid as given, or its default: auto, none for the source formulation (which has no lid).
std::string LidMode(const BemRequest& a);
// The sweep's options from the request and the body (its environment, reference point, mass and
// stiffness); the request's depth before the case's. Validated.
// The case's [bem] solver and compression tolerance where the request leaves them unset.
void TakeCaseSolver(BemRequest& request, const std::optional<core::BemSpec>& bem);
bem::SweepSpec SweepSpecOf(const BemRequest& a, const loading::FloatingBody& body);
// Prints the problem's size and memory estimate on stderr; InputError if it exceeds 90 % of the
// memory available.
void CheckMemory(const bem::SweepSpec& spec, std::size_t body_panels, std::size_t lid_panels);

// The lid (--lid auto: built on the waterplane keeping the body's planes; FILE: read, for a mesh
// input only; none) and the planes of symmetry of the body with it, detected once.
struct LidAndSymmetry {
  core::Mesh lid;
  bem::SymmetryPlanes planes;
};
LidAndSymmetry LidOf(const BemRequest& a, const meshtool::WettedSurface& wet, const bem::SweepSpec& spec, bool is_case);
// The linear solver in use (dense or hmatrix, and why) on stderr.
void TellLinearSolver(const bem::Sweep& sweep);
// Notes on stderr: the mesh note and the planes in use; a resumed checkpoint.
void TellSolver(const bem::Sweep& sweep, bool source);
void TellResume(const database::BemCheckpoint& checkpoint);
// The panel method's judgement of the wetted surface on stderr (even with --quiet): panels per
// wavelength at the highest omega, slivers, abrupt size changes, facing surfaces closer than a
// panel (meshtool::CheckMesh's warnings, with the first panel indices).
void TellMeshJudgement(const core::Mesh& wetted, double omega_max_rad_s, double g_m_s2);
// A warning on stderr for each frequency whose result fails its sanity figures (bem/sanity.h),
// even with --quiet: a result that breaks reciprocity or the energy balance is never printed
// silently. Returns how many frequencies failed.
std::size_t TellSanity(const bem::SweepResult& result);
// The pictures' title: the input's name (a case's folder for case.toml).
std::string PlotTitle(const std::string& input);

// Ctrl-C during a sweep with -o: the first stops it after the frequency in progress (kept in the
// checkpoint), the second ends the process at once. Installed by InterruptToStop (restored by its
// destructor); Interrupted() says whether the first has come.
class InterruptToStop {
 public:
  InterruptToStop();
  ~InterruptToStop();
  InterruptToStop(const InterruptToStop&) = delete;
  InterruptToStop& operator=(const InterruptToStop&) = delete;
};
bool Interrupted();

// Progress lines on stderr, and the stop of --time-limit (after the first frequency past it).
class BemProgress : public bem::SweepObserver {
 public:
  BemProgress(bool quiet, std::optional<double> limit_s, std::size_t panels)
      : quiet_(quiet), limit_s_(limit_s), panels_(panels) {}
  void OnLimitsStarted() override {
    if (!quiet_)
      std::fprintf(stderr, "bem: added mass at zero and infinite frequency (two real systems of %zu unknowns)...\n",
                   panels_);
  }
  void OnLimits(const bem::FrequencyLimits&, bool stored, double s) override {
    if (!quiet_ && !stored) std::fprintf(stderr, "bem: added mass at zero and infinite frequency in %.1f s\n", s);
  }
  void OnFrequency(const bem::FrequencyRecord&, bool stored, std::size_t solved, std::size_t to_solve) override {
    if (!line_) line_.emplace("bem: frequency", to_solve, quiet_);
    if (!stored) line_->Update(solved);
  }
  bool StopRequested() const override {
    return Interrupted() ||
           (limit_s_ && std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() >= *limit_s_);
  }
  void OnFinished(const bem::SweepResult&) override {
    if (line_) line_->Finish();
  }

 private:
  bool quiet_;
  std::optional<double> limit_s_;
  std::size_t panels_;
  std::optional<core::Progress> line_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace breach::app
