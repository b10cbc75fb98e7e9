#include "breach/report/run.h"

#include "breach/hrm/damage.h"
#include "breach/report/plot.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "breach/core/units.h"
#include "breach/meshtool/render.h"
#include "breach/report/mesh_check.h"
#include "breach/report/run_document.h"
#include "breach/report/stability.h"

namespace breach::report {

std::vector<std::string> RenderViews(const core::Mesh& mesh, const std::vector<std::string>& views,
                                     std::optional<double> waterplane_z, bool colour_by_tag, const std::string& folder,
                                     const std::string& prefix, const std::string& title) {
  std::vector<std::string> out;
  const std::vector<std::pair<int, std::string>> tag_names = {{hrm::kTagShell, "shell"},
                                                              {hrm::kTagCompartmentWall, "compartment wall"},
                                                              {hrm::kTagOpeningRim, "opening rim"},
                                                              {hrm::kTagDeck, "deck"}};
  for (const auto& view : views) {
    meshtool::RenderOptions o;
    meshtool::SetNamedView(view, &o);
    o.waterplane_z = waterplane_z;
    o.colour_by_tag = colour_by_tag;
    const std::string png = (std::filesystem::path(folder) / (prefix + view + ".png")).string();
    meshtool::RenderResult picture = meshtool::RenderMesh(mesh, o);
    AnnotateRender(picture, title + ", " + view + " view", tag_names);
    meshtool::WritePng(png, picture.image);
    out.push_back(png);
  }
  return out;
}

std::optional<RollPeriod> RollNaturalPeriod(const bem::SweepSpec& spec, const bem::SweepResult& result) {
  if (!spec.mass || !spec.stiffness || result.frequencies.size() < 2) return std::nullopt;
  RollPeriod out;
  out.i44 = (*spec.mass)(3, 3);
  // Heave is free: its coupling to roll (an off-centre waterplane, C34 = rho g A y_F) condensed
  // out, C44 - C34^2 / C33 = rho g V GM_T.
  const core::Matrix66& c = *spec.stiffness;
  out.c44 = c(2, 2) > 0.0 ? c(3, 3) - c(2, 3) * c(3, 2) / c(2, 2) : c(3, 3);
  if (!(out.c44 > 0.0)) {
    char buf[120];
    std::snprintf(buf, sizeof buf, "C44 = %.4g N m/rad: not stable in roll", out.c44);
    out.why = buf;
    return out;
  }
  const auto& fr = result.frequencies;
  auto a44 = [&](double w) {
    if (w <= fr.front().result.omega_rad_s) return fr.front().result.added_mass(3, 3);
    for (std::size_t k = 0; k + 1 < fr.size(); ++k) {
      const double w0 = fr[k].result.omega_rad_s, w1 = fr[k + 1].result.omega_rad_s;
      if (w >= w0 && w <= w1)
        return fr[k].result.added_mass(3, 3) + (w - w0) / (w1 - w0) * (fr[k + 1].result.added_mass(3, 3) - fr[k].result.added_mass(3, 3));
    }
    return fr.back().result.added_mass(3, 3);
  };
  double w = std::sqrt(out.c44 / out.i44);
  for (int it = 0; it < 50; ++it) w = std::sqrt(out.c44 / (out.i44 + a44(w)));
  const double lo = fr.front().result.omega_rad_s, hi = fr.back().result.omega_rad_s;
  out.omega_rad_s = w;
  out.period_s = 2.0 * core::kPi / w;
  out.a44 = a44(w);
  out.inside = lo < hi && w >= lo && w <= hi;
  return out;
}

std::string RollPeriodText(const RollPeriod& r) {
  if (!r.why.empty()) return "roll: no natural period (" + r.why + ")";
  char buf[300];
  std::snprintf(buf, sizeof buf, "roll natural period %.2f s (omega %.4f rad/s; I44 + A44 = %.4g + %.4g kg m^2, C44 = %.4g N m/rad)%s",
                r.period_s, r.omega_rad_s, r.i44, r.a44, r.c44, r.inside ? "" : " -- outside the frequencies solved: A44 taken at the nearest end");
  return buf;
}

namespace {

// RunJson's part from the stages before the time domain.
nlohmann::json EarlierRunJson(const RunSummary& r) {
  const core::Case& cs = *r.condition->case_file;
  const meshtool::Equilibrium& eq = r.intact->equilibrium;
  core::Vec3 lo, hi;
  r.condition->hull.BoundingBox(&lo, &hi);
  nlohmann::json j;
  j["ship"] = {{"name", cs.ship.name},
               {"mesh", cs.ship.mesh_path},
               {"length_m", hi.x() - lo.x()},
               {"beam_m", hi.y() - lo.y()},
               {"height_m", hi.z() - lo.z()},
               {"draft_m", cs.ship.draft_m ? nlohmann::json(*cs.ship.draft_m) : nlohmann::json()},
               {"cog_m", {cs.ship.cog_m.x(), cs.ship.cog_m.y(), cs.ship.cog_m.z()}}};
  j["mesh_check"] = CheckJson(*r.check);
  j["outputs"]["paraview"] = r.paraview;
  j["hydrostatics_design_draft"] = HydrostaticsJson(r.intact->design);
  j["equilibrium"] = {{"z_at_pivot_m", eq.position.z_m},
                      {"heel_deg", core::RadToDeg(eq.position.heel_rad)},
                      {"trim_deg", core::RadToDeg(eq.position.trim_rad)},
                      {"iterations", eq.iterations},
                      {"residual_force_rel", eq.residual_force_rel},
                      {"residual_moment_rel", eq.residual_moment_rel},
                      {"loll", LollJson(eq)},
                      {"hydrostatics", HydrostaticsJson(eq.hydrostatics)}};
  j["gz_intact"] = GzJson(r.intact->gz);
  j["outputs"]["gz_table"] = r.gz_table;
  if (r.damage) {
    j["damaged"] = DamageJson(*r.damage);
    j["outputs"]["damaged_paraview"] = r.damaged_paraview;
  }
  auto roll_json = [](const std::optional<RollPeriod>& p) -> nlohmann::json {
    if (!p) return nullptr;
    if (!p->why.empty()) return {{"period_s", nullptr}, {"why", p->why}};
    return {{"period_s", p->period_s}, {"omega_rad_s", p->omega_rad_s}, {"i44_kg_m2", p->i44}, {"a44_kg_m2", p->a44},
            {"c44_n_m_per_rad", p->c44}, {"within_frequencies_solved", p->inside}};
  };
  j["roll_natural_period"] = {{"intact", roll_json(r.roll_intact)}, {"damaged", roll_json(r.roll_damaged)}};
  if (!r.resonance.is_null()) j["resonance"] = r.resonance;
  if (!r.bem.empty()) j["outputs"]["bem"] = r.bem;
  if (!r.bem_damaged.empty()) j["outputs"]["bem_damaged"] = r.bem_damaged;
  if (!r.database.empty()) j["outputs"]["database"] = r.database;
  j["compartments"] = cs.compartments.size();
  j["openings"] = cs.openings.size();
  return j;
}

}  // namespace

nlohmann::json RunJson(const RunSummary& r) {
  nlohmann::json j = r.earlier_run.is_null() ? EarlierRunJson(r) : r.earlier_run;
  j["case"] = r.case_path;
  j["outputs"]["pictures"] = r.pictures;
  if (!r.simulation.is_null()) {
    j["simulation"] = r.simulation;
    j["simulation"]["file"] = r.simulation_file;
  }
  return j;
}

void PrintSummaryFigures(const nlohmann::json& sj, const std::string& heading) {
  std::printf("%s (%s), %s:\n", sj.value("ship", std::string()).c_str(), sj.value("case", std::string()).c_str(), heading.c_str());
  if (sj.contains("intact"))
    std::printf("  intact: GM0 %.3f m, GZ max %.3f m at %.1f deg, IMO IS Code criteria %s\n", sj["intact"].value("gm0_m", 0.0), sj["intact"].value("gz_max_m", 0.0),
                sj["intact"].value("angle_gz_max_deg", 0.0), sj["intact"].value("imo_pass", false) ? "PASS" : "FAIL");
  if (sj.contains("damaged"))
    std::printf("  damaged: z %.3f m, heel %.2f deg, SOLAS s-factor %.3f\n", sj["damaged"]["equilibrium"].value("z_m", 0.0),
                sj["damaged"]["equilibrium"].value("heel_deg", 0.0), sj["damaged"].value("solas_s_factor", 0.0));
  if (sj.contains("resonance"))
    for (const auto& p : sj["resonance"]["peaks"])
      std::printf("  resonance: %s at %.3f rad/s (%.2f s)\n", p.value("mode", std::string()).c_str(), p.value("omega_rad_s", 0.0), p.value("period_s", 0.0));
  if (sj.contains("time_domain")) {
    const auto& t = sj["time_domain"];
    std::printf("  time domain: %s", t.value("outcome", std::string()).c_str());
    if (t.contains("ttc_s") && !t["ttc_s"].is_null()) std::printf(", time to capsize %.0f s", t["ttc_s"].get<double>());
    std::printf(" (%s)\n", t.value("sea", std::string()).c_str());
  }
}

void PrintRun(const RunSummary& r) {
  if (!r.earlier_summary.is_null()) {
    // The stages before the time domain come from the last run: their key figures (the full
    // text is in that run's report), and what this run wrote.
    PrintSummaryFigures(SummaryJson(r), "the stages before the time domain from the last run (unchanged)");
    for (const auto& p : r.pictures) std::printf("  picture: %s\n", p.c_str());
    return;
  }
  const core::Case& cs = *r.condition->case_file;
  const meshtool::Equilibrium& eq = r.intact->equilibrium;
  core::Vec3 lo, hi;
  r.condition->hull.BoundingBox(&lo, &hi);
  std::printf("breach run: %s\n", cs.ship.name.c_str());
  std::printf("  hull %s: %.2f x %.2f x %.2f m (length x beam x height)\n", cs.ship.mesh_path.c_str(), hi.x() - lo.x(),
              hi.y() - lo.y(), hi.z() - lo.z());
  PrintCheckReport(*r.check, cs.ship.mesh_path);
  std::printf("hydrostatics at the design draft %.3f m (even keel):\n", r.condition->draft_guess_m);
  PrintHydrostatics(r.intact->design);
  std::printf(
      "free-floating equilibrium: z %.3f m, heel %.2f deg, trim %.3f deg (%d iterations, residuals %.1e / %.1e)\n",
      eq.position.z_m, Shown(core::RadToDeg(eq.position.heel_rad), 0.01), Shown(core::RadToDeg(eq.position.trim_rad), 1e-3), eq.iterations,
      eq.residual_force_rel, eq.residual_moment_rel);
  PrintLoll(eq);
  PrintGz(r.intact->gz);
  if (r.damage) PrintDamage(*r.damage);
  std::printf("  %zu compartment(s), %zu opening(s) declared (used by the damage analysis)\n", cs.compartments.size(),
              cs.openings.size());
  for (const auto& p : r.pictures) std::printf("  picture: %s\n", p.c_str());
  std::printf("  ParaView: %s\n", r.paraview.c_str());
  if (r.roll_intact) std::printf("intact %s\n", RollPeriodText(*r.roll_intact).c_str());
  if (r.roll_damaged) std::printf("damaged %s\n", RollPeriodText(*r.roll_damaged).c_str());
  if (!r.resonance.is_null()) {
    std::printf("resonances of the flooded compartments (ship held fixed; docs/theory/resonance.md):");
    if (r.resonance["peaks"].empty()) std::printf(" no peak in the frequencies solved");
    std::printf("\n");
    for (const auto& p : r.resonance["peaks"]) {
      std::printf("  %-32s %.4f rad/s, %.2f s, |eta|/A %.2f", p["mode"].get<std::string>().c_str(), p["omega_rad_s"].get<double>(), p["period_s"].get<double>(),
                  p["elevation_m_per_m"].get<double>());
      if (p.contains("estimate"))
        std::printf(" (estimate %.3f rad/s, %+.1f %%)", p["estimate"]["omega_rad_s"].get<double>(), 100.0 * p["estimate"]["relative_difference"].get<double>());
      std::printf("\n");
    }
  }
  if (!r.bem.empty()) std::printf("  BEM results (HDF5, docs/formats.md): %s\n", r.bem.c_str());
  if (!r.bem_damaged.empty()) std::printf("  damaged BEM results (thin-wall plating, HDF5): %s\n", r.bem_damaged.c_str());
  if (!r.database.empty()) std::printf("  hydrodynamic database (conditions x heel x frequency, netCDF-4): %s\n", r.database.c_str());
}

}  // namespace breach::report
