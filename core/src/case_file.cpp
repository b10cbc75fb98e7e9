#include "breach/core/case_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>
#include <toml++/toml.h>
#include <utility>

#include "breach/core/error.h"
#include "breach/core/format.h"

namespace breach::core {
namespace {

namespace fs = std::filesystem;

std::string TypeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

// Reads one TOML table, remembering which keys were consumed so that the rest can be reported as
// unknown (pbrt's rule: an unused parameter is an error, not a silent default).
class TableReader {
 public:
  TableReader(const toml::table& table, std::string path, const std::string& file)
      : table_(table), path_(std::move(path)), file_(file) {}

  SourceLocation Where(const toml::node& n) const {
    return {file_, static_cast<int>(n.source().begin.line), static_cast<int>(n.source().begin.column), -1};
  }
  std::string KeyPath(std::string_view key) const { return path_.empty() ? std::string(key) : path_ + "." + std::string(key); }

  const toml::node* Find(std::string_view key) {
    used_.insert(std::string(key));
    return table_.get(key);
  }
  [[noreturn]] void Fail(const toml::node& n, std::string_view key, const std::string& what) const {
    throw InputError("key '" + KeyPath(key) + "': " + what, Where(n));
  }
  [[noreturn]] void Missing(std::string_view key) const {
    throw InputError("missing required key '" + KeyPath(key) + "'",
                     {file_, static_cast<int>(table_.source().begin.line), static_cast<int>(table_.source().begin.column), -1});
  }

  double Number(const toml::node& n, std::string_view key) const {
    if (auto v = n.value_exact<double>()) return *v;
    if (auto i = n.value_exact<std::int64_t>()) return static_cast<double>(*i);
    Fail(n, key, "expected a number, found " + TypeName(n));
  }
  std::optional<double> OptNumber(std::string_view key) {
    const toml::node* n = Find(key);
    if (!n) return std::nullopt;
    const double v = Number(*n, key);
    if (!std::isfinite(v)) Fail(*n, key, "expected a finite number");
    return v;
  }
  double NumberOr(std::string_view key, double fallback) { return OptNumber(key).value_or(fallback); }
  bool BoolOr(std::string_view key, bool fallback) {
    const toml::node* n = Find(key);
    if (!n) return fallback;
    const auto b = n->value_exact<bool>();
    if (!b) Fail(*n, key, "expected true or false, found " + TypeName(*n));
    return *b;
  }
  double Positive(std::string_view key, double fallback) {
    const toml::node* n = table_.get(key);
    const double v = NumberOr(key, fallback);
    if (n && !(v > 0.0)) Fail(*n, key, "expected a positive number, found " + std::to_string(v));
    return v;
  }
  std::optional<std::string> OptString(std::string_view key) {
    const toml::node* n = Find(key);
    if (!n) return std::nullopt;
    if (auto s = n->value_exact<std::string>()) return *s;
    Fail(*n, key, "expected a string, found " + TypeName(*n));
  }
  std::string StringOr(std::string_view key, const std::string& fallback) { return OptString(key).value_or(fallback); }
  std::string OneOf(std::string_view key, const std::string& fallback, std::initializer_list<std::string_view> allowed) {
    const toml::node* n = table_.get(key);
    std::string v = StringOr(key, fallback);
    for (auto a : allowed)
      if (v == a) return v;
    std::string list;
    for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string("\"") + std::string(a) + "\"";
    Fail(*n, key, "expected one of " + list + ", found \"" + v + "\"");
  }
  // key = [min, max] with min < max (required).
  void Range(std::string_view key, double* lo, double* hi) {
    const toml::node* kn = table_.get(key);
    auto v = Numbers(key);
    if (!kn) Missing(key);
    if (v.size() != 2 || !(v[0] < v[1])) Fail(*kn, key, "expected [min, max] with min < max");
    *lo = v[0];
    *hi = v[1];
  }
  std::vector<double> Numbers(std::string_view key) {
    std::vector<double> out;
    const toml::node* n = Find(key);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) Fail(*n, key, "expected an array of numbers, found " + TypeName(*n));
    for (const toml::node& e : *a) out.push_back(Number(e, key));
    return out;
  }
  std::optional<Vec3> OptVec3(std::string_view key) {
    const toml::node* n = table_.get(key);
    if (!n) {
      used_.insert(std::string(key));
      return std::nullopt;
    }
    auto v = Numbers(key);
    if (v.size() != 3) Fail(*n, key, "expected 3 numbers [x, y, z], found " + std::to_string(v.size()));
    return Vec3(v[0], v[1], v[2]);
  }
  std::vector<std::string> Strings(std::string_view key) {
    std::vector<std::string> out;
    const toml::node* n = Find(key);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) Fail(*n, key, "expected an array of strings, found " + TypeName(*n));
    for (const toml::node& e : *a) {
      auto s = e.value_exact<std::string>();
      if (!s) Fail(e, key, "expected an array of strings, found " + TypeName(e) + " in it");
      out.push_back(*s);
    }
    return out;
  }
  // An array of points [[x, y, z], ...] with at least min_points entries (empty when absent).
  std::vector<Vec3> Points(std::string_view key, std::size_t min_points) {
    std::vector<Vec3> out;
    const toml::node* n = Find(key);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a || a->size() < min_points)
      Fail(*n, key, "expected an array of at least " + std::to_string(min_points) + " points [x, y, z]");
    for (const toml::node& e : *a) {
      const toml::array* q = e.as_array();
      if (!q || q->size() != 3) Fail(e, key, "expected a point [x, y, z]");
      Vec3 x;
      for (int i = 0; i < 3; ++i) x[i] = Number(*q->get(static_cast<std::size_t>(i)), key);
      out.push_back(x);
    }
    return out;
  }
  const toml::table* OptTable(std::string_view key) {
    const toml::node* n = Find(key);
    if (!n) return nullptr;
    if (const toml::table* t = n->as_table()) return t;
    Fail(*n, key, "expected a table, found " + TypeName(*n));
  }
  // Every key not consumed is an error (typos must not become silent defaults).
  void RejectUnknown() const {
    for (auto&& [k, v] : table_) {
      if (used_.count(std::string(k.str()))) continue;
      throw InputError("unknown key '" + KeyPath(k.str()) + "'",
                       {file_, static_cast<int>(k.source().begin.line), static_cast<int>(k.source().begin.column), -1});
    }
  }
  int line() const { return static_cast<int>(table_.source().begin.line); }

 private:
  const toml::table& table_;
  std::string path_;
  std::string file_;
  std::set<std::string> used_;
};

std::string ResolvePath(const std::string& p, const std::string& dir) {
  if (p.empty()) return p;
  fs::path path(p);
  if (path.is_absolute()) return path.lexically_normal().string();
  return (fs::path(dir) / path).lexically_normal().string();
}

void ParseShip(TableReader& r, Case& c) {
  ShipSpec& s = c.ship;
  s.name = r.StringOr("name", "ship");
  auto mesh = r.OptString("mesh");
  if (!mesh) r.Missing("mesh");
  s.mesh_path = ResolvePath(*mesh, c.directory);
  s.mesh_scale = r.Positive("mesh_scale", 1.0);
  s.mass_kg = r.OptNumber("mass_kg");
  s.displacement_m3 = r.OptNumber("displacement_m3");
  if (s.mass_kg.has_value() == s.displacement_m3.has_value())
    throw InputError("section [ship]: give exactly one of 'ship.mass_kg' and 'ship.displacement_m3'",
                     {c.path, r.line(), 0, -1});
  if ((s.mass_kg && *s.mass_kg <= 0) || (s.displacement_m3 && *s.displacement_m3 <= 0))
    throw InputError("section [ship]: the mass or displacement must be positive", {c.path, r.line(), 0, -1});
  auto cog = r.OptVec3("cog_m");
  if (!cog) r.Missing("cog_m");
  s.cog_m = *cog;
  s.radii_of_gyration_m = r.OptVec3("radii_of_gyration_m").value_or(Vec3::Zero());
  s.reference_point_m = r.OptVec3("reference_point_m").value_or(s.cog_m);
  s.draft_m = r.OptNumber("draft_m");
  s.heel_deg = r.NumberOr("heel_deg", 0.0);
  s.trim_deg = r.NumberOr("trim_deg", 0.0);
  s.open_deck = r.BoolOr("open_deck", s.open_deck);
  s.downflooding_points_m = r.Points("downflooding_points_m", 0);
  s.shell_thickness_m = r.NumberOr("shell_thickness_m", 0.02);
  if (s.shell_thickness_m < 0.0 || s.shell_thickness_m > 1.0)
    throw InputError("key 'ship.shell_thickness_m': expected a thickness in [0, 1] m", {c.path, r.line(), 0, -1});
  s.type = r.OneOf("type", "passenger", {"passenger", "cargo"});
  s.length_m = r.NumberOr("length_m", 0.0);
  s.beam_m = r.NumberOr("beam_m", 0.0);
  s.depth_m = r.NumberOr("depth_m", 0.0);
  r.RejectUnknown();
}

void ParseEnvironment(TableReader& r, Case& c, const toml::table& t) {
  EnvironmentSpec& e = c.environment;
  e.rho_kg_m3 = r.Positive("rho_kg_m3", e.rho_kg_m3);
  e.g_m_s2 = r.Positive("g_m_s2", e.g_m_s2);
  if (const toml::node* n = t.get("water_depth_m")) {
    if (auto s = n->value_exact<std::string>()) {
      if (*s != "infinite") r.Fail(*n, "water_depth_m", "expected a positive number or \"infinite\", found \"" + *s + "\"");
      r.Find("water_depth_m");
    } else {
      e.water_depth_m = r.Positive("water_depth_m", 1.0);
    }
  }
  r.RejectUnknown();
}

const toml::array* ArrayOfTables(const toml::table& root, std::string_view key, const std::string& file) {
  const toml::node* n = root.get(key);
  if (!n) return nullptr;
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables())
    throw InputError("key '" + std::string(key) + "': expected an array of tables ([[" + std::string(key) + "]])",
                     {file, static_cast<int>(n->source().begin.line), static_cast<int>(n->source().begin.column), -1});
  return a;
}


// A floodwater solver's grid `cells = [nx, ny]` (empty when not given): 1 (a channel) or 4-4000
// along each side.
std::vector<int> ReadCells(TableReader& r, const toml::table& t) {
  std::vector<int> out;
  const toml::node* cn = t.get("cells");
  if (!cn) return out;
  const auto cells = r.Numbers("cells");
  if (cells.size() != 2) r.Fail(*cn, "cells", "expected [nx, ny]");
  for (double c : cells) {
    if (!(c == 1.0 || (c >= 4.0 && c <= 4000.0)) || c != std::floor(c))
      r.Fail(*cn, "cells", "expected whole numbers of cells: 1 (a channel) or 4 to 4000 along each side");
    out.push_back(static_cast<int>(c));
  }
  return out;
}

// The multimodal method's `modes` (1-32) and `damping_ratio` ([0, 1)), each kept when not given.
void ReadModal(TableReader& r, const toml::table& t, int* modes, double* damping_ratio) {
  if (const toml::node* mn = t.get("modes")) {
    const double m = r.NumberOr("modes", 8.0);
    if (!(m >= 1.0 && m <= 32.0) || m != std::floor(m)) r.Fail(*mn, "modes", "expected a whole number of modes, 1 to 32, found " + FormatNumber(m, "%g"));
    *modes = static_cast<int>(m);
  }
  if (const toml::node* dn = t.get("damping_ratio")) {
    *damping_ratio = r.NumberOr("damping_ratio", 0.0);
    if (!(*damping_ratio >= 0.0 && *damping_ratio < 1.0))
      r.Fail(*dn, "damping_ratio", "expected a fraction of critical damping in [0, 1), found " + FormatNumber(*damping_ratio, "%g"));
  }
}
}  // namespace

Case ParseCase(const std::string& text, const std::string& path) {
  Case c;
  c.path = path;
  c.directory = fs::path(path).parent_path().string();
  if (c.directory.empty()) c.directory = ".";
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError("TOML syntax error: " + std::string(e.description()),
                     {path, static_cast<int>(e.source().begin.line), static_cast<int>(e.source().begin.column), -1});
  }
  TableReader top(root, "", path);
  const toml::table* ship = top.OptTable("ship");
  if (!ship) throw InputError("missing required section [ship]", {path, 1, 1, -1});
  {
    TableReader r(*ship, "ship", path);
    ParseShip(r, c);
  }
  if (const toml::table* env = top.OptTable("environment")) {
    TableReader r(*env, "environment", path);
    ParseEnvironment(r, c, *env);
  }
  top.Find("compartment");
  if (const toml::array* list = ArrayOfTables(root, "compartment", path)) {
    int k = 0;
    for (const toml::node& n : *list) {
      TableReader r(*n.as_table(), "compartment[" + std::to_string(k++) + "]", path);
      CompartmentSpec s;
      s.line = r.line();
      s.name = r.StringOr("name", "compartment" + std::to_string(k));
      s.mesh_path = ResolvePath(r.StringOr("mesh", ""), c.directory);
      if (const toml::table* box = r.OptTable("box")) {
        TableReader b(*box, "compartment[" + std::to_string(k - 1) + "].box", path);
        BoxSpec bs;
        b.Range("x_m", &bs.x_min, &bs.x_max);
        b.Range("y_m", &bs.y_min, &bs.y_max);
        b.Range("z_m", &bs.z_min, &bs.z_max);
        b.RejectUnknown();
        s.box = bs;
      }
      if (s.mesh_path.empty() == !s.box.has_value())
        throw InputError("compartment '" + s.name + "': give exactly one of 'mesh' and 'box'", {path, s.line, 0, -1});
      const toml::node* pn = n.as_table()->get("permeability");
      s.permeability = r.NumberOr("permeability", 0.95);
      if (!(s.permeability > 0.0 && s.permeability <= 1.0))
        r.Fail(*pn, "permeability", "expected a value in (0, 1], found " + std::to_string(s.permeability));
      s.connected_to = r.Strings("connected_to");
      s.air = r.OneOf("air", "none", {"none", "isothermal", "adiabatic"});
      if (const toml::node* vn = n.as_table()->get("vent_area_m2")) {
        s.vent_area_m2 = r.NumberOr("vent_area_m2", 0.0);
        if (!(s.vent_area_m2 >= 0.0)) r.Fail(*vn, "vent_area_m2", "expected an area >= 0, found " + std::to_string(s.vent_area_m2));
      }
      s.floodwater = r.OneOf("floodwater", "lump", {"lump", "auto", "sws", "multimodal", "linear"});
      s.cells = ReadCells(r, *n.as_table());
      ReadModal(r, *n.as_table(), &s.modes, &s.damping_ratio);
      for (const char* key : {"cells", "modes", "damping_ratio"})
        if (const toml::node* kn = n.as_table()->get(key))
          if (s.floodwater == "lump" || (s.floodwater == "sws" && std::string(key) != "cells") ||
              ((s.floodwater == "multimodal" || s.floodwater == "linear") && std::string(key) == "cells"))
            r.Fail(*kn, key, "does not apply to floodwater = \"" + s.floodwater + "\"");
      r.RejectUnknown();
      c.compartments.push_back(std::move(s));
    }
  }
  top.Find("tank");
  if (const toml::array* list = ArrayOfTables(root, "tank", path)) {
    int k = 0;
    for (const toml::node& n : *list) {
      const std::string where = "tank[" + std::to_string(k++) + "]";
      TableReader r(*n.as_table(), where, path);
      TankSpec t;
      t.line = r.line();
      t.name = r.StringOr("name", "tank" + std::to_string(k));
      const toml::table* floor = r.OptTable("floor");
      if (!floor) r.Missing("floor");
      TableReader f(*floor, where + ".floor", path);
      f.Range("x_m", &t.x_min, &t.x_max);
      f.Range("y_m", &t.y_min, &t.y_max);
      const auto z = f.OptNumber("z_m");
      if (!z) f.Missing("z_m");
      t.floor_z = *z;
      f.RejectUnknown();
      const auto d = r.OptNumber("depth_m");
      if (!d || !(*d >= 0.0)) r.Fail(n, "depth_m", "expected the water's depth at rest, a number >= 0 m");
      t.depth_m = *d;
      if (const std::vector<int> cells = ReadCells(r, *n.as_table()); !cells.empty()) {
        t.cells_x = cells[0];
        t.cells_y = cells[1];
      } else {
        // About 0.25 m cells, a channel along a side shorter than a metre.
        auto count = [](double len) { return len < 1.0 ? 1 : std::max(4, static_cast<int>(std::lround(len / 0.25))); };
        t.cells_x = count(t.x_max - t.x_min);
        t.cells_y = count(t.y_max - t.y_min);
      }
      t.model = r.OneOf("model", "auto", {"auto", "sws", "multimodal", "linear"});
      ReadModal(r, *n.as_table(), &t.modes, &t.damping_ratio);
      if (t.model == "sws")
        for (const char* key : {"modes", "damping_ratio"})
          if (const toml::node* kn = n.as_table()->get(key))
            r.Fail(*kn, key, "applies to the multimodal and linear models, not to model = \"sws\"");
      r.RejectUnknown();
      c.tanks.push_back(t);
    }
  }
  top.Find("opening");
  if (const toml::array* list = ArrayOfTables(root, "opening", path)) {
    int k = 0;
    for (const toml::node& n : *list) {
      const toml::table& t = *n.as_table();
      TableReader r(t, "opening[" + std::to_string(k++) + "]", path);
      OpeningSpec s;
      s.line = r.line();
      s.name = r.StringOr("name", "opening" + std::to_string(k));
      s.kind = r.OneOf("kind", "shell", {"shell", "internal", "deck"});
      s.polygon_m = r.Points("polygon_m", 3);
      s.solas_position_x_m = r.OptNumber("solas_position_x_m");
      s.side = r.OneOf("side", "starboard", {"port", "starboard"});
      if (s.polygon_m.empty() == !s.solas_position_x_m.has_value())
        throw InputError("opening '" + s.name + "': give exactly one of 'polygon_m' and 'solas_position_x_m'",
                         {path, s.line, 0, -1});
      const toml::node* cd = t.get("discharge_coefficient");
      s.discharge_coefficient = r.NumberOr("discharge_coefficient", 0.6);
      if (!(s.discharge_coefficient > 0.0 && s.discharge_coefficient <= 1.0))
        r.Fail(*cd, "discharge_coefficient", "expected a value in (0, 1]");
      s.connects = r.Strings("connects");
      r.RejectUnknown();
      c.openings.push_back(std::move(s));
    }
  }
  if (const toml::table* bem = top.OptTable("bem")) {
    TableReader r(*bem, "bem", path);
    BemSpec s;
    s.omega_rad_s = r.Numbers("omega_rad_s");
    for (double w : s.omega_rad_s)
      if (!(w > 0.0)) r.Fail(*bem->get("omega_rad_s"), "omega_rad_s", "expected positive frequencies");
    s.headings_deg = r.Numbers("headings_deg");
    s.lid = r.OneOf("lid", "auto", {"auto", "none"});
    for (auto [key, value] : {std::pair{"damaged_panel_size_m", &s.damaged_panel_size_m}, {"damaged_fine_panel_size_m", &s.damaged_fine_panel_size_m}}) {
      *value = r.NumberOr(key, 0.0);
      if (!(*value >= 0.0) || !std::isfinite(*value)) r.Fail(*bem->get(key), key, "expected a positive panel size in m (or 0: the default)");
    }
    s.solver = r.OneOf("solver", "auto", {"auto", "dense", "hmatrix"});
    s.compression_tolerance = r.NumberOr("compression_tolerance", 1e-6);  // bem::kDefaultCompressionTolerance
    if (!(s.compression_tolerance > 0.0 && s.compression_tolerance <= 1e-2))
      r.Fail(*bem->get("compression_tolerance"), "compression_tolerance", "expected a relative tolerance in (0, 1e-2]");
    r.RejectUnknown();
    c.bem = s;
  }
  if (const toml::table* db = top.OptTable("database")) {
    TableReader r(*db, "database", path);
    DatabaseSpec s;
    s.line = r.line();
    if (db->get("heel_deg")) s.heel_deg = r.Numbers("heel_deg");
    if (s.heel_deg.empty()) r.Fail(*db->get("heel_deg"), "heel_deg", "expected at least one heel angle");
    for (double h : s.heel_deg)
      if (!(std::abs(h) < 90.0)) r.Fail(*db->get("heel_deg"), "heel_deg", "expected heel angles between -90 and 90 deg, found " + std::to_string(h));
    for (std::size_t i = 1; i < s.heel_deg.size(); ++i)
      if (!(s.heel_deg[i] > s.heel_deg[i - 1])) r.Fail(*db->get("heel_deg"), "heel_deg", "expected increasing heel angles");
    s.omega_rad_s = r.Numbers("omega_rad_s");
    for (double w : s.omega_rad_s)
      if (!(w > 0.0)) r.Fail(*db->get("omega_rad_s"), "omega_rad_s", "expected positive frequencies");
    s.headings_deg = r.Numbers("headings_deg");
    s.conditions = r.Strings("conditions");
    for (const auto& name : s.conditions)
      if (name != "intact" && name != "damaged" && name.rfind("damaged:", 0) != 0)
        r.Fail(*db->get("conditions"), "conditions", "expected \"intact\", \"damaged\" or \"damaged:OPENING\", found \"" + name + "\"");
    for (auto [key, value] : {std::pair{"panel_size_m", &s.panel_size_m}, {"fine_panel_size_m", &s.fine_panel_size_m}}) {
      *value = r.NumberOr(key, 0.0);
      if (!(*value >= 0.0) || !std::isfinite(*value)) r.Fail(*db->get(key), key, "expected a positive panel size in m (or 0: the default)");
    }
    s.refine = r.BoolOr("refine", true);
    s.refine_tolerance = r.NumberOr("refine_tolerance", 0.02);
    if (!(s.refine_tolerance > 0.0 && s.refine_tolerance < 1.0)) r.Fail(*db->get("refine_tolerance"), "refine_tolerance", "expected a fraction of the peak in (0, 1), e.g. 0.02");
    const double cap = r.NumberOr("refine_max_added", 48.0);
    if (!(cap >= 0.0 && cap <= 10000.0 && cap == std::floor(cap))) r.Fail(*db->get("refine_max_added"), "refine_max_added", "expected a whole number of frequencies from 0 to 10000");
    s.refine_max_added = static_cast<std::size_t>(cap);
    s.irf_duration_s = r.Positive("irf_duration_s", 60.0);
    s.irf_step_s = r.NumberOr("irf_step_s", 0.0);
    if (!(s.irf_step_s >= 0.0) || s.irf_step_s > 0.1 * s.irf_duration_s)
      r.Fail(*db->get("irf_step_s"), "irf_step_s", "expected a step in s, positive and at most a tenth of irf_duration_s (or 0: from the frequencies)");
    s.field_points_m = r.Points("field_points_m", 0);
    r.RejectUnknown();
    c.database = s;
  }
  if (const toml::table* sim = top.OptTable("simulation")) {
    TableReader r(*sim, "simulation", path);
    SimulationSpec s;
    s.line = r.line();
    s.duration_s = r.Positive("duration_s", 600.0);
    s.time_step_s = r.NumberOr("time_step_s", 0.0);
    if (!(s.time_step_s >= 0.0) || s.time_step_s > s.duration_s)
      r.Fail(*sim->get("time_step_s"), "time_step_s", "expected a step in s, positive and at most duration_s (or 0: the database's, else 0.05 s)");
    s.integrator = r.OneOf("integrator", "rk4", {"rk4", "dopri5"});
    s.tolerance = r.Positive("tolerance", 1e-8);
    s.dofs = r.Strings("dofs");
    for (const auto& d : s.dofs)
      if (d != "surge" && d != "sway" && d != "heave" && d != "roll" && d != "pitch" && d != "yaw")
        r.Fail(*sim->get("dofs"), "dofs", "expected DOF names among \"surge\", \"sway\", \"heave\", \"roll\", \"pitch\", \"yaw\", found \"" + d + "\"");
    if (sim->get("dofs") && s.dofs.empty()) r.Fail(*sim->get("dofs"), "dofs", "expected at least one DOF");
    s.condition = r.OneOf("condition", "", {"", "intact", "damaged"});
    s.start = r.OneOf("start", "intact", {"intact", "flooded"});
    s.initial_heel_deg = r.NumberOr("initial_heel_deg", 0.0);
    s.initial_heave_m = r.NumberOr("initial_heave_m", 0.0);
    s.wave = r.OneOf("wave", "", {"", "regular", "irregular", "calm"});
    s.wave_period_s = r.Positive("wave_period_s", 10.0);
    s.wave_amplitude_m = r.NumberOr("wave_amplitude_m", 0.0);
    if (s.wave_amplitude_m < 0.0) r.Fail(*sim->get("wave_amplitude_m"), "wave_amplitude_m", "expected an amplitude >= 0 m");
    s.wave_heading_deg = r.NumberOr("wave_heading_deg", 90.0);
    s.spectrum = r.OneOf("spectrum", "jonswap", {"jonswap", "pierson-moskowitz"});
    s.hs_m = r.NumberOr("hs_m", 0.0);
    s.tp_s = r.NumberOr("tp_s", 0.0);
    s.gamma = r.NumberOr("gamma", 3.3);
    if (!(s.gamma >= 1.0)) r.Fail(*sim->get("gamma"), "gamma", "expected a peak enhancement >= 1");
    const double seed = r.NumberOr("seed", 1.0);
    if (!(seed >= 0.0 && seed <= 9.0e15 && seed == std::floor(seed))) r.Fail(*sim->get("seed"), "seed", "expected a whole number >= 0");
    s.seed = static_cast<std::uint64_t>(seed);
    const double comps = r.NumberOr("wave_components", 0.0);
    if (!(comps >= 0.0 && comps <= 100000.0 && comps == std::floor(comps)))
      r.Fail(*sim->get("wave_components"), "wave_components", "expected a whole number of components from 0 (from the duration) to 100000");
    s.wave_components = static_cast<std::size_t>(comps);
    if (s.wave == "irregular" && (!(s.hs_m > 0.0) || !(s.tp_s > 0.0)))
      r.Fail(*sim, "wave", "an irregular sea needs hs_m > 0 and tp_s > 0");
    if (auto db = r.OptString("database")) s.database = ResolvePath(*db, c.directory);
    s.database_condition = r.StringOr("database_condition", "intact");
    s.database_origin_m = r.OptVec3("database_origin_m");
    s.radiation = r.OneOf("radiation", "memory", {"memory", "constant"});
    s.roll_b1_nms = r.NumberOr("roll_damping_b1_nms", 0.0);
    s.roll_b2_nms2 = r.NumberOr("roll_damping_b2_nms2", 0.0);
    if (s.roll_b1_nms < 0.0 || s.roll_b2_nms2 < 0.0) r.Fail(*sim, "roll_damping_b1_nms", "expected roll damping >= 0");
    s.capsize_roll_deg = r.Positive("capsize_roll_deg", 30.0);
    s.capsize_mean_heel_deg = r.Positive("capsize_mean_heel_deg", 20.0);
    s.capsize_mean_heel_window_s = r.Positive("capsize_mean_heel_window_s", 180.0);
    if (auto m = r.OptString("pressure_mesh")) s.pressure_mesh = ResolvePath(*m, c.directory);
    const double sub = r.NumberOr("pressure_subdivision", 0.0);
    if (!(sub >= 0.0 && sub <= 6.0 && sub == std::floor(sub))) r.Fail(*sim->get("pressure_subdivision"), "pressure_subdivision", "expected a whole number from 0 to 6");
    s.pressure_subdivision = static_cast<int>(sub);
    s.ttc_map = r.BoolOr("ttc_map", true);
    for (auto [key, list, what] : {std::tuple{"ttc_map_amplitudes_m", &s.ttc_map_amplitudes_m, "wave amplitudes > 0 m"},
                                   {"ttc_map_periods_s", &s.ttc_map_periods_s, "wave periods > 0 s"},
                                   {"ttc_map_hs_m", &s.ttc_map_hs_m, "significant wave heights > 0 m"},
                                   {"ttc_map_tp_s", &s.ttc_map_tp_s, "peak periods > 0 s"}}) {
      *list = r.Numbers(key);
      for (double v : *list)
        if (!(v > 0.0)) r.Fail(*sim->get(key), key, std::string("expected ") + what);
    }
    const double map_seeds = r.NumberOr("ttc_map_seeds", 0.0);
    if (!(map_seeds >= 0.0 && map_seeds <= 1000.0 && map_seeds == std::floor(map_seeds)))
      r.Fail(*sim->get("ttc_map_seeds"), "ttc_map_seeds", "expected a whole number of seeds from 0 (the default, 3) to 1000");
    s.ttc_map_seeds = static_cast<std::size_t>(map_seeds);
    r.RejectUnknown();
    c.simulation = s;
  }
  top.RejectUnknown();
  return c;
}

Case LoadCase(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open case file (does it exist and is it readable?)", {path, 0, 0, -1});
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseCase(ss.str(), path);
}

}  // namespace breach::core
