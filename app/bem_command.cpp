// `breach bem CASE|MESH --omega LIST|RANGE ...`: parse, build the wetted surface and its lid, run
// bem::Sweep with its observers (progress, checkpoint, result file), plot and print.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "bem_support.h"
#include "breach/bem/sweep.h"
#include "breach/core/atomic_file.h"
#include "breach/core/case_file.h"
#include "breach/core/error.h"
#include "breach/core/large_matrix.h"
#include "breach/core/units.h"
#include "breach/database/bem_checkpoint.h"
#include "breach/database/bem_files.h"
#include "breach/dynamics/rigid_body.h"
#include "breach/hrm/auto_lid.h"
#include "breach/loading/damage.h"
#include "breach/meshtool/io.h"
#include "breach/report/bem_plots.h"
#include "commands.h"

namespace breach::app {
namespace {

using core::InputError;

// The case with the damage `condition` names: "damaged" keeps every opening, "damaged:NAME" the
// shell opening NAME and the internal and deck openings.
std::string DamageOpeningOf(const std::string& condition) {
  if (condition == "damaged") return "";
  if (condition.rfind("damaged:", 0) == 0 && condition.size() > 8) return condition.substr(8);
  throw InputError("--condition must be intact, damaged or damaged:NAME (a shell opening of the case), found '" + condition + "'");
}

// Runs a built sweep with its observers (progress; with -o the result file and the checkpoint,
// and Ctrl-C stopping after the frequency in progress) and reports it: the sanity warnings, the
// pictures, the JSON or the table. `title` names the pictures.
int RunAndReport(const BemRequest& a, const bem::Sweep& sweep, const database::BemRunInfo& info, std::size_t unknowns, const std::string& title) {
  const bem::SweepSpec& spec = sweep.spec();
  BemProgress progress(a.quiet, a.time_limit_s, unknowns);
  std::vector<bem::SweepObserver*> observers{&progress};
  std::optional<database::BemResultWriter> writer;
  std::optional<database::BemCheckpoint> checkpoint;
  if (!a.output.empty()) {
    writer.emplace(a.output, sweep, info);
    const auto key = database::SweepKey(sweep, ProgramIdentity());
    if (a.cache) {
      // The cache stays after the sweep; one written for another run (the key differs) is replaced.
      try {
        checkpoint.emplace(a.output + ".cache", key, a.restart, true);
      } catch (const core::InputError& e) {
        // The checkpoint's message names what differs ("it differs in: ..."); its remedy is ours.
        const std::string why = e.what();
        const auto at = why.find("it differs in: ");
        const std::string differs = at == std::string::npos ? why : why.substr(at + 15, why.find(')', at) - at - 15);
        std::fprintf(stderr, "bem: the cache %s.cache holds another run (it differs in: %s): it is replaced, everything recomputed\n", a.output.c_str(),
                     differs.c_str());
        checkpoint.emplace(a.output + ".cache", key, true, true);
      }
      std::size_t held = 0;
      for (double w : spec.omega_rad_s) held += checkpoint->Find(w) != nullptr;
      if (held > 0 || checkpoint->has_limits())
        std::fprintf(stderr, "bem: %zu of %zu frequencies%s from the cache %s (the same hull, panels, water and loading): %s\n", held,
                     spec.omega_rad_s.size(), checkpoint->has_limits() ? " and the limits" : "", checkpoint->path().c_str(),
                     held == spec.omega_rad_s.size() ? "nothing to recompute" : "the others are solved");
    } else {
      checkpoint.emplace(a.output + ".checkpoint", key, a.restart);
      TellResume(*checkpoint);
    }
    observers.insert(observers.end(), {&*writer, &*checkpoint});  // the writer first: the checkpoint goes when the file is written
  }
  std::optional<InterruptToStop> interrupt;
  if (checkpoint) interrupt.emplace();  // Ctrl-C stops after the frequency in progress, kept
  const bem::SweepResult result = sweep.Run(observers);
  if (!result.complete) {
    char why[64] = "Ctrl-C";
    if (!Interrupted() && a.time_limit_s) std::snprintf(why, sizeof why, "--time-limit %g s", *a.time_limit_s);
    std::fprintf(stderr, "bem: stopped by %s with %zu of %zu frequencies solved; %s holds them: rerun the same command to continue\n", why,
                 result.frequencies.size(), spec.omega_rad_s.size(), checkpoint->path().c_str());
    return kExitIncomplete;
  }
  TellSanity(result);
  if (a.on_result) a.on_result(sweep, result);
  if (!a.plot.empty()) {
    const std::string rao_png = report::PlotBemSweep(a.plot, title, result, spec.options.headings_rad.front());
    std::fprintf(stderr, "bem: picture %s%s%s\n", a.plot.c_str(), rao_png.empty() ? "" : ", ", rao_png.c_str());
  }
  if (a.json)
    PrintJson(database::BemResultJson(sweep, result, info));
  else if (a.table)
    PrintBemTable(a.input, sweep, result);
  return kExitOk;
}

int SweepDamaged(BemRequest a, const loading::LoadingCondition& intact, const loading::DamagedCondition& damaged);

// --write-mesh: the body, thin-wall and lid panels in one file, a VTK cell field "part" telling
// them apart (the panels of a symmetric body are the solved half or quarter).
void WriteSolvedPanels(const std::string& path, const core::Mesh& body, const core::Mesh& thin, const core::Mesh& lid) {
  if (path.empty()) return;
  core::Mesh all = body;
  all.tags.clear();
  std::vector<double> part(body.num_panels(), 0.0);
  for (const auto& [mesh, code] : {std::pair<const core::Mesh*, double>{&thin, 1.0}, {&lid, 2.0}}) {
    core::Mesh m = *mesh;
    m.tags.clear();
    all.Append(m);
    part.insert(part.end(), m.num_panels(), code);
  }
  all.tags.clear();
  meshtool::WriteOptions options;
  const std::string ext = core::FileExtension(path);
  if (ext == "vtp" || ext == "vtk") options.fields.push_back({"part", part});
  meshtool::WriteMesh(path, all, options);
  std::fprintf(stderr, "bem: panels solved written to %s (%zu body, %zu thin-wall, %zu lid)\n", path.c_str(), body.num_panels(), thin.num_panels(),
               lid.num_panels());
}

int RunDamagedBem(const BemRequest& a) {
  CheckBemRequest(a);
  if (core::FileExtension(a.input) != "toml") throw InputError("bem: --condition " + a.condition + " needs a case file (.toml) with compartments and openings");
  const loading::LoadingCondition intact = ConditionWithDamage(a.input, a.condition);
  return SweepDamaged(a, intact, loading::AnalyseDamage(intact));
}

int SweepDamaged(BemRequest a, const loading::LoadingCondition& intact, const loading::DamagedCondition& damaged) {
  if (intact.case_file) TakeCaseSolver(a, intact.case_file->bem);
  if (intact.case_file && intact.case_file->bem) {  // the case's sizes unless given on the command line
    if (a.panel_size_m <= 0.0) a.panel_size_m = intact.case_file->bem->damaged_panel_size_m;
    if (a.fine_panel_size_m <= 0.0) a.fine_panel_size_m = intact.case_file->bem->damaged_fine_panel_size_m;
  }
  const loading::DamagedBody dmg = loading::DamagedBodyOf(intact, damaged, a.panel_size_m, a.max_panels, nullptr, a.fine_panel_size_m);
  if (a.on_damaged) a.on_damaged(damaged, dmg, a);
  if (a.field_points_m.empty()) a.field_points_m = dmg.free_surface_points;
  const bem::SweepSpec spec = SweepSpecOf(a, dmg.body);
  const core::Mesh& wet = dmg.body.wet.mesh;
  const core::Mesh lid = LidMode(a) == "none" ? core::Mesh{} : dmg.lid;
  std::fprintf(stderr, "bem: damaged (%s): the reshaped hull remeshed to %.3g m panels (%.3g m over the flooded compartments): %zu body panels, %zu thin-wall panels (plating), %zu free-surface points\n",
               a.condition.c_str(), dmg.panel_size_m, dmg.fine_panel_size_m, wet.num_panels(), dmg.plating.num_panels(), a.field_points_m.size());
  CheckMemory(spec, wet.num_panels() + dmg.plating.num_panels(), lid.num_panels());
  TellMeshJudgement(wet, *std::max_element(spec.omega_rad_s.begin(), spec.omega_rad_s.end()), spec.options.gravity_m_s2);
  WriteSolvedPanels(a.write_mesh, wet, dmg.plating, lid);
  const bem::Sweep sweep(wet, lid, spec, bem::SymmetryPlanes{}, dmg.plating);
  TellLinearSolver(sweep);
  const database::BemRunInfo info{a.input + " (" + a.condition + ")", BREACH_VERSION};
  return RunAndReport(a, sweep, info, wet.num_panels() + dmg.plating.num_panels(), PlotTitle(a.input) + " " + a.condition);
}

int RunBem(BemRequest a, const loading::FloatingBody* prepared = nullptr) {
  if (a.condition != "intact" && !prepared) return RunDamagedBem(a);
  CheckBemRequest(a);
  const bool is_case = core::FileExtension(a.input) == "toml";
  if (is_case) TakeCaseSolver(a, core::LoadCase(a.input).bem);
  const loading::FloatingBody body = prepared  ? *prepared
                                     : is_case ? loading::BodyOfCase(a.input)
                                               : loading::BodyOfMesh(a.input);
  const bem::SweepSpec spec = SweepSpecOf(a, body);
  const meshtool::WettedSurface& wet = body.wet;
  if (wet.mesh.num_panels() == 0)
    throw InputError("bem: no panel of '" + a.input + "' lies below the waterplane z = 0");
  const LidAndSymmetry lid_sym = LidOf(a, wet, spec, is_case);
  const core::Mesh& lid = lid_sym.lid;
  const bem::SymmetryPlanes planes = lid_sym.planes;
  CheckMemory(spec, wet.mesh.num_panels(), lid.num_panels());
  TellMeshJudgement(wet.mesh, *std::max_element(spec.omega_rad_s.begin(), spec.omega_rad_s.end()), spec.options.gravity_m_s2);
  WriteSolvedPanels(a.write_mesh, wet.mesh, core::Mesh{}, lid);
  const bem::Sweep sweep(wet.mesh, lid, spec, planes);
  TellSolver(sweep, a.formulation == "source");
  const database::BemRunInfo info{a.input, BREACH_VERSION};
  return RunAndReport(a, sweep, info, wet.mesh.num_panels(), PlotTitle(a.input));
}

}  // namespace

void RunBemSweep(const BemRequest& request, const loading::FloatingBody* body) { RunBem(request, body); }

loading::LoadingCondition ConditionWithDamage(const std::string& case_path, const std::string& condition) {
  const std::string only = DamageOpeningOf(condition);
  loading::LoadingCondition intact = loading::LoadCondition(case_path);
  if (!only.empty()) {
    auto& openings = intact.case_file->openings;
    std::string names;
    bool found = false;
    for (const auto& op : openings)
      if (op.kind == "shell") {
        names += (names.empty() ? "" : ", ") + op.name;
        found |= op.name == only;
      }
    if (!found)
      throw InputError("condition " + condition + ": the case has no shell opening '" + only + "' (its shell openings: " + (names.empty() ? "none" : names) + ")",
                       {case_path, 0, 0, -1});
    std::erase_if(openings, [&](const core::OpeningSpec& op) { return op.kind == "shell" && op.name != only; });
  }
  return intact;
}

void RunDamagedBemSweep(const BemRequest& request, const loading::LoadingCondition& intact, const loading::DamagedCondition& damaged) {
  CheckBemRequest(request);
  SweepDamaged(request, intact, damaged);
}

void AddBemCommand(CLI::App& app, Runner* run) {
  struct Text {
    std::string omega, heading = "0", field;
  };
  auto args = std::make_shared<BemRequest>();
  auto text = std::make_shared<Text>();
  auto* c = app.add_subcommand(
      "bem", "Radiation and diffraction (infinite or finite depth): added mass, damping, excitation, RAOs");
  c->add_option("input", args->input,
                "Case file (.toml: equilibrium, mass, RAOs) or mesh (wetted surface or closed hull, waterplane z = 0)")
      ->required();
  c->add_option("--omega", text->omega,
                "Frequencies in rad/s: a,b,c or start:stop:count (default for a case: its [bem] omega_rad_s, with its "
                "headings_deg and lid unless given here)");
  c->add_option("--heading", text->heading, "Wave headings in degrees (from +x towards +y): a,b,c or start:stop:count");
  c->add_option("--depth", args->depth_m,
                "Water depth in m below the waterplane (default: the case's environment.water_depth_m, else infinite)");
  c->add_option("--lid", args->lid,
                "Irregular-frequency removal: auto (lid on the waterplane; the default), none (the default with "
                "--formulation source) or a mesh file of lid panels on z = 0 (with a mesh input)");
  c->add_option("--rho", args->rho_kg_m3, "Water density, kg/m^3 (mesh input; default 1025; a case takes its [environment])");
  c->add_option("--g", args->g_m_s2, "Gravity, m/s^2 (mesh input; default 9.80665; a case takes its [environment])");
  c->add_flag("--no-limits", args->no_limits,
              "Skip the zero- and infinite-frequency added mass A(0), A(inf) (two real systems; the files then carry none)");
  c->add_flag("--accept-gaps", args->accept_gaps,
              "Solve a wetted surface with gaps below the waterline as meshed (some peer codes' meshes have them where "
              "members meet) instead of refusing it");
  c->add_option("--formulation", args->formulation,
                "potential (default: Green's identity, second order, lid and symmetry) or source (source strengths, "
                "first order, as NEMOH/HydroStar: for comparisons on their meshes)");
  c->add_option("--solver", args->solver,
                "The linear solver per frequency: auto (the default: the H-matrix from " + std::to_string(bem::kAutoHMatrixUnknowns) +
                    " unknowns per system, or when the dense matrix would not fit in memory), dense (LAPACK LU of the full "
                    "matrix) or hmatrix (compressed operator and H-LU; the case's [bem] solver when not given)");
  c->add_option("--compression-tolerance", args->compression_tolerance,
                "The H-matrix's relative accuracy in (0, 1e-2] (default 1e-6: A, B and X within 1e-4 of each coefficient's peak of "
                "the dense solver's; the case's [bem] compression_tolerance when not given)");
  c->add_option("-o,--output", args->output, "Write the results to this file (.json or .h5)");
  c->add_option("--plot", args->plot,
                "Picture of the coefficients against frequency (.png: added mass, damping, exciting force); for a case "
                "also the RAOs (<stem>-rao.png)");
  c->add_option(
      "--field", text->field,
      "Field points 'x,y,z/x,y,z/...' (m, earth-aligned, waterplane z = 0): pressure and, on z = 0, elevation RAOs");
  c->add_option("--condition", args->condition,
                "intact (default), damaged (the case's damage: the reshaped hull, its plating as thin walls, the lid of "
                "the intact part, field points on the flooded free surface) or damaged:NAME (through the shell opening NAME alone)");
  c->add_option("--panel-size", args->panel_size_m,
                "With --condition damaged: the remeshing panel size in m (default: the case's [bem] damaged_panel_size_m, "
                "else 1.3 times the square root of the hull mesh's mean panel area)");
  c->add_option("--fine-panel-size", args->fine_panel_size_m,
                "With --condition damaged: the panel size over the flooded compartments, one panel around them and on "
                "their plating (default: the case's [bem] damaged_fine_panel_size_m, else the panel size)");
  c->add_option("--max-panels", args->max_panels, "With --condition damaged: refuse more panels than this (default 40000, "
                "about what a dense solve fits in 24 GiB)");
  c->add_option("--write-mesh", args->write_mesh,
                "Write the panels solved before solving (.vtp, .vtk, .gdf, .stl; VTK files carry a cell field 'part': "
                "0 body, 1 thin wall, 2 lid)");
  c->add_flag("--json", args->json, "Print the results as JSON on stdout");
  c->add_flag("--quiet", args->quiet, "No progress line");
  c->add_flag("--no-symmetry", args->no_symmetry, "Solve the whole body even if it has planes of symmetry (a check)");
  c->add_flag("--restart", args->restart,
              "Discard the checkpoint (OUTPUT.checkpoint) of an earlier, unfinished run instead of resuming it");
  c->add_option("--time-limit", args->time_limit_s,
                "Stop after the first frequency that ends past this many seconds (needs -o; exit status 5); the same "
                "command resumes");
  c->callback([args, text, run, c]() {
    const bool heading_given = c->count("--heading") > 0, lid_given = c->count("--lid") > 0;
    *run = [args, text, heading_given, lid_given]() {
      args->headings_deg = ParseList(text->heading, "--heading");
      if (!text->omega.empty()) {
        args->omega_rad_s = ParseList(text->omega, "--omega");
      } else {
        // A case's own [bem] lists; a mesh, or a case without them, needs --omega.
        const bool is_case = core::FileExtension(args->input) == "toml";
        const std::optional<core::BemSpec> spec = is_case ? core::LoadCase(args->input).bem : std::nullopt;
        if (!spec || spec->omega_rad_s.empty())
          throw InputError(std::string("bem: --omega is required ") +
                           (is_case ? "(the case '" + args->input + "' has no [bem] omega_rad_s)" : "with a mesh input"));
        args->omega_rad_s = spec->omega_rad_s;
        if (!heading_given && !spec->headings_deg.empty()) args->headings_deg = spec->headings_deg;
        if (!lid_given) args->lid = spec->lid;
      }
      args->field_points_m = ParsePoints(text->field, "--field");
      return RunBem(*args);
    };
  });
}

}  // namespace breach::app
