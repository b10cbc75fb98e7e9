#include "breach/database/bem_files.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "breach/core/atomic_file.h"
#include "breach/core/dof.h"
#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/database/hdf5.h"

namespace breach::database {
namespace {

using Json = nlohmann::json;

constexpr const char* kConventions =
    "SI; e^{+i omega t}; DOF surge, sway, heave, roll, pitch, yaw about reference_point_m (earth-aligned, waterplane z "
    "= 0); "
    "excitation per metre of wave amplitude, complex [re, im]; heading from +x towards +y";

Json Matrix(const core::Matrix66& m) {
  Json j = Json::array();
  for (int i = 0; i < 6; ++i) {
    Json row = Json::array();
    for (int k = 0; k < 6; ++k) row.push_back(m(i, k));
    j.push_back(row);
  }
  return j;
}

Json ComplexColumns(const core::Matrix6Xcd& m) {
  Json j = Json::array();
  for (Eigen::Index h = 0; h < m.cols(); ++h) {
    Json col = Json::array();
    for (int i = 0; i < 6; ++i) col.push_back({m(i, h).real(), m(i, h).imag()});
    j.push_back(col);
  }
  return j;
}

Json SanityJson(const bem::SanityFigures& s) {
  auto dof = [](int j) { return j < 0 ? Json() : Json(std::string(core::kDofNames[static_cast<std::size_t>(j)])); };
  return {{"ok", s.ok()},
          {"added_mass_asymmetry", s.added_mass_asymmetry},
          {"damping_asymmetry", s.damping_asymmetry},
          {"damping_min_eigenvalue", s.damping_min_eigenvalue},
          {"energy_error", s.energy_error},
          {"energy_dof", dof(s.energy_dof)},
          {"haskind_error", s.haskind_error},
          {"haskind_dof", dof(s.haskind_dof)},
          {"failures", s.failures}};
}

Json FrequencyJson(const bem::FrequencyRecord& rec, bool stored, const std::vector<core::Vec3>& field) {
  const bem::FrequencyResult& r = rec.result;
  Json f;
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
    const bem::FieldResult& fr = *rec.field;
    Json pts = Json::array();
    auto row = [](const Eigen::MatrixXcd& m, Eigen::Index i) {
      Json out = Json::array();
      for (Eigen::Index h = 0; h < m.cols(); ++h) out.push_back({m(i, h).real(), m(i, h).imag()});
      return out;
    };
    for (std::size_t p = 0; p < field.size(); ++p) {
      const auto ii = static_cast<Eigen::Index>(p);
      Json q;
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
  }
  f["damping_far_field"] = Matrix(r.damping_far_field);
  f["sanity"] = SanityJson(rec.sanity);
  f["rcond"] = r.rcond;
  f["solver"] = {{"name", r.solver}};
  if (r.solver == "hmatrix")
    f["solver"].update({{"compression_tolerance", r.compression_tolerance},
                        {"max_rank", r.max_rank},
                        {"operator_bytes", r.operator_bytes},
                        {"compression_ratio", r.compression_ratio},
                        {"residual", r.residual}});
  f["seconds"] = {{"assembly", r.assembly_s}, {"factor", r.factor_s}, {"solve", r.solve_s}};
  f["from_checkpoint"] = stored;
  return f;
}

// Arrays in C order: [frequency][row][column] and [frequency][dof][heading]; complex values as
// separate re and im datasets (docs/formats.md).
void WriteHdf5(const std::string& path, const bem::Sweep& sweep, const bem::SweepResult& result,
               const BemRunInfo& info) {
  const bem::SweepSpec& spec = sweep.spec();
  const bem::BemOptions& o = spec.options;
  const std::vector<core::Vec3>& field = spec.field_points_m;
  const auto& recs = result.frequencies;
  H5Writer h5(path);
  const auto nw = static_cast<std::uint64_t>(recs.size()), nh = static_cast<std::uint64_t>(o.headings_rad.size());
  std::vector<double> w, k;
  for (const auto& r : recs) {
    w.push_back(r.result.omega_rad_s);
    k.push_back(r.result.wavenumber_per_m);
  }
  h5.Dataset("omega_rad_s", {nw}, w, "rad/s");
  h5.Dataset("wavenumber_per_m", {nw}, k, "1/m");
  h5.Dataset("heading_rad", {nh}, o.headings_rad, "rad");
  auto mat = [](const core::Matrix66& m, std::vector<double>& out) {
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) out.push_back(m(r, c));
  };
  std::vector<double> am, bd;
  for (const auto& r : recs) {
    mat(r.result.added_mass, am);
    mat(r.result.damping, bd);
  }
  const char* mass_units = "kg, kg m, kg m^2 (by DOF pair)";
  h5.Dataset("added_mass", {nw, 6, 6}, am, mass_units);
  h5.Dataset("damping", {nw, 6, 6}, bd, "kg/s, kg m/s, kg m^2/s (by DOF pair)");
  std::vector<double> bff;
  for (const auto& r : recs) mat(r.result.damping_far_field, bff);
  h5.Dataset("damping_far_field", {nw, 6, 6}, bff, "kg/s, kg m/s, kg m^2/s (by DOF pair)");
  // The sanity figures per frequency (sanity.h); `ok` 1 where all hold.
  std::vector<double> s_ok, s_as_a, s_as_b, s_eig, s_en, s_hk;
  for (const auto& r : recs) {
    s_ok.push_back(r.sanity.ok() ? 1.0 : 0.0);
    s_as_a.push_back(r.sanity.added_mass_asymmetry);
    s_as_b.push_back(r.sanity.damping_asymmetry);
    s_eig.push_back(r.sanity.damping_min_eigenvalue);
    s_en.push_back(r.sanity.energy_error);
    s_hk.push_back(r.sanity.haskind_error);
  }
  h5.Dataset("sanity/ok", {nw}, s_ok, "1");
  h5.Dataset("sanity/added_mass_asymmetry", {nw}, s_as_a, "1");
  h5.Dataset("sanity/damping_asymmetry", {nw}, s_as_b, "1");
  h5.Dataset("sanity/damping_min_eigenvalue", {nw}, s_eig, "1");
  h5.Dataset("sanity/energy_error", {nw}, s_en, "1");
  h5.Dataset("sanity/haskind_error", {nw}, s_hk, "1");
  std::vector<double> a0, ai;
  mat(result.limits.zero, a0);
  mat(result.limits.infinite, ai);
  if (result.limits.computed) {
    h5.Dataset("added_mass_zero_frequency", {6, 6}, a0, mass_units);
    h5.Dataset("added_mass_infinite_frequency", {6, 6}, ai, mass_units);
  } else {
    h5.Attribute("/", "frequency_limits", std::string("not computed (breach bem --no-limits)"));
  }
  // One complex 6 x headings array per frequency, [frequency][dof][heading].
  auto complex_set = [&](const std::string& name,
                         const std::function<const core::Matrix6Xcd*(const bem::FrequencyRecord&)>& get,
                         const std::string& units) {
    std::vector<double> re, im;
    std::uint64_t count = 0;
    for (const auto& rec : recs) {
      const core::Matrix6Xcd* m = get(rec);
      if (!m) continue;
      ++count;
      for (int d = 0; d < 6; ++d)
        for (Eigen::Index h = 0; h < m->cols(); ++h) {
          re.push_back((*m)(d, h).real());
          im.push_back((*m)(d, h).imag());
        }
    }
    if (count == 0) return;
    h5.Dataset(name + "/re", {count, 6, nh}, re, units);
    h5.Dataset(name + "/im", {count, 6, nh}, im, units);
  };
  const std::string force_units = "N/m, N m/m (per metre of wave amplitude)";
  complex_set(
      "excitation", [](const bem::FrequencyRecord& r) { return &r.result.excitation; }, force_units);
  complex_set(
      "froude_krylov", [](const bem::FrequencyRecord& r) { return &r.result.froude_krylov; }, force_units);
  complex_set(
      "diffraction", [](const bem::FrequencyRecord& r) { return &r.result.diffraction; }, force_units);
  complex_set(
      "haskind", [](const bem::FrequencyRecord& r) { return &r.result.haskind; }, force_units);
  complex_set(
      "rao", [](const bem::FrequencyRecord& r) { return r.rao ? &*r.rao : nullptr; }, "m/m, rad/m");
  if (spec.mass) {
    std::vector<double> mm;
    mat(*spec.mass, mm);
    h5.Dataset("mass_matrix", {6, 6}, mm, mass_units);
  }
  if (spec.stiffness) {
    std::vector<double> cc;
    mat(*spec.stiffness, cc);
    h5.Dataset("hydrostatic_stiffness", {6, 6}, cc, "N/m, N, N m (by DOF pair)");
  }
  if (!field.empty()) {
    std::vector<double> pts;
    for (const auto& p : field) pts.insert(pts.end(), {p.x(), p.y(), p.z()});
    h5.Dataset("field/point_m", {static_cast<std::uint64_t>(field.size()), 3}, pts, "m");
    auto put = [&](const std::string& name, Eigen::MatrixXcd bem::FieldResult::*member, const std::string& units) {
      std::vector<double> re, im;
      for (const auto& rec : recs) {
        if (!rec.field) continue;
        const Eigen::MatrixXcd& m = (*rec.field).*member;
        for (Eigen::Index i = 0; i < m.rows(); ++i)
          for (Eigen::Index h = 0; h < m.cols(); ++h) {
            re.push_back(m(i, h).real());
            im.push_back(m(i, h).imag());
          }
      }
      if (re.empty()) return;
      h5.Dataset("field/" + name + "/re", {nw, static_cast<std::uint64_t>(field.size()), nh}, re, units);
      h5.Dataset("field/" + name + "/im", {nw, static_cast<std::uint64_t>(field.size()), nh}, im, units);
    };
    put("pressure_fixed", &bem::FieldResult::p_fixed, "Pa/m");
    put("pressure_free", &bem::FieldResult::p_free, "Pa/m");
    put("elevation_fixed", &bem::FieldResult::eta_fixed, "m/m (meaningful on z = 0)");
    put("elevation_free", &bem::FieldResult::eta_free, "m/m (meaningful on z = 0)");
  }
  const core::Vec3& reference = o.reference_point_m;
  h5.Attribute("/", "conventions", kConventions);
  h5.Attribute("/", "input", info.input);
  h5.Attribute("/", "program", "breach bem " + info.version);
  h5.Attribute("/", "rho_kg_m3", o.rho_kg_m3);
  h5.Attribute("/", "g_m_s2", o.gravity_m_s2);
  h5.Attribute("/", "water_depth_m", o.depth_m);  // inf: deep water
  h5.Attribute("/", "reference_point_x_m", reference.x());
  h5.Attribute("/", "reference_point_y_m", reference.y());
  h5.Attribute("/", "reference_point_z_m", reference.z());
  h5.Attribute("/", "panels", static_cast<double>(sweep.num_panels()));
  h5.Attribute("/", "lid_panels", static_cast<double>(sweep.num_lid_panels()));
  h5.Attribute("/", "symmetry_planes", sweep.symmetry().Name());
  h5.Attribute("/", "formulation", bem::FormulationName(o.formulation));
  // The linear solver and, for the H-matrix, its tolerance and the largest rank, operator memory
  // and residual over the frequencies.
  h5.Attribute("/", "solver", sweep.solver().compressed() ? "hmatrix" : "dense");
  if (sweep.solver().compressed()) {
    double rank = 0.0, bytes = 0.0, residual = 0.0;
    for (const auto& r : recs) {
      rank = std::max(rank, static_cast<double>(r.result.max_rank));
      bytes = std::max(bytes, r.result.operator_bytes);
      residual = std::max(residual, r.result.residual);
    }
    h5.Attribute("/", "compression_tolerance", o.compression_tolerance);
    h5.Attribute("/", "solver_max_rank", rank);
    h5.Attribute("/", "solver_operator_bytes", bytes);
    h5.Attribute("/", "solver_max_residual", residual);
  }
  h5.Commit();
}

}  // namespace

Json BemResultJson(const bem::Sweep& sweep, const bem::SweepResult& result, const BemRunInfo& info) {
  const bem::SweepSpec& spec = sweep.spec();
  const bem::BemOptions& o = spec.options;
  const core::Vec3& reference = o.reference_point_m;
  Json j;
  j["input"] = info.input;
  j["conventions"] = kConventions;
  j["rho_kg_m3"] = o.rho_kg_m3;
  j["g_m_s2"] = o.gravity_m_s2;
  j["reference_point_m"] = {reference.x(), reference.y(), reference.z()};
  j["depth_m"] = o.finite_depth() ? Json(o.depth_m) : Json();  // null: infinite depth
  j["panels"] = sweep.num_panels();
  j["lid_panels"] = sweep.num_lid_panels();
  j["symmetry_planes"] = sweep.symmetry().Name();
  j["formulation"] = bem::FormulationName(o.formulation);
  j["solver"] = sweep.solver().compressed() ? "hmatrix" : "dense";
  if (sweep.solver().compressed()) j["compression_tolerance"] = o.compression_tolerance;
  Json hd = Json::array();
  for (double h : o.headings_rad) hd.push_back(core::RadToDeg(h));
  j["headings_deg"] = hd;
  j["added_mass_zero_frequency"] = result.limits.computed ? Matrix(result.limits.zero) : Json();
  j["added_mass_infinite_frequency"] = result.limits.computed ? Matrix(result.limits.infinite) : Json();
  if (spec.stiffness) j["hydrostatic_stiffness"] = Matrix(*spec.stiffness);
  if (spec.mass) j["mass_matrix"] = Matrix(*spec.mass);
  Json freqs = Json::array();
  for (std::size_t i = 0; i < result.frequencies.size(); ++i)
    freqs.push_back(FrequencyJson(result.frequencies[i], result.from_store[i], spec.field_points_m));
  j["frequencies"] = freqs;
  return j;
}

void WriteBemResult(const std::string& path, const bem::Sweep& sweep, const bem::SweepResult& result,
                    const BemRunInfo& info) {
  const std::string ext = core::FileExtension(path);
  if (ext == "json") {
    const Json j = BemResultJson(sweep, result, info);
    core::WriteFileAtomically(path, [&](std::ostream& os) { os << j.dump(1) << "\n"; });
  } else if (ext == "h5") {
    WriteHdf5(path, sweep, result, info);
  } else {
    throw core::InputError("the result file must end in .json or .h5, found '" + path + "'", {path, 0, 0, -1});
  }
}

BemResultWriter::BemResultWriter(std::string path, const bem::Sweep& sweep, BemRunInfo info)
    : path_(std::move(path)), sweep_(sweep), info_(std::move(info)) {}

}  // namespace breach::database
