#include "breach/report/run_document.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "breach/core/atomic_file.h"
#include "breach/core/units.h"

namespace breach::report {

namespace {

using core::RadToDeg;

std::string Fixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, std::abs(v) < 0.5 * std::pow(10.0, -digits) ? 0.0 : v);
  return b;
}

std::string Escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string Base64(const std::string& bytes) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) | static_cast<unsigned char>(bytes[i + 2]);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += t[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

nlohmann::json Roll(const std::optional<RollPeriod>& p) {
  if (!p) return nullptr;
  if (!p->why.empty()) return {{"period_s", nullptr}, {"why", p->why}};
  return {{"period_s", p->period_s}, {"omega_rad_s", p->omega_rad_s}};
}

// SummaryJson's part from the stages before the time domain.
nlohmann::json EarlierSummaryJson(const RunSummary& r) {
  const core::Case& cs = *r.condition->case_file;
  nlohmann::json j;
  j["schema"] = "breach run summary 1";
  j["ship"] = cs.ship.name;
  j["displacement_kg"] = r.condition->options.mass_kg ? nlohmann::json(*r.condition->options.mass_kg) : nlohmann::json(nullptr);
  if (!r.intact) return j;  // the run failed before the intact condition
  const auto& eq = r.intact->equilibrium;
  j["intact"] = {{"equilibrium", {{"z_m", eq.position.z_m}, {"heel_deg", RadToDeg(eq.position.heel_rad)}, {"trim_deg", RadToDeg(eq.position.trim_rad)}}},
                 {"gm_t_m", eq.hydrostatics.gm_t_m ? nlohmann::json(*eq.hydrostatics.gm_t_m) : nlohmann::json(nullptr)},
                 {"gm0_m", r.intact->gz.criteria.gm0_m},
                 {"gz_max_m", r.intact->gz.criteria.gz_max_m},
                 {"angle_gz_max_deg", RadToDeg(r.intact->gz.criteria.angle_gz_max_rad)},
                 {"imo_pass", r.intact->gz.criteria.imo_pass}};
  nlohmann::json checks = nlohmann::json::array();
  for (const auto& c : r.intact->gz.criteria.imo_checks) checks.push_back({{"criterion", c.name}, {"value", c.value}, {"required", c.required}, {"pass", c.pass}});
  j["intact"]["imo_criteria"] = checks;
  if (r.damage) {
    const auto& d = *r.damage;
    const auto& p = d.lost_buoyancy.position;
    j["damaged"] = {{"equilibrium", {{"z_m", p.z_m}, {"heel_deg", RadToDeg(p.heel_rad)}, {"trim_deg", RadToDeg(p.trim_rad)}}},
                    {"gm_t_m", d.lost_buoyancy.hydrostatics.gm_t_m ? nlohmann::json(*d.lost_buoyancy.hydrostatics.gm_t_m) : nlohmann::json(nullptr)},
                    {"solas_s_factor", d.survival.s},
                    {"solas_gz_max_m", d.survival.gz_max_m},
                    {"solas_range_deg", d.survival.range_deg},
                    {"freeboard_deck_edge_m", d.freeboard_deck_edge_m},
                    {"floodwater_t", d.added_weight.floodwater_kg / 1000.0}};
  }
  j["roll_natural_period"] = {{"intact", Roll(r.roll_intact)}, {"damaged", Roll(r.roll_damaged)}};
  if (!r.resonance.is_null()) {
    nlohmann::json peaks = nlohmann::json::array(), estimates = nlohmann::json::array();
    for (const auto& p : r.resonance["peaks"])
      peaks.push_back({{"mode", p["mode"]}, {"kind", p["kind"]}, {"omega_rad_s", p["omega_rad_s"]}, {"period_s", p["period_s"]},
                       {"elevation_m_per_m", p["elevation_m_per_m"]}, {"in_period_range", p["in_period_range"]}});
    for (const auto& e : r.resonance["estimates"]) estimates.push_back({{"name", e["name"]}, {"omega_rad_s", e["omega_rad_s"]}, {"period_s", e["period_s"]}});
    j["resonance"] = {{"peaks", peaks}, {"estimates", estimates}, {"period_range_s", r.resonance["period_range_s"]}};
  }
  return j;
}

}  // namespace

nlohmann::json SummaryJson(const RunSummary& r) {
  nlohmann::json j = r.earlier_summary.is_null() ? EarlierSummaryJson(r) : r.earlier_summary;
  j["case"] = r.case_path;
  if (!r.failed_stage.empty()) j["failed"] = {{"stage", r.failed_stage}, {"error", r.failed_error}};
  if (!r.simulation.is_null()) {
    j["time_domain"] = {{"outcome", r.simulation.value("outcome", "")},
                        {"ttc_s", r.simulation.contains("ttc_s") ? r.simulation["ttc_s"] : nlohmann::json(nullptr)},
                        {"simulated_s", r.simulation.value("simulated_s", 0.0)},
                        {"max_roll_deg", r.simulation.value("max_roll_deg", 0.0)},
                        {"final_heel_deg", r.simulation.value("final_heel_deg", 0.0)},
                        {"sea", r.simulation.value("sea", "")},
                        {"floodwater_events", r.simulation.contains("floodwater_events") ? r.simulation["floodwater_events"] : nlohmann::json::array()}};
  }
  if (!r.ttc_map.is_null()) j["ttc_map"] = r.ttc_map;
  return j;
}

void WriteRunHtml(const std::string& path, const RunSummary& r, const std::vector<std::string>& warnings, const std::vector<std::string>& files) {
  const core::Case& cs = *r.condition->case_file;
  const nlohmann::json s = SummaryJson(r);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>breach report: " << Escape(cs.ship.name) << "</title>\n"
    << "<style>body{font-family:DejaVu Sans,Arial,sans-serif;max-width:1100px;margin:2em auto;color:#222;line-height:1.4}"
       "table{border-collapse:collapse;margin:0.5em 0 1em}td,th{border:1px solid #bbb;padding:3px 8px;text-align:left}"
       "th{background:#eef}img{max-width:100%;border:1px solid #ddd;margin:0.5em 0}.pass{color:#070}.fail{color:#b00;font-weight:bold}"
       ".warn{background:#fff4e0;border-left:4px solid #e90;padding:4px 8px;margin:4px 0}</style></head><body>\n";
  h << "<h1>" << Escape(cs.ship.name) << ": damaged-ship hydrodynamics</h1>\n";
  h << "<p>Case <code>" << Escape(r.case_path) << "</code>, hull <code>" << Escape(cs.ship.mesh_path) << "</code>. Computed by breach "
    << "(docs/ of the source explain every method).</p>\n";
  h << "<h2>Method</h2><ul><li>Hydrostatics, equilibrium and GZ exact on the panel geometry (panels clipped by the waterplane); IMO IS Code 2008 "
       "Part A 2.2 on the intact curve.</li><li>Damage by the Hull Reshaped Method (Kong 2009): flooded compartments as lost buoyancy; SOLAS II-1 "
       "Reg. 7-2 survival factor on the damaged curve.</li><li>Hydrodynamics by breach's panel method (added mass, damping, excitation, RAOs), "
       "the damaged ship's plating as thin dipole walls.</li><li>Time domain: 6-DOF equations with nonlinear Froude-Krylov and restoring, Cummins' "
       "radiation, flooding through the openings into rigid-lump compartments; capsize when roll exceeds 30 deg or the mean heel exceeds 20 deg over "
       "3 minutes (after IMO MSC.141(76)).</li></ul>\n";
  h << "<h2>Conventions and units</h2><p>SI units; angles in degrees in this report (radians inside). Ship frame x forward, y to port, z up; heel "
       "positive starboard down, trim positive bow down. Waves travel towards the heading (90 deg: beam sea from starboard). Complex amplitudes "
       "e<sup>+i&omega;t</sup>. DOF order surge, sway, heave, roll, pitch, yaw.</p>\n";
  if (!r.failed_stage.empty())
    h << "<div class=\"warn\" id=\"failed-stage\"><b class=\"fail\">The stage '" << Escape(r.failed_stage) << "' failed:</b> " << Escape(r.failed_error)
      << "<br>What follows is what the stages before it found; the later stages did not run.</div>\n";
  if (s.contains("intact")) {
    const auto& in = s["intact"];
    h << "<h2>Intact condition</h2><table><tr><th>equilibrium z at the pivot</th><td>" << Fixed(in["equilibrium"]["z_m"], 3)
      << " m</td></tr><tr><th>heel, trim</th><td>" << Fixed(in["equilibrium"]["heel_deg"], 2) << " deg, " << Fixed(in["equilibrium"]["trim_deg"], 3)
      << " deg</td></tr><tr><th>GM<sub>0</sub></th><td>" << Fixed(in["gm0_m"], 3) << " m</td></tr><tr><th>GZ max</th><td>" << Fixed(in["gz_max_m"], 3)
      << " m at " << Fixed(in["angle_gz_max_deg"], 1) << " deg</td></tr><tr><th>IMO IS Code criteria</th><td class=\""
      << (in["imo_pass"].get<bool>() ? "pass\">PASS" : "fail\">FAIL") << "</td></tr></table>\n";
    h << "<table><tr><th>criterion</th><th>value</th><th>required</th><th></th></tr>";
    for (const auto& c : in["imo_criteria"])
      h << "<tr><td>" << Escape(c["criterion"].get<std::string>()) << "</td><td>" << Fixed(c["value"], 4) << "</td><td>" << Fixed(c["required"], 4)
        << "</td><td class=\"" << (c["pass"].get<bool>() ? "pass\">pass" : "fail\">FAIL") << "</td></tr>";
    h << "</table>\n";
    if (s.contains("damaged")) {
      const auto& d = s["damaged"];
      h << "<h2>Damaged condition</h2><table><tr><th>equilibrium (lost buoyancy) z at the pivot</th><td>" << Fixed(d["equilibrium"]["z_m"], 3)
        << " m</td></tr><tr><th>heel, trim</th><td>" << Fixed(d["equilibrium"]["heel_deg"], 2) << " deg, " << Fixed(d["equilibrium"]["trim_deg"], 3)
        << " deg</td></tr><tr><th>GM<sub>T</sub></th><td>" << (d["gm_t_m"].is_null() ? std::string("-") : Fixed(d["gm_t_m"], 3) + " m")
        << "</td></tr><tr><th>floodwater (added weight)</th><td>" << Fixed(d["floodwater_t"], 0) << " t</td></tr><tr><th>residual freeboard, deck edge</th><td>"
        << Fixed(d["freeboard_deck_edge_m"], 2) << " m</td></tr><tr><th>SOLAS s-factor</th><td>" << Fixed(d["solas_s_factor"], 3) << " (GZmax "
        << Fixed(d["solas_gz_max_m"], 3) << " m, range " << Fixed(d["solas_range_deg"], 1) << " deg)</td></tr></table>\n";
    }
    h << "<h2>Roll natural period</h2><table>";
    for (const char* which : {"intact", "damaged"}) {
      const auto& p = s["roll_natural_period"][which];
      if (p.is_null()) continue;
      h << "<tr><th>" << which << "</th><td>" << (p["period_s"].is_null() ? Escape(p.value("why", "")) : Fixed(p["period_s"], 2) + " s") << "</td></tr>";
    }
    h << "</table>\n";
  }
  if (!r.resonance.is_null()) {
    const auto& res = r.resonance;
    h << "<h2>Resonances of the flooded compartments</h2><p>The interior elevation RAO over the flooded free surface, the ship held fixed "
         "in waves (docs/theory/resonance.md): its peaks, refined by further solves and named by their mode shape, beside the simplified "
         "estimates.</p>\n<table id=\"resonances\"><tr><th>mode</th><th>omega</th><th>period</th><th>|eta|/A</th><th>share of the elevation</th>"
         "<th>nearest estimate</th><th>in "
      << Fixed(res["period_range_s"][0], 0) << "-" << Fixed(res["period_range_s"][1], 0) << " s</th></tr>";
    for (const auto& p : res["peaks"]) {
      h << "<tr><td>" << Escape(p["mode"].get<std::string>()) << "</td><td>" << Fixed(p["omega_rad_s"], 3) << " rad/s</td><td>" << Fixed(p["period_s"], 2)
        << " s</td><td>" << Fixed(p["elevation_m_per_m"], 2) << "</td><td>" << Fixed(p["mode_fraction"], 2) << "</td><td>";
      if (p.contains("estimate"))
        h << Escape(p["estimate"]["name"].get<std::string>()) << " " << Fixed(p["estimate"]["omega_rad_s"], 3) << " rad/s ("
          << Fixed(100.0 * p["estimate"]["relative_difference"].get<double>(), 1) << " %)";
      h << "</td><td>" << (p["in_period_range"].get<bool>() ? "yes" : "no") << "</td></tr>";
    }
    if (res["peaks"].empty()) h << "<tr><td colspan=\"7\">no peak in the frequencies solved</td></tr>";
    h << "</table>\n<table><tr><th>estimate</th><th>omega</th><th>period</th><th>from</th></tr>";
    for (const auto& e : res["estimates"])
      h << "<tr><td>" << Escape(e["name"].get<std::string>()) << "</td><td>" << Fixed(e["omega_rad_s"], 3) << " rad/s</td><td>" << Fixed(e["period_s"], 2)
        << " s</td><td>" << Escape(e["basis"].get<std::string>()) << "</td></tr>";
    h << "</table>\n";
    if (!res["roll_natural_period_s"].is_null())
      h << "<p>Beside the damaged ship's roll natural period, " << Fixed(res["roll_natural_period_s"], 2) << " s.</p>\n";
  }
  if (s.contains("time_domain")) {
    const auto& t = s["time_domain"];
    const std::string outcome = t["outcome"];
    h << "<h2>Time domain</h2><p>" << Escape(t["sea"].get<std::string>()) << ": <b class=\"" << (outcome == "survived" ? "pass" : "fail") << "\">"
      << Escape(outcome) << "</b>";
    if (!t["ttc_s"].is_null()) h << ", time to capsize " << Fixed(t["ttc_s"], 0) << " s";
    h << " (" << Fixed(t["simulated_s"], 0) << " s simulated, largest roll " << Fixed(t["max_roll_deg"], 1) << " deg).</p>\n";
    if (r.simulation.contains("notes"))
      for (const auto& n : r.simulation["notes"]) h << "<div class=\"warn\">" << Escape(n.get<std::string>()) << "</div>\n";
  }
  if (s.contains("ttc_map")) {
    // Rows: the heights; columns: the periods; each cell the outcome (the median TTC where most
    // runs capsized, with the share that did).
    const auto& m = s["ttc_map"];
    const std::string a0 = m["axes"][0], a1 = m["axes"][1];
    const bool irregular = a0 == "hs";
    h << "<h2>TTC map</h2><p>The same model in the case's sea swept in " << (irregular ? "significant height and peak period" : "amplitude and period")
      << ", " << Fixed(m["duration_s"], 0) << " s each" << (m["seeds"].get<int>() > 1 ? ", " + std::to_string(m["seeds"].get<int>()) + " seeds a cell" : std::string())
      << ": the median time to capsize where most runs capsized.</p>\n<table id=\"ttc-map\"><tr><th>" << (irregular ? "Hs (m) \\ Tp (s)" : "amplitude (m) \\ period (s)")
      << "</th>";
    for (const auto& t : m[a1]) h << "<th>" << Fixed(t, 2) << "</th>";
    h << "</tr>\n";
    std::size_t c = 0;
    for (const auto& hv : m[a0]) {
      h << "<tr><th>" << Fixed(hv, 2) << "</th>";
      for (std::size_t k = 0; k < m[a1].size(); ++k, ++c) {
        const auto& cell = m["cells"][c];
        const int n = cell["runs"], capsized = cell["capsized"];
        const auto& ttc = cell["ttc_s"];
        if (2 * capsized > n)
          h << "<td class=\"fail\">capsized " << Fixed(ttc[ttc.size() / 2], 0) << " s" << (n > 1 ? " (" + std::to_string(capsized) + "/" + std::to_string(n) + ")" : std::string()) << "</td>";
        else
          h << "<td class=\"pass\">survived" << (capsized > 0 ? " (" + std::to_string(capsized) + "/" + std::to_string(n) + " capsized)" : std::string()) << "</td>";
      }
      h << "</tr>\n";
    }
    h << "</table>\n";
  }
  if (!warnings.empty()) {
    h << "<h2>Warnings</h2>\n";
    for (const auto& w : warnings) h << "<div class=\"warn\">" << Escape(w) << "</div>\n";
  }
  h << "<h2>Pictures</h2>\n";
  for (const auto& p : r.pictures) {
    std::ifstream f(p, std::ios::binary);
    if (!f) continue;
    std::ostringstream bytes;
    bytes << f.rdbuf();
    // Named as the output folder holds it (database/damping.png, bem.png).
    const std::filesystem::path pic(p), folder = std::filesystem::path(path).parent_path();
    const std::string name = pic.parent_path() == folder || pic.parent_path().empty() ? pic.filename().string()
                                                                                       : (pic.parent_path().filename() / pic.filename()).string();
    h << "<figure><img alt=\"" << Escape(name) << "\" src=\"data:image/png;base64," << Base64(bytes.str()) << "\"><figcaption>" << Escape(name)
      << "</figcaption></figure>\n";
  }
  h << "<h2>Files</h2><ul>";
  for (const auto& f : files) h << "<li><code>" << Escape(f) << "</code></li>";
  // A self-check on opening: a picture that does not load (a missing file, a broken embedding)
  // is named in a banner at the top, and the body says how many loaded (headless checks read it).
  h << "</ul>\n<script>\nwindow.addEventListener('load', function () {\n"
       "  var bad = [], imgs = document.images;\n"
       "  for (var i = 0; i < imgs.length; ++i) if (!imgs[i].complete || imgs[i].naturalWidth === 0) bad.push(imgs[i].alt || ('picture ' + (i + 1)));\n"
       "  document.body.setAttribute('data-pictures-loaded', String(imgs.length - bad.length) + ' of ' + imgs.length);\n"
       "  if (bad.length) { var d = document.createElement('p'); d.className = 'warn'; d.id = 'missing-pictures';\n"
       "    d.textContent = 'Pictures that did not load: ' + bad.join(', '); document.body.insertBefore(d, document.body.firstChild); }\n"
       "});\n</script>\n</body></html>\n";
  const std::string text = h.str();
  core::WriteFileAtomically(path, [&](std::ostream& o) { o << text; });
}

}  // namespace breach::report
