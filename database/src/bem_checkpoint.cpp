#include "breach/database/bem_checkpoint.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "breach/core/atomic_file.h"
#include "breach/core/error.h"
#include "breach/core/mesh.h"

namespace breach::database {
namespace {

constexpr const char* kFormat = "breach bem checkpoint 2";

using Json = nlohmann::json;
using bem::Complex;

// Doubles are written as JSON numbers, which round-trip exactly (shortest representation).
Json ToJson(const core::Matrix66& m) {
  Json j = Json::array();
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) j.push_back(m(r, c));
  return j;
}

core::Matrix66 Matrix6(const Json& j) {
  if (!j.is_array() || j.size() != 36) throw std::invalid_argument("a 6x6 matrix needs 36 numbers");
  core::Matrix66 m;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) m(r, c) = j.at(static_cast<std::size_t>(6 * r + c)).get<double>();
  return m;
}

// Complex matrices, column-major: {"rows", "cols", "re", "im"}.
Json ToJson(const Eigen::MatrixXcd& m) {
  Json re = Json::array(), im = Json::array();
  for (Eigen::Index c = 0; c < m.cols(); ++c)
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      re.push_back(m(r, c).real());
      im.push_back(m(r, c).imag());
    }
  return {{"rows", m.rows()}, {"cols", m.cols()}, {"re", re}, {"im", im}};
}

Eigen::MatrixXcd ComplexMatrix(const Json& j) {
  const auto rows = j.at("rows").get<Eigen::Index>(), cols = j.at("cols").get<Eigen::Index>();
  const Json &re = j.at("re"), &im = j.at("im");
  if (rows < 0 || cols < 0 || re.size() != static_cast<std::size_t>(rows * cols) || im.size() != re.size())
    throw std::invalid_argument("a complex matrix's re and im need rows x cols numbers");
  Eigen::MatrixXcd m(rows, cols);
  std::size_t k = 0;
  for (Eigen::Index c = 0; c < cols; ++c)
    for (Eigen::Index r = 0; r < rows; ++r, ++k) m(r, c) = Complex(re.at(k).get<double>(), im.at(k).get<double>());
  return m;
}

core::Matrix6Xcd Matrix6X(const Json& j) {
  const Eigen::MatrixXcd m = ComplexMatrix(j);
  if (m.rows() != 6) throw std::invalid_argument("a force matrix needs 6 rows");
  return m;
}

Json ToJson(const bem::FrequencyRecord& rec) {
  const bem::FrequencyResult& r = rec.result;
  Json j = {{"omega_rad_s", r.omega_rad_s},
            {"wavenumber_per_m", r.wavenumber_per_m},
            {"added_mass", ToJson(r.added_mass)},
            {"damping", ToJson(r.damping)},
            {"froude_krylov", ToJson(Eigen::MatrixXcd(r.froude_krylov))},
            {"diffraction", ToJson(Eigen::MatrixXcd(r.diffraction))},
            {"haskind", ToJson(Eigen::MatrixXcd(r.haskind))},
            {"excitation", ToJson(Eigen::MatrixXcd(r.excitation))},
            {"damping_far_field", ToJson(r.damping_far_field)},
            {"haskind_peak", std::vector<double>(r.haskind_peak.data(), r.haskind_peak.data() + 6)},
            {"rcond", r.rcond},
            {"solver", {{"name", r.solver},
                        {"compression_tolerance", r.compression_tolerance},
                        {"max_rank", r.max_rank},
                        {"operator_bytes", r.operator_bytes},
                        {"compression_ratio", r.compression_ratio},
                        {"residual", r.residual}}},
            {"seconds", {r.assembly_s, r.factor_s, r.solve_s}}};
  if (rec.rao) j["rao"] = ToJson(Eigen::MatrixXcd(*rec.rao));
  if (rec.field) {
    j["field"] = {{"pressure_fixed", ToJson(rec.field->p_fixed)},
                  {"pressure_free", ToJson(rec.field->p_free)},
                  {"elevation_fixed", ToJson(rec.field->eta_fixed)},
                  {"elevation_free", ToJson(rec.field->eta_free)}};
  }
  return j;
}

bem::FrequencyRecord Record(const Json& j) {
  bem::FrequencyRecord rec;
  bem::FrequencyResult& r = rec.result;
  r.omega_rad_s = j.at("omega_rad_s").get<double>();
  r.wavenumber_per_m = j.at("wavenumber_per_m").get<double>();
  r.added_mass = Matrix6(j.at("added_mass"));
  r.damping = Matrix6(j.at("damping"));
  r.froude_krylov = Matrix6X(j.at("froude_krylov"));
  r.diffraction = Matrix6X(j.at("diffraction"));
  r.haskind = Matrix6X(j.at("haskind"));
  r.excitation = Matrix6X(j.at("excitation"));
  r.damping_far_field = Matrix6(j.at("damping_far_field"));
  const auto peak = j.at("haskind_peak").get<std::vector<double>>();
  if (peak.size() != 6) throw std::invalid_argument("haskind_peak needs 6 numbers");
  for (int d = 0; d < 6; ++d) r.haskind_peak[d] = peak[static_cast<std::size_t>(d)];
  r.rcond = j.at("rcond").get<double>();
  if (j.contains("solver")) {
  const Json& sv = j.at("solver");
  r.solver = sv.at("name").get<std::string>();
  r.compression_tolerance = sv.at("compression_tolerance").get<double>();
  r.max_rank = sv.at("max_rank").get<int>();
  r.operator_bytes = sv.at("operator_bytes").get<double>();
  r.compression_ratio = sv.at("compression_ratio").get<double>();
  r.residual = sv.at("residual").get<double>();
  }
  const Json& s = j.at("seconds");
  r.assembly_s = s.at(0).get<double>();
  r.factor_s = s.at(1).get<double>();
  r.solve_s = s.at(2).get<double>();
  if (j.contains("rao")) rec.rao = Matrix6X(j.at("rao"));
  if (j.contains("field")) {
    const Json& f = j.at("field");
    rec.field = bem::FieldResult{ComplexMatrix(f.at("pressure_fixed")), ComplexMatrix(f.at("pressure_free")), ComplexMatrix(f.at("elevation_fixed")),
                               ComplexMatrix(f.at("elevation_free"))};
  }
  return rec;
}

}  // namespace

Json SweepKey(const bem::Sweep& sweep, const std::string& program) {
  const bem::SweepSpec& spec = sweep.spec();
  const bem::BemOptions& o = spec.options;
  const core::Vec3& reference = o.reference_point_m;
  Json key;
  key["program"] = program;
  key["geometry"] = sweep.thin().num_panels() == 0 ? core::GeometryHash({&sweep.wetted(), &sweep.lid()})
                                                    : core::GeometryHash({&sweep.wetted(), &sweep.lid(), &sweep.thin()});
  key["panels"] = sweep.num_panels();
  key["lid_panels"] = sweep.num_lid_panels();
  key["rho_kg_m3"] = o.rho_kg_m3;
  key["g_m_s2"] = o.gravity_m_s2;
  key["depth_m"] = o.finite_depth() ? Json(o.depth_m) : Json();
  key["reference_point_m"] = {reference.x(), reference.y(), reference.z()};
  key["headings_rad"] = o.headings_rad;
  Json fp = Json::array();
  for (const auto& p : spec.field_points_m) fp.push_back({p.x(), p.y(), p.z()});
  key["field_points_m"] = fp;
  key["symmetry_planes"] = sweep.symmetry().Name();
  key["formulation"] = bem::FormulationName(o.formulation);
  key["solver"] = sweep.solver().compressed() ? "hmatrix" : "dense";
  if (sweep.solver().compressed()) key["compression_tolerance"] = o.compression_tolerance;
  key["mass_matrix"] = spec.mass ? Json(std::vector<double>(spec.mass->data(), spec.mass->data() + 36)) : Json();
  key["hydrostatic_stiffness"] = spec.stiffness ? Json(std::vector<double>(spec.stiffness->data(), spec.stiffness->data() + 36)) : Json();
  return key;
}

BemCheckpoint::BemCheckpoint(std::string path, Json key, bool restart, bool keep_when_finished)
    : path_(std::move(path)), key_(std::move(key)), keep_(keep_when_finished) {
  std::error_code ec;
  if (restart || !std::filesystem::exists(path_, ec)) return;
  const std::string remedy = "; delete it or rerun with --restart to discard it";
  Json j;
  {
    std::ifstream in(path_, std::ios::binary);
    if (!in) throw core::InputError("cannot read the checkpoint" + remedy, {path_});
    std::stringstream buffer;
    buffer << in.rdbuf();
    try {
      j = Json::parse(buffer.str());
    } catch (const Json::parse_error& e) {
      throw core::InputError("not a readable checkpoint (not valid JSON)" + remedy,
                             {path_, 0, 0, static_cast<std::int64_t>(e.byte)});
    }
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormat)
    throw core::InputError(std::string("expected a checkpoint with \"format\": \"") + kFormat + "\", found " +
                               (j.is_object() && j.contains("format") ? j["format"].dump() : std::string("none")) + remedy,
                           {path_});
  const Json& old_key = j.contains("run") ? j["run"] : Json();
  if (old_key != key_) {
    std::string differs;
    for (const auto& [name, value] : key_.items())
      if (!old_key.is_object() || !old_key.contains(name) || old_key[name] != value) differs += (differs.empty() ? "" : ", ") + name;
    if (old_key.is_object())
      for (const auto& [name, value] : old_key.items())
        if (!key_.contains(name)) differs += (differs.empty() ? "" : ", ") + name;
    throw core::InputError("the checkpoint was written by a different run (it differs in: " + differs +
                               "); rerun that command to finish it" + remedy,
                           {path_});
  }
  try {
    if (j.contains("added_mass_zero_frequency"))
      limits_ = bem::FrequencyLimits{Matrix6(j.at("added_mass_zero_frequency")), Matrix6(j.at("added_mass_infinite_frequency"))};
    for (const Json& f : j.at("frequencies")) done_.push_back(Record(f));
  } catch (const std::exception& e) {
    throw core::InputError("a damaged checkpoint (" + std::string(e.what()) + ")" + remedy, {path_});
  }
  loaded_ = done_.size();
}

void BemCheckpoint::Absorb(const std::string& other_path) {
  const BemCheckpoint other(other_path, key_, false, true);
  bool changed = false;
  if (!limits_ && other.limits_) limits_ = other.limits_, changed = true;
  for (const auto& r : other.done_)
    if (!Find(r.result.omega_rad_s)) done_.push_back(r), changed = true;
  if (changed) Save();
}

void BemCheckpoint::OnLimits(const bem::FrequencyLimits& limits, bool stored, double) {
  if (stored) return;
  limits_ = limits;
  Save();
}

const bem::FrequencyRecord* BemCheckpoint::Find(double omega) const {
  for (const auto& r : done_)
    if (r.result.omega_rad_s == omega) return &r;
  return nullptr;
}

void BemCheckpoint::OnFrequency(const bem::FrequencyRecord& record, bool stored, std::size_t, std::size_t) {
  if (stored) return;
  done_.push_back(record);
  Save();
}

void BemCheckpoint::Save() const {
  Json j = {{"format", kFormat}, {"run", key_}};
  if (limits_) {
    j["added_mass_zero_frequency"] = ToJson(limits_->zero);
    j["added_mass_infinite_frequency"] = ToJson(limits_->infinite);
  }
  Json f = Json::array();
  for (const auto& r : done_) f.push_back(ToJson(r));
  j["frequencies"] = f;
  core::WriteFileAtomically(path_, [&](std::ostream& os) { os << j.dump() << "\n"; });
}

void BemCheckpoint::OnFinished(const bem::SweepResult&) {
  if (keep_) return;
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

}  // namespace breach::database
