// `breach run [CASE]`: the main job on a case (by default the bundled damaged ro-ro).
// Check, render and export the hull; hydrostatics, equilibrium and the intact GZ curve; the damaged
// condition (Hull Reshaped Method); with a [bem] section, the intact hull's panel-method sweep.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <ctime>
#include <fstream>
#include <sstream>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "breach/core/atomic_file.h"
#include "breach/core/error.h"
#include "breach/core/hash.h"
#include "breach/hrm/damage.h"
#include "breach/loading/damage.h"
#include "breach/meshtool/check.h"
#include "breach/meshtool/io.h"
#include "breach/report/resonance.h"
#include "breach/report/run.h"
#include "breach/report/stability.h"
#include "breach/core/progress.h"
#include "breach/report/run_document.h"
#include "breach/report/time_series.h"
#include "breach/core/format.h"
#include "breach/core/units.h"
#include "breach/database/hydro_db.h"
#include "commands.h"

namespace breach::app {
namespace {

struct RunArgs {
  std::string case_path;
  std::string out_dir;
  bool json = false;
  bool force = false;  // rerun every stage even when nothing changed since the last run
};

// What a run's outputs were made from: the program, the case's text and every file it names (the
// hull, the loads' hull, compartment meshes, a database), by content (FNV-1a 64 over the bytes).
// A rerun with the same fingerprint and its outputs in place recomputes nothing.
// without_simulation: the case's text without its [simulation] tables and without the files only
// they name (what the hydrodynamic database is made from).
std::string RunFingerprint(const core::Case& cs, const std::string& case_path, std::size_t* files, bool without_simulation = false) {
  core::Fnv1a h;
  auto read = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream b;
    b << in.rdbuf();
    return b.str();
  };
  h.AddString(ProgramIdentity());
  std::string text = read(case_path);
  if (without_simulation) {
    // Drop every line from a [simulation] (or [simulation.*]) header to the next other header.
    std::istringstream in(text);
    std::string line, kept;
    bool skipping = false;
    while (std::getline(in, line)) {
      const auto first = line.find_first_not_of(" \t");
      if (first != std::string::npos && line[first] == '[') {
        const std::string header = line.substr(first);
        skipping = header.rfind("[simulation]", 0) == 0 || header.rfind("[simulation.", 0) == 0;
      }
      if (!skipping) kept += line + "\n";
    }
    text = kept;
  }
  h.AddString(text);
  std::vector<std::string> paths{cs.ship.mesh_path};
  for (const auto& c : cs.compartments)
    if (!c.mesh_path.empty()) paths.push_back(c.mesh_path);
  if (cs.simulation && !without_simulation) {
    if (!cs.simulation->pressure_mesh.empty()) paths.push_back(cs.simulation->pressure_mesh);
    if (!cs.simulation->database.empty()) paths.push_back(cs.simulation->database);
  }
  for (const auto& p : paths) {
    h.AddString(p);
    h.AddString(read(p));
  }
  *files = paths.size();
  return h.Hex();
}

// The last run's record in its output folder (run-fingerprint.json): its fingerprint, exit status
// and outputs with their sizes. Written last, after a run that finished; removed when a run starts.
constexpr const char* kFingerprintFile = "run-fingerprint.json";

// True when `out_dir` holds a finished run of this fingerprint with every output as it left them;
// then says so (and what it found) and sets *status to that run's exit status.
bool NothingChanged(const std::string& out_dir, const std::string& fingerprint, std::size_t files, bool json, int* status) {
  namespace fs = std::filesystem;
  const fs::path record = fs::path(out_dir) / kFingerprintFile;
  std::error_code ec;
  if (!fs::exists(record, ec)) return false;
  nlohmann::json j;
  try {
    std::ifstream in(record);
    j = nlohmann::json::parse(in);
    if (j.at("fingerprint").get<std::string>() != fingerprint) return false;
    for (const auto& o : j.at("outputs"))
      if (!fs::exists(o.at("path").get<std::string>(), ec) || fs::file_size(o.at("path").get<std::string>(), ec) != o.at("bytes").get<std::uintmax_t>()) return false;
    *status = j.at("status").get<int>();
  } catch (const std::exception&) {
    return false;  // unreadable: the run goes ahead and rewrites it
  }
  const std::string summary = (fs::path(out_dir) / "summary.json").string();
  std::fprintf(stderr,
               "breach run: nothing changed since the run of %s in %s (the case, the %zu file%s it names and the program are the same, fingerprint %s): "
               "nothing recomputed; its report %s, key figures %s (--force reruns every stage)\n",
               j.value("finished", std::string("?")).c_str(), out_dir.c_str(), files, files == 1 ? "" : "s", fingerprint.c_str(), (fs::path(out_dir) / "report.html").string().c_str(),
               summary.c_str());
  if (json) {
    PrintJson(j.value("json", nlohmann::json::object()));
    return true;
  }
  std::ifstream in(summary);
  const nlohmann::json sj = nlohmann::json::parse(in, nullptr, false);
  if (!sj.is_discarded()) report::PrintSummaryFigures(sj, "from the last run (nothing changed)");
  return true;
}

// The stages before the time domain, recorded by a run in its output folder (run-stages.json) for
// the next: the key they were made from (RunFingerprint without [simulation]), what the documents
// took from them (report::SummaryJson and RunJson then), their files with their sizes, their
// warnings, the hull check's verdict, and the intact sweep's tables the time domain takes its
// radiation and diffraction from. Written when those stages finish, removed when they start.
constexpr const char* kStagesFile = "run-stages.json";

nlohmann::json MatrixJson(const core::Matrix66& m) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) a.push_back(m(i, j));
  return a;
}

core::Matrix66 MatrixFrom(const nlohmann::json& a) {
  if (!a.is_array() || a.size() != 36) throw std::runtime_error("a 6 x 6 matrix needs 36 numbers");
  core::Matrix66 m;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) m(i, j) = a.at(static_cast<std::size_t>(6 * i + j)).get<double>();
  return m;
}

// What loading::UseBemSweep takes from a sweep: per frequency A, B and the diffraction force (6 x
// headings), and A(inf).
nlohmann::json SweepTablesJson(const std::vector<double>& headings_rad, const bem::SweepResult& r) {
  nlohmann::json j;
  j["headings_rad"] = headings_rad;
  j["limits_computed"] = r.limits.computed;
  j["added_mass_infinite"] = MatrixJson(r.limits.infinite);
  j["frequencies"] = nlohmann::json::array();
  for (const auto& f : r.frequencies) {
    nlohmann::json re = nlohmann::json::array(), im = nlohmann::json::array();
    for (int i = 0; i < 6; ++i)
      for (Eigen::Index h = 0; h < f.result.diffraction.cols(); ++h) re.push_back(f.result.diffraction(i, h).real()), im.push_back(f.result.diffraction(i, h).imag());
    j["frequencies"].push_back({{"omega_rad_s", f.result.omega_rad_s}, {"added_mass", MatrixJson(f.result.added_mass)}, {"damping", MatrixJson(f.result.damping)},
                                {"diffraction_re", re}, {"diffraction_im", im}});
  }
  return j;
}

bem::SweepResult SweepTablesFrom(const nlohmann::json& j, std::vector<double>* headings_rad) {
  *headings_rad = j.at("headings_rad").get<std::vector<double>>();
  const auto nh = static_cast<Eigen::Index>(headings_rad->size());
  bem::SweepResult r;
  r.complete = true;
  r.limits.computed = j.at("limits_computed").get<bool>();
  r.limits.infinite = MatrixFrom(j.at("added_mass_infinite"));
  for (const auto& f : j.at("frequencies")) {
    bem::FrequencyRecord rec;
    rec.result.omega_rad_s = f.at("omega_rad_s").get<double>();
    rec.result.added_mass = MatrixFrom(f.at("added_mass"));
    rec.result.damping = MatrixFrom(f.at("damping"));
    const auto& re = f.at("diffraction_re");
    const auto& im = f.at("diffraction_im");
    if (re.size() != static_cast<std::size_t>(6 * nh) || im.size() != re.size()) throw std::runtime_error("a diffraction force needs 6 x headings numbers");
    rec.result.diffraction.resize(6, nh);
    for (int i = 0; i < 6; ++i)
      for (Eigen::Index h = 0; h < nh; ++h) {
        const auto k = static_cast<std::size_t>(i * nh + h);
        rec.result.diffraction(i, h) = {re.at(k).get<double>(), im.at(k).get<double>()};
      }
    r.frequencies.push_back(std::move(rec));
    r.from_store.push_back(true);
  }
  return r;
}

// The files the stages before the time domain leave named in the summary, by their names in
// run-stages.json.
constexpr std::array<std::pair<const char*, std::string report::RunSummary::*>, 6> kStagePaths{{{"paraview", &report::RunSummary::paraview},
                                                                                               {"damaged_paraview", &report::RunSummary::damaged_paraview},
                                                                                               {"gz_table", &report::RunSummary::gz_table},
                                                                                               {"bem", &report::RunSummary::bem},
                                                                                               {"bem_damaged", &report::RunSummary::bem_damaged},
                                                                                               {"database", &report::RunSummary::database}}};

// What run-stages.json gives the next run.
struct EarlierStages {
  report::RunSummary summary;  // earlier_summary, earlier_run, pictures, the files, resonance
  std::vector<std::string> warnings, written;
  bool check_passed = false;
  std::optional<bem::SweepResult> intact_sweep;
  std::vector<double> intact_headings;
};

// The record in `out_dir` when it was made from `key` by this program and its files are as it left
// them; nothing otherwise, or when it cannot be read whole (a rerun then recomputes those stages
// and rewrites it).
std::optional<EarlierStages> ReadEarlierStages(const std::string& out_dir, const std::string& key) {
  namespace fs = std::filesystem;
  const fs::path path = fs::path(out_dir) / kStagesFile;
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  try {
    std::ifstream in(path);
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("key").get<std::string>() != key || j.at("program").get<std::string>() != ProgramIdentity()) return std::nullopt;
    for (const auto& o : j.at("outputs"))
      if (!fs::exists(o.at("path").get<std::string>(), ec) || fs::file_size(o.at("path").get<std::string>(), ec) != o.at("bytes").get<std::uintmax_t>()) return std::nullopt;
    EarlierStages e;
    report::RunSummary& r = e.summary;
    r.earlier_summary = j.at("summary");
    r.earlier_run = j.at("run");
    if (!r.earlier_summary.is_object() || !r.earlier_run.is_object()) return std::nullopt;
    r.resonance = j.at("resonance");
    r.pictures = j.at("pictures").get<std::vector<std::string>>();
    for (const auto& [name, member] : kStagePaths) r.*member = j.at("files").at(name).get<std::string>();
    e.warnings = j.at("warnings").get<std::vector<std::string>>();
    e.written = j.at("written").get<std::vector<std::string>>();
    e.check_passed = j.at("check_passed").get<bool>();
    if (j.contains("intact_sweep")) e.intact_sweep = SweepTablesFrom(j.at("intact_sweep"), &e.intact_headings);
    return e;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

int RunStages(const RunArgs& a, std::string& stage, std::string& out_dir_used, std::vector<std::string>& written);

// The report's warning for a sweep whose frequencies fail their sanity checks (symmetry, B >= 0,
// energy balance, Haskind): the mesh does not resolve them, or they are irregular.
void WarnSanity(const std::string& which, const bem::SweepResult& r, std::vector<std::string>& warnings) {
  std::string list;
  std::size_t failed = 0;
  for (const auto& rec : r.frequencies)
    if (!rec.sanity.ok()) {
      ++failed;
      char w[32];
      std::snprintf(w, sizeof w, "%.4g", rec.result.omega_rad_s);
      list += (list.empty() ? "" : ", ") + std::string(w);
    }
  if (failed > 0)
    warnings.push_back("the " + which + " panel-method sweep: " + std::to_string(failed) + " of " + std::to_string(r.frequencies.size()) +
                       " frequencies fail their sanity checks (omega " + list +
                       " rad/s): the mesh does not resolve them or they are irregular frequencies; see \"sanity\" in the result file");
}

// A stage that fails leaves the files of the stages before it where they are and says which it was.
int Run(const RunArgs& a) {
  std::string stage = "reading the case", out_dir;
  std::vector<std::string> written;
  try {
    return RunStages(a, stage, out_dir, written);
  } catch (const std::exception&) {
    std::erase_if(written, [](const std::string& f) { return !std::filesystem::exists(f); });
    std::fprintf(stderr, "breach run: the stage '%s' failed%s\n", stage.c_str(),
                 written.empty() ? "; no file was written" : (", the finished stages' files are kept in " + out_dir + ":").c_str());
    for (const auto& f : written) std::fprintf(stderr, "  %s\n", f.c_str());
    throw;
  }
}

int RunStages(const RunArgs& a, std::string& stage, std::string& out_dir_used, std::vector<std::string>& written) {
  namespace fs = std::filesystem;
  const std::string case_path = a.case_path.empty() ? DefaultCasePath() : a.case_path;
  if (core::FileExtension(case_path) != "toml")
    throw core::InputError("breach run expects a case file (.toml)", {case_path, 0, 0, -1});
  // The case and its hull, read once (validated for hydrostatics and the loading condition).
  const loading::LoadingCondition st = loading::LoadCondition(case_path);
  const core::Case& cs = *st.case_file;
  const std::string out_dir = a.out_dir.empty() ? ("breach-out/" + cs.ship.name) : a.out_dir;
  stage = "output folder";
  PrepareOutputFolder("-o", out_dir);
  out_dir_used = out_dir;
  std::size_t fingerprint_files = 0;
  const std::string fingerprint = RunFingerprint(cs, case_path, &fingerprint_files);
  if (int status = kExitOk; !a.force && NothingChanged(out_dir, fingerprint, fingerprint_files, a.json, &status)) return status;
  // From here the folder no longer holds the record of a finished run until this one finishes.
  std::error_code fingerprint_ec;
  fs::remove(fs::path(out_dir) / kFingerprintFile, fingerprint_ec);
  // The stages before the time domain are kept from the last run while the case outside
  // [simulation], the files it names and the program are unchanged (run-stages.json); otherwise
  // their record goes until they have run again.
  std::size_t stage_files = 0;
  const std::string stages_key = RunFingerprint(cs, case_path, &stage_files, true);
  std::optional<EarlierStages> earlier;
  if (!a.force) earlier = ReadEarlierStages(out_dir, stages_key);
  if (!earlier) fs::remove(fs::path(out_dir) / kStagesFile, fingerprint_ec);
  // Each file the stages write, in order, for the message when a later stage fails.
  auto file = [&](const std::string& name) {
    const std::string path = (fs::path(out_dir) / name).string();
    written.push_back(path);
    return path;
  };
  std::fprintf(stderr, "breach run: case %s, output in %s\n", case_path.c_str(), out_dir.c_str());
  report::RunSummary summary;
  summary.case_path = case_path;
  summary.condition = &st;
  std::vector<std::string> warnings;
  // The documents (summary.json, report.html): at the end, or with what the stages before a
  // failing one found, the failure named in them.
  auto write_documents = [&]() {
    const std::string summary_path = file("summary.json");
    const nlohmann::json sj = report::SummaryJson(summary);
    core::WriteFileAtomically(summary_path, [&](std::ostream& o) { o << sj.dump(2) << "\n"; });
    const std::string html = file("report.html");
    report::WriteRunHtml(html, summary, warnings, written);
    std::fprintf(stderr, "breach run: report %s, key figures %s\n", html.c_str(), summary_path.c_str());
  };
  // What the summary points to lives out here, so that a failing stage's report still sees it.
  std::optional<meshtool::CheckReport> check_result;
  std::optional<loading::IntactCondition> intact_result;
  std::optional<loading::DamagedCondition> damage;
  try {

    std::optional<bem::SweepResult> intact_sweep;
    std::vector<double> intact_headings;
    bool check_passed = false;
    if (earlier) {
      // The stages before the time domain from the last run: their figures, files and warnings.
      EarlierStages& e = *earlier;
      e.summary.case_path = summary.case_path;
      e.summary.condition = summary.condition;
      summary = std::move(e.summary);
      warnings = std::move(e.warnings);
      written = std::move(e.written);
      check_passed = e.check_passed;
      intact_sweep = std::move(e.intact_sweep);
      intact_headings = std::move(e.intact_headings);
      std::fprintf(stderr,
                   "breach run: the stages before the time domain (hull check, stability, damage, panel-method sweeps, resonance, database) are "
                   "current (the case outside [simulation], the %zu file%s it names and the program unchanged, %s): their results kept from %s; "
                   "the time domain reruns\n",
                   stage_files, stage_files == 1 ? "" : "s", stages_key.c_str(), (fs::path(out_dir) / kStagesFile).string().c_str());
    } else {
      stage = "hull check and pictures";
      // 1. Check the hull (panels per wavelength at the case's highest frequency); pictures, ParaView.
      meshtool::CheckOptions check_options;
      check_options.g_m_s2 = cs.environment.g_m_s2;
      if (cs.bem && !cs.bem->omega_rad_s.empty())
        check_options.omega_max_rad_s = *std::max_element(cs.bem->omega_rad_s.begin(), cs.bem->omega_rad_s.end());
      const auto& check = check_result.emplace(meshtool::CheckMesh(st.hull, check_options));
      summary.check = &check;
      for (const auto& f : check.findings)
        if (f.severity != meshtool::Severity::kInfo) warnings.push_back("hull mesh: " + f.message);
      summary.pictures = report::RenderViews(st.hull, {"iso", "starboard", "bow", "bottom"}, cs.ship.draft_m,
                                             !st.hull.tags.empty(), out_dir, "hull-", cs.ship.name + " intact hull");
      written.insert(written.end(), summary.pictures.begin(), summary.pictures.end());
      summary.paraview = file("hull.vtp");
      meshtool::WriteMesh(summary.paraview, st.hull);

      stage = "intact stability";
      // 2. Intact stability: hydrostatics at the design draft, free-floating equilibrium, GZ curve.
      const loading::IntactCondition& intact = intact_result.emplace(loading::AnalyseIntact(st));
      summary.intact = &intact;
      summary.gz_table = file("gz-intact.csv");
      report::WriteGzCsv(summary.gz_table, intact.gz);

      stage = "damaged condition (Hull Reshaped Method)";
      // 3. Damaged condition (Hull Reshaped Method) when the case declares compartments and openings.
      if (!cs.compartments.empty() && !cs.openings.empty()) {
        damage = loading::AnalyseDamage(st);
        summary.damage = &*damage;
        const core::Mesh reshaped = hrm::ReshapeHull(st.hull, damage->model);
        summary.damaged_paraview = file("hull-damaged.vtp");
        meshtool::WriteMesh(summary.damaged_paraview, reshaped);
        report::WriteGzCsv(file("gz-damaged.csv"), damage->gz);
        const auto views = report::RenderViews(reshaped, {"iso", "starboard"}, damage->lost_buoyancy.position.z_m, true,
                                               out_dir, "hull-damaged-", cs.ship.name + " reshaped hull (damaged)");
        summary.pictures.insert(summary.pictures.end(), views.begin(), views.end());
        written.insert(written.end(), views.begin(), views.end());
      }
      stage = "GZ plots";
      // The intact curve with the IMO intact criteria; the damaged one with SOLAS Reg. 7-2 (never the
      // intact criteria on a damaged curve).
      const std::string gz_png = file("gz.png");
      report::PlotGz(gz_png, {{"intact", &intact.gz}}, cs.ship.name + " (intact)");
      summary.pictures.push_back(gz_png);
      if (damage) {
        const std::string damaged_png = file("gz-damaged.png");
        report::PlotDamagedGz(damaged_png, &intact.gz, *damage, cs.ship.name);
        summary.pictures.push_back(damaged_png);
      }

      stage = "intact panel-method sweep";
      // 4. The intact hull's hydrodynamic coefficients and RAOs at the equilibrium above ([bem]).
      if (cs.bem && !cs.bem->omega_rad_s.empty()) {
        BemRequest sweep;
        sweep.input = case_path;
        sweep.omega_rad_s = cs.bem->omega_rad_s;
        if (!cs.bem->headings_deg.empty()) sweep.headings_deg = cs.bem->headings_deg;
        sweep.lid = cs.bem->lid;
        sweep.output = summary.bem = file("bem.h5");
        sweep.cache = true;  // bem.h5.cache: a rerun solves only what changed
        sweep.plot = file("bem.png");
        sweep.table = false;
        sweep.on_result = [&](const bem::Sweep& s, const bem::SweepResult& r) {
          WarnSanity("intact", r, warnings);
          summary.roll_intact = report::RollNaturalPeriod(s.spec(), r);
          intact_sweep = r;
          intact_headings = s.spec().options.headings_rad;
        };
        const loading::FloatingBody body = loading::BodyAtEquilibrium(st, intact.equilibrium);
        RunBemSweep(sweep, &body);
        summary.pictures.push_back(sweep.plot);
        summary.pictures.push_back(file("bem-rao.png"));
        // 5. The damaged ship's: the reshaped hull with its plating as thin walls, at the lost-buoyancy
        // equilibrium, with the elevation of the flooded free surface (docs/theory/bem.md).
        if (damage) {
          stage = "damaged panel-method sweep";
          BemRequest dmg = sweep;
          dmg.condition = "damaged";
          dmg.output = summary.bem_damaged = file("bem-damaged.h5");
          dmg.plot = file("bem-damaged.png");
          // The flooded compartments' resonances from the same sweep (its field points are their
          // free surface), the peaks refined by a few solves kept in a cache beside it.
          std::optional<loading::ResonanceSetup> resonance_setup;
          std::optional<loading::ResonanceAnalysis> resonance;
          dmg.on_damaged = [&](const loading::DamagedCondition& d, const loading::DamagedBody& body, BemRequest&) {
            try {
              resonance_setup = loading::ResonanceSetupOf(d, body, cs.environment.g_m_s2);
            } catch (const core::InputError& e) {
              warnings.push_back(std::string("resonance analysis: ") + e.what());
            }
          };
          dmg.on_result = [&](const bem::Sweep& s, const bem::SweepResult& r) {
            WarnSanity("damaged", r, warnings);
            summary.roll_damaged = report::RollNaturalPeriod(s.spec(), r);
            if (resonance_setup && r.frequencies.size() >= 3)
              resonance = AnalyseResonanceCached(*resonance_setup, s, r, 0.002, 6, summary.bem_damaged + ".resonance-cache", false);
          };
          RunDamagedBemSweep(dmg, st, *damage);
          summary.pictures.push_back(dmg.plot);
          summary.pictures.push_back(file("bem-damaged-rao.png"));
          if (resonance) {
            stage = "resonance analysis";
            report::ResonanceContext ctx;
            ctx.title = cs.ship.name + " (damaged)";
            ctx.heading_rad = intact_headings.empty() ? 0.0 : intact_headings.front();
            if (summary.roll_damaged && summary.roll_damaged->why.empty()) ctx.roll_period_s = summary.roll_damaged->period_s;
            const std::string png = file("resonance.png");
            report::PlotResonance(png, *resonance, ctx);
            summary.pictures.push_back(png);
            summary.resonance = report::ResonanceJson(*resonance, ctx);
            for (const auto& w : resonance->warnings) warnings.push_back("resonance analysis: " + w);
          }
        }
      }

      // 5b. The hydrodynamic database of the case's [database] (conditions x heel x frequency),
      // kept while the case's text outside [simulation] and the files it names are unchanged.
      if (cs.database) {
        stage = "hydrodynamic database";
        const std::string db = file("database.h5"), key_path = db + ".key";
        const std::string& key = stages_key;  // the case outside [simulation] and its files
        std::string old_key;
        {
          std::ifstream in(key_path);
          std::getline(in, old_key);
        }
        if (fs::exists(db) && old_key == key) {
          std::fprintf(stderr, "breach run: database %s is current (the case outside [simulation] and its files unchanged, %s): kept\n", db.c_str(), key.c_str());
        } else {
          std::error_code ec;
          fs::remove(key_path, ec);
          const int rc = BuildCaseDatabase(case_path, db, true);
          if (rc != kExitOk) throw core::NumericalError("the database build stopped (exit " + std::to_string(rc) + "); rerun to continue it");
          core::WriteFileAtomically(key_path, [&](std::ostream& o) { o << key << "\n"; });
        }
        for (const auto& f : PlotCaseDatabase(db, file("database"))) summary.pictures.push_back(f);
        summary.database = db;
        // What the file says of itself, in the report's warnings: frequencies failing their sanity
        // checks and K(t) that does not rebuild A and B within 2 % (Ogilvie's relations).
        const database::DatabaseSummary ds = database::ReadDatabaseSummary(db);
        for (std::size_t c = 0, k = 0; c < ds.axes.conditions.size(); ++c)
          for (std::size_t h = 0; h < ds.axes.heel_rad.size(); ++h, ++k) {
            const std::string where = "database, " + ds.axes.conditions[c] + " at " + core::FormatNumber(core::RadToDeg(ds.axes.heel_rad[h])) + " deg: ";
            if (k < ds.sanity_failures.size() && ds.sanity_failures[k] > 0.0)
              warnings.push_back(where + core::FormatNumber(ds.sanity_failures[k]) + " of " + std::to_string(ds.axes.omega_rad_s.size()) +
                                 " frequencies fail their sanity checks (breach db info)");
            if (k < ds.irf_added_mass_error.size() && (ds.irf_added_mass_error[k] > 0.02 || ds.irf_damping_error[k] > 0.02))
              warnings.push_back(where + "K(t) and A(inf) rebuild A within " + core::FormatNumber(100.0 * ds.irf_added_mass_error[k]) + " % and B within " +
                                 core::FormatNumber(100.0 * ds.irf_damping_error[k]) +
                                 " % of their peaks (2 % wanted): the frequency list ends where B is not yet small, or K(t) is cut too early");
          }
      }

      if (!intact.gz.criteria.imo_pass) warnings.push_back("the intact GZ curve does not meet the IMO IS Code 2008 criteria");
      if (damage && damage->survival.s < 1.0) warnings.push_back("SOLAS s-factor below 1: " + std::to_string(damage->survival.s));
      check_passed = check.passed();
      // The record of these stages for the next run (a change inside [simulation] alone then
      // reruns only the time domain).
      nlohmann::json rec;
      rec["key"] = stages_key;
      rec["program"] = ProgramIdentity();
      rec["summary"] = report::SummaryJson(summary);
      rec["run"] = report::RunJson(summary);
      rec["pictures"] = summary.pictures;
      for (const auto& [name, member] : kStagePaths) rec["files"][name] = summary.*member;
      rec["resonance"] = summary.resonance;
      rec["warnings"] = warnings;
      rec["written"] = written;
      rec["check_passed"] = check_passed;
      if (intact_sweep) rec["intact_sweep"] = SweepTablesJson(intact_headings, *intact_sweep);
      rec["outputs"] = nlohmann::json::array();
      for (const auto& f : written)
        if (std::error_code ec; fs::exists(f, ec)) rec["outputs"].push_back({{"path", f}, {"bytes", fs::file_size(f, ec)}});
      core::WriteFileAtomically((fs::path(out_dir) / kStagesFile).string(), [&](std::ostream& o) { o << rec.dump() << "\n"; });
    }
    // 6. The time domain: the case's [simulation] (the bundled case: the damage opening in beam
    // waves), rigid-lump flooding, radiation and diffraction from the intact sweep above unless the
    // case names a database; until capsize or the end time.
    std::optional<loading::SimulationCase> sim;
    std::optional<runtime::SimulationResult> sim_result;
    if (cs.simulation) {
      stage = "time-domain simulation";
      sim.emplace(loading::PrepareSimulation(st));
      if (intact_sweep && sim->spec.database.empty()) loading::UseBemSweep(*sim, intact_headings, *intact_sweep, "the intact sweep (bem.h5)");
      sim->setup.stop_at_capsize = true;
      core::Progress progress("time-domain simulation", 1000);
      sim->setup.on_step = [&](double, double f) { progress.Update(static_cast<std::size_t>(f * 1000.0)); };
      sim_result = runtime::Simulate(sim->setup);
      progress.Finish();
      if (sim_result->reason.find("outside the database's heels") != std::string::npos) warnings.push_back("time domain: " + sim_result->reason);
      for (const auto& e : sim_result->floodwater_events) warnings.push_back("time domain: floodwater model switched at " + e);
      loading::WriteSimulationH5(file("simulation.h5"), *sim, *sim_result);
      loading::WriteSimulationCsv(file("simulation.csv"), *sim, *sim_result);
      const std::string png = file("simulation.png");
      report::PlotSimulation(png, *sim, *sim_result);
      summary.pictures.push_back(png);
      summary.simulation = SimulationJson(*sim, *sim_result);
      summary.simulation_file = (fs::path(out_dir) / "simulation.h5").string();
      sim->setup.on_step = nullptr;  // the progress line above is gone
    }

    // 6b. The TTC map: the same model in the case's sea swept in height and period around it
    // ([simulation] ttc_map_*), until capsize or the duration; seeds for an irregular sea.
    if (sim && sim->spec.ttc_map) {
      const core::SimulationSpec& sp = sim->spec;
      const bool irregular = sp.wave == "irregular";
      auto around = [](const std::vector<double>& given, double value, std::initializer_list<double> factors) {
        if (!given.empty()) return given;
        std::vector<double> out;
        for (double f : factors) out.push_back(f * value);
        return out;
      };
      const std::vector<double> heights = irregular ? around(sp.ttc_map_hs_m, sp.hs_m, {0.5, 1.0, 1.5, 2.0})
                                                    : around(sp.ttc_map_amplitudes_m, sp.wave_amplitude_m, {0.5, 1.0, 1.5, 2.0});
      const std::vector<double> periods = irregular ? around(sp.ttc_map_tp_s, sp.tp_s, {0.8, 1.0, 1.2}) : around(sp.ttc_map_periods_s, sp.wave_period_s, {0.8, 1.0, 1.2});
      if (!irregular && !(sp.wave_amplitude_m > 0.0) && sp.ttc_map_amplitudes_m.empty()) {
        warnings.push_back("TTC map: not drawn, the case's sea is calm (give [simulation] ttc_map_amplitudes_m, or ttc_map = false)");
      } else {
        stage = "TTC map";
        const std::vector<std::pair<std::string, std::vector<double>>> axes{{irregular ? "hs" : "amplitude", heights}, {irregular ? "tp" : "period", periods}};
        const std::size_t seeds = irregular ? (sp.ttc_map_seeds > 0 ? sp.ttc_map_seeds : 3) : 1;
        std::vector<TtcRun> runs;
        std::vector<std::size_t> all;
        for (std::size_t i = 0; i < heights.size(); ++i)
          for (std::size_t j = 0; j < periods.size(); ++j)
            for (std::size_t k = 0; k < seeds; ++k) all.push_back(runs.size()), runs.push_back({i, j, k, "", -1.0});
        core::Progress progress("TTC map", runs.size());
        const std::string failed = RunTtcCells(*sim, {}, axes, sp.seed, runs, all, omp_get_max_threads(), progress);
        if (!failed.empty()) throw core::NumericalError("a run of the TTC map failed: " + failed);
        const TtcMap map = TabulateTtc(axes, runs, sim->setup.t_end_s);
        const std::string png = file("ttc-map.png");
        PlotTtcMap(png, *sim, map);
        summary.pictures.push_back(png);
        WriteTtcCsv(file("ttc-map.csv"), "breach run's TTC map of " + case_path, map, runs, sp.seed);
        summary.ttc_map = {{"axes", {axes[0].first, axes[1].first}}, {axes[0].first, heights}, {axes[1].first, periods}, {"seeds", seeds},
                           {"duration_s", sim->setup.t_end_s}, {"cells", map.cells}};
      }
    }

    stage = "report";
    // 7. The documents: the key figures (summary.json) and the report (report.html, the pictures
    // embedded).
    write_documents();
    if (a.json)
      PrintJson(report::RunJson(summary));
    else
      report::PrintRun(summary);
    if (!a.json && sim) {
      std::printf("\n");
      PrintSimulationSetup(*sim);
      PrintSimulationResult(*sim, *sim_result);
      std::printf("  time series: %s (HDF5), simulation.csv, simulation.png\n", summary.simulation_file.c_str());
    }
    const int status = check_passed ? kExitOk : kExitCheckFailed;
    // The record of this finished run: a rerun with nothing changed recomputes nothing.
    nlohmann::json record;
    record["fingerprint"] = fingerprint;
    record["status"] = status;
    record["case"] = case_path;
    record["program"] = ProgramIdentity();
    {
      const std::time_t now = std::time(nullptr);
      char when[32];
      std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
      record["finished"] = when;
    }
    record["json"] = report::RunJson(summary);  // what --json printed, printed again by a rerun that recomputes nothing
    record["outputs"] = nlohmann::json::array();
    std::vector<std::string> outputs = written;
    std::sort(outputs.begin(), outputs.end());
    outputs.erase(std::unique(outputs.begin(), outputs.end()), outputs.end());
    for (const auto& f : outputs) {
      std::error_code ec;
      if (fs::exists(f, ec)) record["outputs"].push_back({{"path", f}, {"bytes", fs::file_size(f, ec)}});
    }
    core::WriteFileAtomically((fs::path(out_dir) / kFingerprintFile).string(), [&](std::ostream& o) { o << record.dump(2) << "\n"; });
    return status;
  } catch (const std::exception& e) {
    if (stage != "report") {
      summary.failed_stage = stage;
      summary.failed_error = e.what();
      try {
        write_documents();
      } catch (const std::exception& again) {
        std::fprintf(stderr, "breach run: the report of the failed run could not be written either: %s\n", again.what());
      }
    }
    throw;
  }
}

}  // namespace

void AddRunCommand(CLI::App& app, Runner* run) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* r = app.add_subcommand("run", "Run the main job on a case (default: the bundled damaged ro-ro case)");
  r->add_option("case", args->case_path, "Case file (.toml); default data/cases/roro-demo/case.toml");
  r->add_option("-o,--output-dir", args->out_dir, "Folder for pictures and files (default breach-out/<ship name>)");
  r->add_flag("--json", args->json, "Print one JSON object on stdout");
  r->add_flag("--force", args->force, "Rerun every stage even when nothing changed since the last run in the output folder");
  r->callback([run, args] { *run = [args] { return Run(*args); }; });
}

}  // namespace breach::app
