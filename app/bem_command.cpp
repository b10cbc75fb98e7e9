// `breach bem CASE|MESH --omega LIST|RANGE --heading LIST [--lid auto|none] [--formulation potential|source]
// [--json] [-o result.json|result.h5] [--time-limit S] [--restart]`: radiation and diffraction at each
// frequency, the zero- and infinite-frequency added mass, (for a case, which gives the mass) motion
// RAOs; with -o a checkpoint of the sweep that an interrupted run resumes (bem_checkpoint.h).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "breach/bem/limits.h"
#include "breach/bem/solver.h"
#include "breach/core/atomic_file.h"
#include "breach/core/error.h"
#include "breach/core/progress.h"
#include "breach/core/units.h"
#include "breach/database/hdf5.h"
#include "breach/hrm/lid.h"
#include "breach/meshtool/hydrostatics.h"
#include "breach/meshtool/io.h"
#include "bem_checkpoint.h"
#include "bem_plots.h"
#include "commands.h"
#include "stability.h"

namespace breach::app {
namespace {

using core::InputError;
using core::Vec3;
using bem::Complex;

struct BemArgs {
  std::string input, omega, heading = "0", lid, output, field, formulation = "potential", plot;
  std::optional<double> depth, time_limit_s;
  bool json = false, quiet = false, no_symmetry = false, restart = false, accept_gaps = false;
  bool table = true;  // print the summary table on stdout (not from breach run)
};

using Segment = std::array<Vec3, 2>;

// The part of the waterline on the side coordinate[axis] >= 0, closed along the plane: kept pieces
// whose ends on the plane occur an odd number of times are where the loop crosses it; sorted along
// the plane, consecutive pairs bound the inside (even-odd) and are joined by closing segments.
std::vector<Segment> ClipToHalf(const std::vector<Segment>& segs, int axis, double tol) {
  std::vector<Segment> out;
  std::vector<Vec3> ends;
  for (Segment s : segs) {
    for (auto& p : s)
      if (std::abs(p[axis]) <= tol) p[axis] = 0.0;
    const double a = s[0][axis], b = s[1][axis];
    if (a < 0.0 && b < 0.0) continue;
    if (a < 0.0 || b < 0.0) {
      const double t = a / (a - b);
      Vec3 c = s[0] + t * (s[1] - s[0]);
      c[axis] = 0.0;
      if (a < 0.0) s[0] = c;
      else s[1] = c;
    }
    if (a == 0.0 && b == 0.0) continue;  // along the plane: the closing segments replace it
    out.push_back(s);
    for (const auto& p : s)
      if (p[axis] == 0.0) ends.push_back(p);
  }
  const int other = 1 - axis;
  std::sort(ends.begin(), ends.end(), [&](const Vec3& p, const Vec3& q) { return p[other] < q[other]; });
  std::vector<Vec3> crossing;
  for (std::size_t i = 0; i < ends.size();) {
    std::size_t j = i;
    while (j < ends.size() && std::abs(ends[j][other] - ends[i][other]) <= tol) ++j;
    if ((j - i) % 2 == 1) crossing.push_back(ends[i]);
    i = j;
  }
  for (std::size_t i = 0; i + 1 < crossing.size(); i += 2) out.push_back({crossing[i], crossing[i + 1]});
  return out;
}

// The lid: the waterplane inside the waterline, triangulated (hrm's constrained Delaunay) with a
// coarse interior grid. On a body mirrored in y = 0 and/or x = 0 only the
// fundamental part is triangulated and then mirrored, so that the lid keeps the symmetry the
// solver exploits.
core::Mesh AutoLid(const meshtool::WettedSurface& wet, bool mirror_x, bool mirror_y) {
  double area = 0.0, extent = 0.0;
  for (std::size_t i = 0; i < wet.mesh.num_panels(); ++i) area += wet.mesh.Geometry(i).area;
  for (const auto& v : wet.mesh.vertices) extent = std::max(extent, v.norm());
  double seg = 0.0;
  for (const auto& sg : wet.waterline) seg += (sg[1] - sg[0]).norm();
  seg /= static_cast<double>(std::max<std::size_t>(1, wet.waterline.size()));
  // Twice the larger of the waterline spacing and the hull's mean panel size: the lid only has
  // to suppress the interior modes, it carries no physical unknown.
  const double spacing = 2.0 * std::max(seg, std::sqrt(area / static_cast<double>(std::max<std::size_t>(1, wet.mesh.num_panels()))));
  const double tol = 1e-7 * std::max(extent, 1.0);
  std::vector<Segment> segs = wet.waterline;
  if (mirror_y) segs = ClipToHalf(segs, 1, tol);
  if (mirror_x) segs = ClipToHalf(segs, 0, tol);
  core::Mesh lid = hrm::TriangulateWaterplane(segs, meshtool::FloatingPosition{}, Vec3::Zero(), spacing);
  auto mirror = [](const core::Mesh& m, int axis) {
    core::Mesh out = m;
    for (auto& v : out.vertices) v[axis] = -v[axis];
    for (auto& p : out.panels) std::reverse(p.v.begin(), p.v.begin() + p.size());
    return out;
  };
  if (mirror_x) lid.Append(mirror(lid, 0));
  if (mirror_y) lid.Append(mirror(lid, 1));
  return lid;
}

// "a,b,c" or "start:stop:count" (count values, both ends included).
std::vector<double> ParseList(const std::string& text, const std::string& option) {
  std::vector<double> out;
  auto number = [&](const std::string& s) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(s, &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || used != s.size() || !std::isfinite(v))
      throw InputError(option + ": expected a number, found '" + s + "' in '" + text + "'");
    return v;
  };
  if (text.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream ss(text);
    for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
    if (parts.size() != 3) throw InputError(option + ": expected start:stop:count, found '" + text + "'");
    const double a = number(parts[0]), b = number(parts[1]), c = number(parts[2]);
    if (!(c >= 1) || c != std::floor(c) || c > 100000) throw InputError(option + ": the count must be a positive integer, found '" + parts[2] + "'");
    const int n = static_cast<int>(c);
    for (int i = 0; i < n; ++i) out.push_back(n == 1 ? a : a + (b - a) * i / (n - 1));
  } else {
    std::stringstream ss(text);
    for (std::string p; std::getline(ss, p, ',');) out.push_back(number(p));
  }
  if (out.empty()) throw InputError(option + ": the list is empty");
  return out;
}

nlohmann::json Matrix(const bem::Matrix6d& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int k = 0; k < 6; ++k) row.push_back(m(i, k));
    j.push_back(row);
  }
  return j;
}

nlohmann::json ComplexColumns(const bem::Matrix6Xcd& m) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index h = 0; h < m.cols(); ++h) {
    nlohmann::json col = nlohmann::json::array();
    for (int i = 0; i < 6; ++i) col.push_back({m(i, h).real(), m(i, h).imag()});
    j.push_back(col);
  }
  return j;
}

// FNV-1a over the panels' vertex coordinates (bytes) and indices: the geometry a checkpoint's
// numbers belong to.
std::string GeometryHash(const core::Mesh& body, const core::Mesh& lid) {
  std::uint64_t h = 1469598103934665603ULL;
  auto add = [&](const void* data, std::size_t size) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) h = (h ^ b[i]) * 1099511628211ULL;
  };
  for (const core::Mesh* m : {&body, &lid}) {
    const std::size_t n = m->num_panels();
    add(&n, sizeof n);
    for (const auto& v : m->vertices) add(v.data(), 3 * sizeof(double));
    for (const auto& p : m->panels) add(p.v.data(), sizeof(p.v));
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

int RunBem(const BemArgs& a) {
  if (a.formulation != "potential" && a.formulation != "source")
    throw InputError("--formulation: expected 'potential' or 'source', found '" + a.formulation + "'");
  const bool source = a.formulation == "source";
  // The lid is automatic for the potential formulation; the source formulation has none.
  const std::string lid_mode = a.lid.empty() ? (source ? "none" : "auto") : a.lid;
  const bool lid_file = lid_mode != "auto" && lid_mode != "none";
  if (lid_file && !std::filesystem::exists(lid_mode))
    throw InputError("--lid: expected auto, none or a mesh file of lid panels, found '" + lid_mode + "' (no such file)");
  if (source && lid_mode == "auto")
    throw InputError("--lid auto: the source formulation has no irregular-frequency removal; use --lid none or the potential formulation");
  const std::vector<double> omegas = ParseList(a.omega, "--omega");
  for (double w : omegas)
    if (!(w > 0)) throw InputError("--omega: frequencies must be positive (rad/s), found " + std::to_string(w) +
                                   "; the zero- and infinite-frequency added mass are always reported");
  std::vector<double> headings;
  for (double d : ParseList(a.heading, "--heading")) headings.push_back(core::DegToRad(d));
  std::vector<Vec3> field;
  if (!a.field.empty()) {
    std::stringstream ss(a.field);
    std::string item;
    while (std::getline(ss, item, '/')) {
      const auto xyz = ParseList(item, "--field");
      if (xyz.size() != 3) throw InputError("--field: each point is x,y,z (three numbers), found '" + item + "'");
      field.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
    if (field.empty()) throw InputError("--field: no point given");
  }
  const std::string out_ext = a.output.empty() ? "" : meshtool::Extension(a.output);
  if (!a.output.empty() && out_ext != "json" && out_ext != "h5")
    throw InputError("-o: the result file must end in .json or .h5, found '" + a.output + "'", {a.output, 0, 0, -1});
  if (!a.plot.empty() && meshtool::Extension(a.plot) != "png")
    throw InputError("--plot: the picture must end in .png, found '" + a.plot + "'", {a.plot, 0, 0, -1});
  if (a.time_limit_s && a.output.empty())
    throw InputError("--time-limit: needs -o (the finished frequencies are kept in the checkpoint next to the result file)");
  if (a.time_limit_s && !(*a.time_limit_s >= 0.0))
    throw InputError("--time-limit: expected seconds >= 0, found " + std::to_string(*a.time_limit_s));
  const auto t_run = std::chrono::steady_clock::now();

  // The wetted surface in the earth-aligned frame with the waterplane at z = 0: a case at its
  // intact equilibrium, a mesh as it lies (its z = 0 is the waterplane).
  bem::BemOptions options;
  std::optional<bem::Matrix6d> mass, stiffness;
  Vec3 reference = Vec3::Zero();
  std::optional<double> water_depth = a.depth;
  meshtool::WettedSurface wet;
  const bool is_case = meshtool::Extension(a.input) == "toml";
  if (is_case) {
    StabilitySetup s = LoadStability(a.input);
    const core::Case& c = *s.case_file;
    options.rho_kg_m3 = c.environment.rho_kg_m3;
    options.gravity_m_s2 = c.environment.g_m_s2;
    if (!water_depth) water_depth = c.environment.water_depth_m;
    meshtool::FloatingPosition start;
    start.z_m = s.draft_guess_m;
    const auto eq = meshtool::SolveEquilibrium(s.hull, s.options, start);
    wet = meshtool::ExtractWettedSurface(s.hull, eq.position, s.options);
    reference = Vec3(0, 0, -wet.waterplane_z_earth_m);
    stiffness = eq.hydrostatics.stiffness;
    // Rigid-body mass matrix about the reference point (earth-aligned), radii of gyration about G.
    const double m = *s.options.mass_kg;
    const Vec3 g = eq.hydrostatics.cog_earth_m;
    const Vec3 k = c.ship.radii_of_gyration_m;
    bem::Matrix6d mm = bem::Matrix6d::Zero();
    mm.topLeftCorner<3, 3>() = m * core::Mat3::Identity();
    core::Mat3 sk;
    sk << 0, -g.z(), g.y(), g.z(), 0, -g.x(), -g.y(), g.x(), 0;
    mm.block<3, 3>(0, 3) = -m * sk;
    mm.block<3, 3>(3, 0) = m * sk;
    core::Mat3 ig = core::Mat3::Zero();
    ig.diagonal() << m * k.x() * k.x(), m * k.y() * k.y(), m * k.z() * k.z();
    mm.block<3, 3>(3, 3) = ig - m * sk * sk;
    mass = mm;
  } else {
    wet = meshtool::ExtractWettedSurface(LoadMeshOrCase(a.input), meshtool::FloatingPosition{}, meshtool::HydrostaticsOptions{});
  }
  if (water_depth) {
    if (!(*water_depth > 0.0) || !std::isfinite(*water_depth))
      throw InputError("bem: the water depth must be positive and finite, found " + std::to_string(*water_depth) + " m");
    options.depth_m = *water_depth;
  }
  options.headings_rad = headings;
  options.reference_point_m = reference;
  options.use_symmetry = !a.no_symmetry;
  options.accept_gaps = a.accept_gaps;
  options.formulation = source ? bem::Formulation::kSource : bem::Formulation::kPotential;
  if (wet.mesh.num_panels() == 0) throw InputError("bem: no panel of '" + a.input + "' lies below the waterplane z = 0");
  core::Mesh lid;
  if (lid_file) {
    // Supplied lid panels (e.g. HAMS's WaterplaneMesh.pnl): in the mesh's frame, so only with a mesh.
    if (is_case)
      throw InputError("--lid " + lid_mode + ": a supplied lid is for a mesh input; a case's hull is moved to its equilibrium, where --lid auto builds the lid");
    lid = meshtool::ReadMesh(lid_mode);
  } else if (lid_mode == "auto") {
    // The body's own symmetry (a solver on the wetted surface alone finds it).
    const std::string planes = bem::BemSolver(wet.mesh, options).symmetry();
    lid = AutoLid(wet, planes.find("x = 0") != std::string::npos, planes.find("y = 0") != std::string::npos);
  }
  const std::size_t n = wet.mesh.num_panels() + lid.num_panels();
  const double need_gb = static_cast<double>(bem::EstimateMemoryBytes(n, headings.size(), options.formulation)) / (1024.0 * 1024.0 * 1024.0);
  double avail_gb = 0.0;
  {
    std::ifstream mi("/proc/meminfo");
    std::string key;
    double kb;
    std::string unit;
    while (mi >> key >> kb >> unit)
      if (key == "MemAvailable:") avail_gb = kb / (1024.0 * 1024.0);
  }
  std::fprintf(stderr, "bem: %zu body panels + %zu lid panels, %zu frequenc%s, %zu heading%s; memory estimate %.2f GiB (available %.1f GiB)\n",
               wet.mesh.num_panels(), lid.num_panels(), omegas.size(), omegas.size() == 1 ? "y" : "ies", headings.size(),
               headings.size() == 1 ? "" : "s", need_gb, avail_gb);
  if (avail_gb > 0 && need_gb > 0.9 * avail_gb)
    throw InputError("bem: the influence matrix needs " + std::to_string(need_gb) + " GiB but only " + std::to_string(avail_gb) +
                     " GiB are available: coarsen the mesh");

  options.keep_potentials = !field.empty();
  bem::BemSolver solver(wet.mesh, options, lid);
  if (!solver.mesh_note().empty()) std::fprintf(stderr, "bem: note: %s\n", solver.mesh_note().c_str());
  solver.CheckFieldPoints(field);
  std::fprintf(stderr, "bem: symmetry planes: %s%s\n", solver.symmetry().c_str(),
               solver.symmetry() != "none" ? ""
               : source                      ? " (the source formulation solves the whole body)"
                                             : " (the wetted surface or the lid is not mirrored panel by panel)");
  // Everything that decides the numbers except the frequency list: a checkpoint of another run is
  // refused (docs/formats.md).
  std::optional<BemCheckpoint> checkpoint;
  if (!a.output.empty()) {
    nlohmann::json key;
    key["program"] = std::string("breach ") + BREACH_VERSION;
    key["geometry"] = GeometryHash(wet.mesh, lid);
    key["panels"] = wet.mesh.num_panels();
    key["lid_panels"] = lid.num_panels();
    key["rho_kg_m3"] = options.rho_kg_m3;
    key["g_m_s2"] = options.gravity_m_s2;
    key["depth_m"] = water_depth ? nlohmann::json(*water_depth) : nlohmann::json();
    key["reference_point_m"] = {reference.x(), reference.y(), reference.z()};
    key["headings_rad"] = headings;
    nlohmann::json fp = nlohmann::json::array();
    for (const auto& p : field) fp.push_back({p.x(), p.y(), p.z()});
    key["field_points_m"] = fp;
    key["symmetry_planes"] = solver.symmetry();
    key["formulation"] = a.formulation;
    key["mass_matrix"] = mass ? nlohmann::json(std::vector<double>(mass->data(), mass->data() + 36)) : nlohmann::json();
    key["hydrostatic_stiffness"] = stiffness ? nlohmann::json(std::vector<double>(stiffness->data(), stiffness->data() + 36)) : nlohmann::json();
    checkpoint.emplace(a.output + ".checkpoint", key, a.restart);
    if (checkpoint->loaded_frequencies() > 0 || checkpoint->has_limits())
      std::fprintf(stderr, "bem: resuming from %s (%zu frequenc%s finished%s)\n", checkpoint->path().c_str(), checkpoint->loaded_frequencies(),
                   checkpoint->loaded_frequencies() == 1 ? "y" : "ies", checkpoint->has_limits() ? ", frequency limits" : "");
  }
  nlohmann::json j;
  j["input"] = a.input;
  j["conventions"] = "SI; e^{+i omega t}; DOF surge, sway, heave, roll, pitch, yaw about reference_point_m (earth-aligned, waterplane z = 0); "
                     "excitation per metre of wave amplitude, complex [re, im]; heading from +x towards +y";
  j["rho_kg_m3"] = options.rho_kg_m3;
  j["g_m_s2"] = options.gravity_m_s2;
  j["reference_point_m"] = {reference.x(), reference.y(), reference.z()};
  if (water_depth) j["depth_m"] = *water_depth;
  else j["depth_m"] = nullptr;  // infinite depth
  j["panels"] = wet.mesh.num_panels();
  j["lid_panels"] = lid.num_panels();
  j["symmetry_planes"] = solver.symmetry();
  j["formulation"] = a.formulation;
  nlohmann::json hd = nlohmann::json::array();
  for (double h : headings) hd.push_back(core::RadToDeg(h));
  j["headings_deg"] = hd;
  bem::LimitOptions lo;
  lo.rho_kg_m3 = options.rho_kg_m3;
  lo.depth_m = options.depth_m;
  lo.reference_point_m = reference;
  lo.use_symmetry = !a.no_symmetry;
  bem::Matrix6d a_zero, a_inf;
  if (checkpoint && checkpoint->has_limits()) {
    a_zero = checkpoint->zero_frequency();
    a_inf = checkpoint->infinite_frequency();
  } else {
    if (!a.quiet) std::fprintf(stderr, "bem: added mass at zero and infinite frequency (two real systems of %zu unknowns)...\n", wet.mesh.num_panels());
    const auto t_limits = std::chrono::steady_clock::now();
    a_zero = bem::AddedMassLimit(wet.mesh, bem::FrequencyLimit::kZero, lo);
    a_inf = bem::AddedMassLimit(wet.mesh, bem::FrequencyLimit::kInfinite, lo);
    if (!a.quiet)
      std::fprintf(stderr, "bem: added mass at zero and infinite frequency in %.1f s\n",
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t_limits).count());
    if (checkpoint) checkpoint->SetLimits(a_zero, a_inf);
  }
  j["added_mass_zero_frequency"] = Matrix(a_zero);
  j["added_mass_infinite_frequency"] = Matrix(a_inf);
  if (stiffness) j["hydrostatic_stiffness"] = Matrix(*stiffness);
  if (mass) j["mass_matrix"] = Matrix(*mass);
  nlohmann::json freqs = nlohmann::json::array();
  std::size_t to_solve = 0;
  for (double w : omegas) to_solve += (checkpoint && checkpoint->Find(w)) ? 0 : 1;
  core::Progress progress("bem: frequency", to_solve, a.quiet);
  std::size_t solved = 0;
  std::vector<bem::FrequencyResult> results;
  std::vector<bem::Matrix6Xcd> raos;
  std::vector<BemFieldResult> fields;
  for (std::size_t i = 0; i < omegas.size(); ++i) {
    const BemFrequencyRecord* stored = checkpoint ? checkpoint->Find(omegas[i]) : nullptr;
    BemFrequencyRecord rec;
    if (stored) {
      rec = *stored;
    } else {
      rec.result = solver.Solve(omegas[i]);
      const auto& r = rec.result;
      if (mass && stiffness) rec.rao = bem::MotionRao(r.omega_rad_s, *mass, r.added_mass, r.damping, *stiffness, r.excitation);
      if (!field.empty()) {
        // Field points: pressure and elevation (points x headings), the body held fixed (incident +
        // scattered) and, with a mass matrix, free in its RAO motions (plus radiation).
        const auto fp = solver.Field(r, field);
        const Complex iw(0.0, r.omega_rad_s);
        BemFieldResult fr;
        const Eigen::MatrixXcd fixed = fp.incident + fp.scattered;
        fr.p_fixed = -iw * options.rho_kg_m3 * fixed;
        fr.eta_fixed = -iw / options.gravity_m_s2 * fixed;
        if (rec.rao) {
          // Radiation potentials are per unit velocity: the motion xi radiates i omega xi phi_j.
          const Eigen::MatrixXcd free = fixed + fp.radiation * (iw * *rec.rao);
          fr.p_free = -iw * options.rho_kg_m3 * free;
          fr.eta_free = -iw / options.gravity_m_s2 * free;
        }
        rec.field = std::move(fr);
      }
      rec.result.potentials.resize(0, 0);
      if (checkpoint) checkpoint->Add(rec);
      progress.Update(++solved);
    }
    const auto& r = rec.result;
    results.push_back(r);
    if (rec.rao) raos.push_back(*rec.rao);
    nlohmann::json f;
    f["omega_rad_s"] = r.omega_rad_s;
    f["wavenumber_per_m"] = r.wavenumber_per_m;
    f["added_mass"] = Matrix(r.added_mass);
    f["damping"] = Matrix(r.damping);
    f["excitation"] = ComplexColumns(r.excitation);
    f["froude_krylov"] = ComplexColumns(r.froude_krylov);
    f["diffraction"] = ComplexColumns(r.diffraction);
    f["haskind"] = ComplexColumns(r.haskind);
    if (rec.rao) f["rao"] = ComplexColumns(*rec.rao);
    if (rec.field) {
      const BemFieldResult& fr = *rec.field;
      nlohmann::json pts = nlohmann::json::array();
      auto row = [](const Eigen::MatrixXcd& m, Eigen::Index i) {
        nlohmann::json out = nlohmann::json::array();
        for (Eigen::Index h = 0; h < m.cols(); ++h) out.push_back({m(i, h).real(), m(i, h).imag()});
        return out;
      };
      for (std::size_t p = 0; p < field.size(); ++p) {
        const auto ii = static_cast<Eigen::Index>(p);
        nlohmann::json q;
        q["point_m"] = {field[p].x(), field[p].y(), field[p].z()};
        q["pressure_fixed"] = row(fr.p_fixed, ii);
        if (fr.p_free.size()) q["pressure_free"] = row(fr.p_free, ii);
        if (std::abs(field[p].z()) < 1e-9) {
          q["elevation_fixed"] = row(fr.eta_fixed, ii);
          if (fr.eta_free.size()) q["elevation_free"] = row(fr.eta_free, ii);
        }
        pts.push_back(q);
      }
      f["field_points"] = pts;
      fields.push_back(std::move(*rec.field));
    }
    f["rcond"] = r.rcond;
    f["seconds"] = {{"assembly", r.assembly_s}, {"factor", r.factor_s}, {"solve", r.solve_s}};
    f["from_checkpoint"] = stored != nullptr;
    freqs.push_back(f);
    if (!stored && a.time_limit_s && solved < to_solve &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_run).count() >= *a.time_limit_s) {
      std::fprintf(stderr,
                   "bem: stopped by --time-limit %g s with %zu of %zu frequencies solved; %s holds them: rerun the same command to continue\n",
                   *a.time_limit_s, omegas.size() - (to_solve - solved), omegas.size(), checkpoint->path().c_str());
      return kExitIncomplete;
    }
  }
  progress.Finish();
  j["frequencies"] = freqs;
  if (out_ext == "json") core::WriteFileAtomically(a.output, [&](std::ostream& os) { os << j.dump(1) << "\n"; });
  if (out_ext == "h5") {
    // Arrays in C order: [frequency][row][column] and [frequency][dof][heading]; complex values
    // as separate re and im datasets (docs/formats.md).
    database::H5Writer h5(a.output);
    const auto nw = static_cast<std::uint64_t>(results.size()), nh = static_cast<std::uint64_t>(headings.size());
    std::vector<double> w, k;
    for (const auto& r : results) {
      w.push_back(r.omega_rad_s);
      k.push_back(r.wavenumber_per_m);
    }
    h5.Dataset("omega_rad_s", {nw}, w, "rad/s");
    h5.Dataset("wavenumber_per_m", {nw}, k, "1/m");
    h5.Dataset("heading_rad", {nh}, headings, "rad");
    auto mat = [](const bem::Matrix6d& m, std::vector<double>& out) {
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c) out.push_back(m(r, c));
    };
    std::vector<double> am, bd;
    for (const auto& r : results) {
      mat(r.added_mass, am);
      mat(r.damping, bd);
    }
    const char* mass_units = "kg, kg m, kg m^2 (by DOF pair)";
    h5.Dataset("added_mass", {nw, 6, 6}, am, mass_units);
    h5.Dataset("damping", {nw, 6, 6}, bd, "kg/s, kg m/s, kg m^2/s (by DOF pair)");
    std::vector<double> a0, ai;
    mat(a_zero, a0);
    mat(a_inf, ai);
    h5.Dataset("added_mass_zero_frequency", {6, 6}, a0, mass_units);
    h5.Dataset("added_mass_infinite_frequency", {6, 6}, ai, mass_units);
    auto complex_set = [&](const std::string& name, const std::function<const bem::Matrix6Xcd&(std::size_t)>& get, std::size_t count, const std::string& units) {
      std::vector<double> re, im;
      for (std::size_t f = 0; f < count; ++f) {
        const auto& m = get(f);
        for (int d = 0; d < 6; ++d)
          for (Eigen::Index h = 0; h < m.cols(); ++h) {
            re.push_back(m(d, h).real());
            im.push_back(m(d, h).imag());
          }
      }
      h5.Dataset(name + "/re", {static_cast<std::uint64_t>(count), 6, nh}, re, units);
      h5.Dataset(name + "/im", {static_cast<std::uint64_t>(count), 6, nh}, im, units);
    };
    const std::string force_units = "N/m, N m/m (per metre of wave amplitude)";
    complex_set("excitation", [&](std::size_t f) -> const bem::Matrix6Xcd& { return results[f].excitation; }, results.size(), force_units);
    complex_set("froude_krylov", [&](std::size_t f) -> const bem::Matrix6Xcd& { return results[f].froude_krylov; }, results.size(), force_units);
    complex_set("diffraction", [&](std::size_t f) -> const bem::Matrix6Xcd& { return results[f].diffraction; }, results.size(), force_units);
    complex_set("haskind", [&](std::size_t f) -> const bem::Matrix6Xcd& { return results[f].haskind; }, results.size(), force_units);
    if (!raos.empty()) complex_set("rao", [&](std::size_t f) -> const bem::Matrix6Xcd& { return raos[f]; }, raos.size(), "m/m, rad/m");
    if (mass) {
      std::vector<double> mm;
      mat(*mass, mm);
      h5.Dataset("mass_matrix", {6, 6}, mm, mass_units);
    }
    if (stiffness) {
      std::vector<double> cc;
      mat(*stiffness, cc);
      h5.Dataset("hydrostatic_stiffness", {6, 6}, cc, "N/m, N, N m (by DOF pair)");
    }
    if (!fields.empty()) {
      std::vector<double> pts;
      for (const auto& p : field) pts.insert(pts.end(), {p.x(), p.y(), p.z()});
      h5.Dataset("field/point_m", {static_cast<std::uint64_t>(field.size()), 3}, pts, "m");
      auto put = [&](const std::string& name, Eigen::MatrixXcd BemFieldResult::*member, const std::string& units) {
        std::vector<double> re, im;
        for (const auto& fr : fields)
          for (Eigen::Index i = 0; i < (fr.*member).rows(); ++i)
            for (Eigen::Index h = 0; h < (fr.*member).cols(); ++h) {
              re.push_back((fr.*member)(i, h).real());
              im.push_back((fr.*member)(i, h).imag());
            }
        if (re.empty()) return;
        h5.Dataset("field/" + name + "/re", {nw, static_cast<std::uint64_t>(field.size()), nh}, re, units);
        h5.Dataset("field/" + name + "/im", {nw, static_cast<std::uint64_t>(field.size()), nh}, im, units);
      };
      put("pressure_fixed", &BemFieldResult::p_fixed, "Pa/m");
      put("pressure_free", &BemFieldResult::p_free, "Pa/m");
      put("elevation_fixed", &BemFieldResult::eta_fixed, "m/m (meaningful on z = 0)");
      put("elevation_free", &BemFieldResult::eta_free, "m/m (meaningful on z = 0)");
    }
    h5.Attribute("/", "conventions", j["conventions"].get<std::string>());
    h5.Attribute("/", "input", a.input);
    h5.Attribute("/", "program", std::string("breach bem ") + BREACH_VERSION);
    h5.Attribute("/", "rho_kg_m3", options.rho_kg_m3);
    h5.Attribute("/", "g_m_s2", options.gravity_m_s2);
    h5.Attribute("/", "water_depth_m", options.depth_m);  // inf: deep water
    h5.Attribute("/", "reference_point_x_m", reference.x());
    h5.Attribute("/", "reference_point_y_m", reference.y());
    h5.Attribute("/", "reference_point_z_m", reference.z());
    h5.Attribute("/", "panels", static_cast<double>(wet.mesh.num_panels()));
    h5.Attribute("/", "lid_panels", static_cast<double>(lid.num_panels()));
    h5.Attribute("/", "symmetry_planes", solver.symmetry());
    h5.Attribute("/", "formulation", a.formulation);
    h5.Commit();
  }
  if (checkpoint) checkpoint->Remove();  // the results are written
  if (!a.plot.empty()) {
    // The title: the input's name (a case's folder when the file is the usual case.toml).
    const std::filesystem::path in(a.input);
    std::string title = in.stem().string();
    if (title == "case" && in.has_parent_path()) title = std::filesystem::absolute(in).parent_path().filename().string();
    const std::string rao_png = PlotBem(a.plot, title, results, raos, a_inf, headings.front());
    std::fprintf(stderr, "bem: picture %s%s%s\n", a.plot.c_str(), rao_png.empty() ? "" : ", ", rao_png.c_str());
  }
  if (a.json) {
    PrintJson(j);
  } else if (a.table) {
    std::printf("%s: %zu panels (+%zu lid), reference point (%.3f, %.3f, %.3f) m\n", a.input.c_str(), wet.mesh.num_panels(), lid.num_panels(),
                reference.x(), reference.y(), reference.z());
    std::printf("%10s %12s %12s %12s %12s %12s %12s\n", "omega", "A11", "A33", "A55", "B11", "B33", "B55");
    for (const auto& f : freqs)
      std::printf("%10.4f %12.5g %12.5g %12.5g %12.5g %12.5g %12.5g\n", f["omega_rad_s"].get<double>(), f["added_mass"][0][0].get<double>(),
                  f["added_mass"][2][2].get<double>(), f["added_mass"][4][4].get<double>(), f["damping"][0][0].get<double>(),
                  f["damping"][2][2].get<double>(), f["damping"][4][4].get<double>());
  }
  return kExitOk;
}

}  // namespace

void RunBemSweep(const BemSweep& sweep) {
  BemArgs a;
  a.input = sweep.input;
  auto join = [](const std::vector<double>& v) {
    std::string out;
    char buf[32];
    for (double x : v) {
      std::snprintf(buf, sizeof buf, "%.17g", x);
      out += (out.empty() ? "" : ",") + std::string(buf);
    }
    return out;
  };
  a.omega = join(sweep.omega_rad_s);
  a.heading = sweep.headings_deg.empty() ? "0" : join(sweep.headings_deg);
  a.lid = sweep.lid;
  a.output = sweep.output;
  a.plot = sweep.plot;
  a.table = false;
  RunBem(a);
}

void AddBemCommand(CLI::App& app, Runner* run) {
  auto args = std::make_shared<BemArgs>();
  auto* c = app.add_subcommand("bem", "Radiation and diffraction (infinite or finite depth): added mass, damping, excitation, RAOs");
  c->add_option("input", args->input, "Case file (.toml: equilibrium, mass, RAOs) or mesh (wetted surface or closed hull, waterplane z = 0)")->required();
  c->add_option("--omega", args->omega, "Frequencies in rad/s: a,b,c or start:stop:count")->required();
  c->add_option("--heading", args->heading, "Wave headings in degrees (from +x towards +y): a,b,c or start:stop:count");
  c->add_option("--depth", args->depth, "Water depth in m below the waterplane (default: the case's environment.water_depth_m, else infinite)");
  c->add_option("--lid", args->lid,
                "Irregular-frequency removal: auto (lid on the waterplane; the default), none (the default with --formulation source) or a mesh file of lid panels on z = 0 (with a mesh input)");
  c->add_flag("--accept-gaps", args->accept_gaps,
              "Solve a wetted surface with gaps below the waterline as meshed (some peer codes' meshes have them where members meet) instead of refusing it");
  c->add_option("--formulation", args->formulation,
                "potential (default: Green's identity, second order, lid and symmetry) or source (source strengths, first order, as NEMOH/HydroStar: for comparisons on their meshes)");
  c->add_option("-o,--output", args->output, "Write the results to this file (.json or .h5)");
  c->add_option("--plot", args->plot,
                "Picture of the coefficients against frequency (.png: added mass, damping, exciting force); for a case also the RAOs (<stem>-rao.png)");
  c->add_option("--field", args->field,
                "Field points 'x,y,z/x,y,z/...' (m, earth-aligned, waterplane z = 0): pressure and, on z = 0, elevation RAOs");
  c->add_flag("--json", args->json, "Print the results as JSON on stdout");
  c->add_flag("--quiet", args->quiet, "No progress line");
  c->add_flag("--no-symmetry", args->no_symmetry, "Solve the whole body even if it has planes of symmetry (a check)");
  c->add_flag("--restart", args->restart, "Discard the checkpoint (OUTPUT.checkpoint) of an earlier, unfinished run instead of resuming it");
  c->add_option("--time-limit", args->time_limit_s,
                "Stop after the first frequency that ends past this many seconds (needs -o; exit status 5); the same command resumes");
  c->callback([args, run]() { *run = [args]() { return RunBem(*args); }; });
}

}  // namespace breach::app
