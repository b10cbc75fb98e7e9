#include "bem_support.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>

#include <unistd.h>

#include "breach/core/atomic_file.h"
#include "breach/core/error.h"
#include "breach/core/large_matrix.h"
#include "breach/core/units.h"
#include "breach/hrm/auto_lid.h"
#include "breach/meshtool/check.h"
#include "breach/meshtool/io.h"

namespace breach::app {

std::string LidMode(const BemRequest& a) {
  return a.lid.empty() ? (a.formulation == "source" ? "none" : "auto") : a.lid;  // the source formulation has no lid
}

void CheckBemRequest(const BemRequest& a) {
  using core::InputError;
  // Told in the option's name before the case is loaded (SweepSpec::Validate checks it again).
  for (double w : a.omega_rad_s)
    if (!(w > 0))
      throw InputError("--omega: frequencies must be positive (rad/s), found " + std::to_string(w) +
                       "; the zero- and infinite-frequency added mass are always reported");
  const bool source = a.formulation == "source";
  if (!source && a.formulation != "potential")
    throw InputError("--formulation: expected 'potential' or 'source', found '" + a.formulation + "'");
  if (!a.solver.empty() && a.solver != "auto" && a.solver != "dense" && a.solver != "hmatrix")
    throw InputError("--solver: expected auto, dense or hmatrix, found '" + a.solver + "'");
  if (source && a.solver == "hmatrix")
    throw InputError("--solver hmatrix: the H-matrix solver works with the potential formulation only (the source formulation is dense)");
  if (a.compression_tolerance && !(*a.compression_tolerance > 0.0 && *a.compression_tolerance <= 1e-2))
    throw InputError("--compression-tolerance: expected a relative tolerance in (0, 1e-2], found " + std::to_string(*a.compression_tolerance));
  const std::string lid_mode = LidMode(a);
  const bool lid_file = lid_mode != "auto" && lid_mode != "none";
  if (lid_file && !std::filesystem::exists(lid_mode))
    throw InputError("--lid: expected auto, none or a mesh file of lid panels, found '" + lid_mode +
                     "' (no such file)");
  if (source && lid_mode == "auto")
    throw InputError(
        "--lid auto: the source formulation has no irregular-frequency removal; use --lid none or the potential "
        "formulation");
  const std::string out_ext = core::FileExtension(a.output);
  if (!a.output.empty() && out_ext != "json" && out_ext != "h5")
    throw InputError("-o: the result file must end in .json or .h5, found '" + a.output + "'", {a.output, 0, 0, -1});
  if (!a.plot.empty() && core::FileExtension(a.plot) != "png")
    throw InputError("--plot: the picture must end in .png, found '" + a.plot + "'", {a.plot, 0, 0, -1});
  // Output locations are checked before any work: a sweep must not end in a folder that is not there.
  CheckOutputFile("-o", a.output);
  CheckOutputFile("--plot", a.plot);
  CheckOutputFile("--write-mesh", a.write_mesh);
  const bool is_case = core::FileExtension(a.input) == "toml";
  if (is_case && (a.rho_kg_m3 || a.g_m_s2))
    throw InputError("--rho, --g: a case gives its water in [environment] (rho_kg_m3, g_m_s2); these options are for a mesh input");
  if (a.rho_kg_m3 && !(*a.rho_kg_m3 > 0.0 && std::isfinite(*a.rho_kg_m3)))
    throw InputError("--rho: expected a positive density in kg/m^3, found " + std::to_string(*a.rho_kg_m3));
  if (a.g_m_s2 && !(*a.g_m_s2 > 0.0 && std::isfinite(*a.g_m_s2)))
    throw InputError("--g: expected a positive acceleration in m/s^2, found " + std::to_string(*a.g_m_s2));
  if (a.time_limit_s && a.output.empty())
    throw InputError(
        "--time-limit: needs -o (the finished frequencies are kept in the checkpoint next to the result file)");
  if (a.time_limit_s && !(*a.time_limit_s >= 0.0))
    throw InputError("--time-limit: expected seconds >= 0, found " + std::to_string(*a.time_limit_s));
}

void TakeCaseSolver(BemRequest& a, const std::optional<core::BemSpec>& bem) {
  if (!bem) return;
  if (a.solver.empty()) a.solver = bem->solver;
  if (!a.compression_tolerance) a.compression_tolerance = bem->compression_tolerance;
}

bem::SweepSpec SweepSpecOf(const BemRequest& a, const loading::FloatingBody& body) {
  bem::SweepSpec spec;
  spec.omega_rad_s = a.omega_rad_s;
  spec.field_points_m = a.field_points_m;
  spec.options.headings_rad.clear();
  for (double d : a.headings_deg) spec.options.headings_rad.push_back(core::DegToRad(d));
  spec.options.use_symmetry = !a.no_symmetry;
  spec.options.accept_gaps = a.accept_gaps;
  spec.options.formulation = a.formulation == "source" ? bem::Formulation::kSource : bem::Formulation::kPotential;
  spec.options.solver = a.solver == "dense" ? bem::LinearSolver::kDense : a.solver == "hmatrix" ? bem::LinearSolver::kHMatrix : bem::LinearSolver::kAuto;
  if (spec.options.formulation == bem::Formulation::kSource && a.solver.empty()) spec.options.solver = bem::LinearSolver::kDense;
  spec.options.compression_tolerance = a.compression_tolerance.value_or(bem::kDefaultCompressionTolerance);
  spec.options.rho_kg_m3 = a.rho_kg_m3.value_or(body.rho_kg_m3);
  spec.options.gravity_m_s2 = a.g_m_s2.value_or(body.g_m_s2);
  spec.frequency_limits = !a.no_limits;
  spec.options.reference_point_m = body.reference_point_m;
  if (a.depth_m)
    spec.options.depth_m = *a.depth_m;
  else if (body.depth_m)
    spec.options.depth_m = *body.depth_m;
  spec.mass = body.mass;
  spec.stiffness = body.stiffness;
  spec.Validate();
  return spec;
}

void CheckMemory(const bem::SweepSpec& spec, std::size_t body_panels, std::size_t lid_panels) {
  const std::size_t n = body_panels + lid_panels, nh = spec.options.headings_rad.size(), nw = spec.omega_rad_s.size();
  const double gib = 1024.0 * 1024.0 * 1024.0,
               need_gb = static_cast<double>(bem::EstimateMemoryBytes(n, nh, spec.options.formulation, spec.options.solver,
                                                                      spec.options.compression_tolerance)) / gib,
               avail_gb = static_cast<double>(core::AvailableMemoryBytes()) / gib;
  std::fprintf(stderr,
               "bem: %zu body panels + %zu lid panels, %zu frequenc%s, %zu heading%s; memory estimate %.2f GiB "
               "(available %.1f GiB)\n",
               body_panels, lid_panels, nw, nw == 1 ? "y" : "ies", nh, nh == 1 ? "" : "s", need_gb, avail_gb);
  bem::CheckMemoryFits(n, spec.options, avail_gb * gib);
}

namespace {

// Even-odd: is (x, y) inside the waterline segments (z = 0)?
bool InsideWaterline(const std::vector<std::array<core::Vec3, 2>>& segments, double x, double y) {
  bool inside = false;
  for (const auto& s : segments) {
    const core::Vec3 &a = s[0], &b = s[1];
    if ((a.y() > y) == (b.y() > y)) continue;
    const double xc = a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
    if (xc > x) inside = !inside;
  }
  return inside;
}

// Distinct hull panels, the first eight named.
std::string PanelList(std::vector<std::size_t> panels) {
  std::sort(panels.begin(), panels.end());
  panels.erase(std::unique(panels.begin(), panels.end()), panels.end());
  std::string out;
  for (std::size_t i = 0; i < panels.size() && i < 8; ++i) out += (i ? ", " : "") + std::to_string(panels[i]);
  if (panels.size() > 8) out += " and " + std::to_string(panels.size() - 8) + " more";
  return out;
}

}  // namespace

LidAndSymmetry LidOf(const BemRequest& a, const meshtool::WettedSurface& wet, const bem::SweepSpec& spec,
                     bool is_case) {
  const std::string lid_mode = LidMode(a);
  const bool lid_file = lid_mode != "auto" && lid_mode != "none";
  if (lid_file && is_case)
    throw core::InputError(
        "--lid " + lid_mode +
        ": a supplied lid is for a mesh input; a case's hull is moved to its equilibrium, where --lid "
        "auto builds the lid");
  // The input's own panels in the waterplane z = 0: inside the waterline they are a lid (or a deck
  // at the waterline); outside it (a cap over a moonpool) they would lie on the free surface.
  std::vector<std::size_t> outside;  // hull panels
  core::Mesh own_lid;
  own_lid.vertices = wet.in_waterplane.vertices;
  for (std::size_t i = 0; i < wet.in_waterplane.num_panels(); ++i) {
    const auto g = wet.in_waterplane.Geometry(i);
    if (InsideWaterline(wet.waterline, g.centroid.x(), g.centroid.y()))
      own_lid.panels.push_back(wet.in_waterplane.panels[i]);
    else
      outside.push_back(wet.in_waterplane_panels[i]);
  }
  LidAndSymmetry out;
  if (!outside.empty())
    throw core::InputError("bem: panels " + PanelList(outside) + " of '" + a.input +
                           "' lie in the free surface z = 0 outside the hull's waterline: a body panel cannot lie on the "
                           "free surface. To model a rigid cap (over a moonpool, say) put it below z = 0; to leave the "
                           "free surface open, remove it");
  if (!own_lid.panels.empty()) {
    const double own_area = core::Integrate(own_lid).area;
    if (lid_file || lid_mode == "none") {
      if (lid_file)
        throw core::InputError("bem: '" + a.input + "' has its own panels in the waterplane (hull panels " + PanelList(wet.in_waterplane_panels) +
                               ", " + std::to_string(own_area) + " m^2): with --lid " + lid_mode +
                               " the lid would be given twice; remove one of them");
      std::fprintf(stderr, "bem: note: the hull panels %s lie in the waterplane inside the waterline (a lid or a deck at the waterline, %.4g m^2): not solved (--lid none)\n",
                   PanelList(wet.in_waterplane_panels).c_str(), own_area);
    } else {
      // --lid auto: the input's own lid, when it covers the waterplane.
      const core::Mesh auto_lid = hrm::AutoLid(wet, false, false);
      const double area = core::Integrate(auto_lid).area;
      if (std::abs(own_area - area) > 0.01 * area)
        throw core::InputError("bem: the panels of '" + a.input + "' in the waterplane (hull panels " + PanelList(wet.in_waterplane_panels) +
                               ") cover " + std::to_string(own_area) + " m^2 of the waterplane's " + std::to_string(area) +
                               " m^2 inside the waterline: a lid must cover it all; complete them, remove them (--lid auto builds one), or give --lid none");
      out.lid = std::move(own_lid);
      core::MergeVertices(out.lid, 0.0);
      std::fprintf(stderr, "bem: the input's %zu panels in the waterplane (%.4g m^2, the whole waterplane inside the waterline) are the irregular-frequency lid\n",
                   out.lid.num_panels(), own_area);
      out.planes = bem::DetectSymmetry(wet.mesh, out.lid, spec.options);
      return out;
    }
  }
  if (lid_file) out.lid = meshtool::ReadMesh(lid_mode);
  out.planes = bem::DetectSymmetry(wet.mesh, out.lid, spec.options);
  if (lid_mode == "auto") {
    std::string skipped;
    out.lid = hrm::AutoLid(wet, out.planes.x0, out.planes.y0, &skipped);
    if (!skipped.empty()) std::fprintf(stderr, "bem: note: --lid auto: %s\n", skipped.c_str());
  }
  return out;
}

void TellLinearSolver(const bem::Sweep& sweep) {
  const bem::BemSolver& s = sweep.solver();
  if (s.compressed())
    std::fprintf(stderr, "bem: linear solver: hmatrix (H-matrix, ACA tolerance %.3g; %s)\n", s.options().compression_tolerance,
                 s.options().solver == bem::LinearSolver::kAuto ? "chosen by auto for the system's size" : "as asked");
  else
    std::fprintf(stderr, "bem: linear solver: dense (LAPACK LU)%s\n", s.options().solver == bem::LinearSolver::kAuto ? ", chosen by auto" : "");
}

void TellSolver(const bem::Sweep& sweep, bool source) {
  if (!sweep.solver().mesh_note().empty()) std::fprintf(stderr, "bem: note: %s\n", sweep.solver().mesh_note().c_str());
  TellLinearSolver(sweep);
  const bem::SymmetryPlanes planes = sweep.symmetry();
  std::fprintf(stderr, "bem: symmetry planes: %s%s\n", planes.Name().c_str(),
               planes.any() ? ""
               : source     ? " (the source formulation solves the whole body)"
                            : " (the wetted surface or the lid is not mirrored panel by panel)");
}

void TellResume(const database::BemCheckpoint& checkpoint) {
  if (checkpoint.loaded_frequencies() > 0 || checkpoint.has_limits())
    std::fprintf(stderr, "bem: resuming from %s (%zu frequenc%s finished%s)\n", checkpoint.path().c_str(),
                 checkpoint.loaded_frequencies(), checkpoint.loaded_frequencies() == 1 ? "y" : "ies",
                 checkpoint.has_limits() ? ", frequency limits" : "");
}

std::string PlotTitle(const std::string& input) {
  const std::filesystem::path in(input);
  std::string title = in.stem().string();
  if (title == "case" && in.has_parent_path()) title = std::filesystem::absolute(in).parent_path().filename().string();
  return title;
}

std::size_t TellSanity(const bem::SweepResult& result) {
  std::size_t failed = 0;
  constexpr std::size_t kShown = 4;
  for (const auto& rec : result.frequencies) {
    if (rec.sanity.ok()) continue;
    if (++failed > kShown) continue;
    std::string what;
    for (const auto& f : rec.sanity.failures) what += (what.empty() ? "" : "; ") + f;
    std::fprintf(stderr, "bem: warning: omega = %.4g rad/s fails its sanity checks: %s\n", rec.result.omega_rad_s, what.c_str());
  }
  if (failed > 0)
    std::fprintf(stderr,
                 "bem: warning: %zu of %zu frequencies fail their sanity checks%s (\"sanity\" in the result file): the mesh "
                 "does not resolve this problem (check it with `breach mesh check`), or the frequency is irregular\n",
                 failed, result.frequencies.size(), failed > kShown ? ", the first shown" : "");
  return failed;
}

void TellMeshJudgement(const core::Mesh& wetted, double omega_max, double g) {
  meshtool::CheckOptions o;
  o.omega_max_rad_s = omega_max;
  o.g_m_s2 = g;
  o.max_listed = 8;
  const meshtool::CheckReport report = meshtool::CheckMesh(wetted, o);
  for (const auto& f : report.findings) {
    if (f.code != "panels_per_wavelength" && f.code != "aspect_ratio" && f.code != "neighbour_area_ratio" &&
        f.code != "facing_surfaces")
      continue;
    std::string panels;
    for (auto p : f.panels) panels += (panels.empty() ? "" : ", ") + std::to_string(p);
    std::fprintf(stderr, "bem: warning: wetted surface: %s (panels %s%s)\n", f.message.c_str(), panels.c_str(),
                 f.count > f.panels.size() ? ", ..." : "");
  }
}

namespace {
volatile std::sig_atomic_t g_interrupted = 0;
void (*g_previous)(int) = SIG_DFL;
extern "C" void OnInterrupt(int) {
  if (g_interrupted) {  // the second Ctrl-C: quit now
    std::signal(SIGINT, SIG_DFL);
    std::raise(SIGINT);
    return;
  }
  g_interrupted = 1;
  const char msg[] = "\nbem: interrupted: stopping after the frequency in progress (Ctrl-C again to quit at once)\n";
  [[maybe_unused]] const auto n = write(2, msg, sizeof msg - 1);
}
}  // namespace

InterruptToStop::InterruptToStop() {
  g_interrupted = 0;
  g_previous = std::signal(SIGINT, OnInterrupt);
}
InterruptToStop::~InterruptToStop() { std::signal(SIGINT, g_previous == SIG_ERR ? SIG_DFL : g_previous); }
bool Interrupted() { return g_interrupted != 0; }

}  // namespace breach::app
