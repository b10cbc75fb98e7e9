#include "breach/database/bemio.h"

#include <cmath>
#include <complex>
#include <numbers>

#include "breach/core/error.h"
#include "breach/database/hdf5.h"

namespace breach::database {
namespace {

// A dataset of exactly `count` values (any shape whose product is count).
H5Array Read(const std::string& file, const std::string& path, std::size_t count, const std::string& expected) {
  H5Array a = ReadDataset(file, path);
  if (a.data.size() != count) {
    std::string shape;
    for (auto s : a.shape) shape += (shape.empty() ? "" : " x ") + std::to_string(s);
    throw core::InputError("BEMIO dataset '" + path + "': expected " + expected + ", found " + (shape.empty() ? "a scalar" : shape),
                           {file});
  }
  return a;
}

core::Matrix66 Matrix(const H5Array& a, std::size_t offset, std::size_t stride, double scale) {
  core::Matrix66 m;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) m(i, j) = scale * a.data[(static_cast<std::size_t>(6 * i + j)) * stride + offset];
  return m;
}

// Whether every level of the path exists (H5Lexists needs the groups above it).
bool HasPath(const std::string& file, const std::string& path) {
  std::size_t at = 0;
  while (true) {
    const std::size_t slash = path.find('/', at);
    if (!HasDataset(file, path.substr(0, slash))) return false;
    if (slash == std::string::npos) return true;
    at = slash + 1;
  }
}

}  // namespace

BemioBody ReadBemio(const std::string& path) {
  BemioBody b;
  b.file = path;
  try {
    b.code = ReadStringDataset(path, "/bem_data/code");
  } catch (const core::InputError&) {
    b.code = "unknown";  // a variable-length string or absent: not needed for the numbers
  }
  b.rho_kg_m3 = Read(path, "simulation_parameters/rho", 1, "one value").data[0];
  b.g_m_s2 = Read(path, "simulation_parameters/g", 1, "one value").data[0];
  if (!(b.rho_kg_m3 > 0.0) || !(b.g_m_s2 > 0.0))
    throw core::InputError("BEMIO: rho and g must be positive, found " + std::to_string(b.rho_kg_m3) + " and " +
                               std::to_string(b.g_m_s2),
                           {path});
  const H5Array w = ReadDataset(path, "simulation_parameters/w");
  b.omega_rad_s = w.data;
  for (std::size_t k = 1; k < b.omega_rad_s.size(); ++k)
    if (!(b.omega_rad_s[k] > b.omega_rad_s[k - 1]))
      throw core::InputError("BEMIO dataset 'simulation_parameters/w': the frequencies must ascend, found " +
                                 std::to_string(b.omega_rad_s[k]) + " after " + std::to_string(b.omega_rad_s[k - 1]),
                             {path});
  const std::size_t nf = b.omega_rad_s.size();
  if (nf < 2) throw core::InputError("BEMIO dataset 'simulation_parameters/w': at least two frequencies are needed", {path});
  const std::string h = "body1/hydro_coeffs/";
  const std::string per_f = "6 x 6 x " + std::to_string(nf) + " values (one body of six DOFs)";
  const H5Array a = Read(path, h + "added_mass/all", 36 * nf, per_f);
  const H5Array bd = Read(path, h + "radiation_damping/all", 36 * nf, per_f);
  for (std::size_t f = 0; f < nf; ++f) {
    b.added_mass.push_back(Matrix(a, f, nf, b.rho_kg_m3));
    b.damping.push_back(Matrix(bd, f, nf, b.rho_kg_m3 * b.omega_rad_s[f]));
  }
  b.added_mass_infinite = Matrix(Read(path, h + "added_mass/inf_freq", 36, "6 x 6 values"), 0, 1, b.rho_kg_m3);
  b.stiffness = Matrix(Read(path, h + "linear_restoring_stiffness", 36, "6 x 6 values"), 0, 1, b.rho_kg_m3 * b.g_m_s2);
  try {
    const H5Array t = ReadDataset(path, h + "radiation_damping/impulse_response_fun/t");
    const H5Array k = Read(path, h + "radiation_damping/impulse_response_fun/K", 36 * t.data.size(), "6 x 6 x (IRF samples)");
    b.irf_t_s = t.data;
    for (std::size_t s = 0; s < t.data.size(); ++s) b.irf.push_back(Matrix(k, s, t.data.size(), b.rho_kg_m3));
  } catch (const core::InputError&) {
    b.irf_t_s.clear();  // optional: breach computes its own from the damping
    b.irf.clear();
  }
  // Headings and excitation.
  if (HasPath(path, "simulation_parameters/wave_dir")) {
    for (double d : ReadDataset(path, "simulation_parameters/wave_dir").data) b.headings_rad.push_back(d * std::numbers::pi / 180.0);
    b.headings_given = true;
  } else {
    b.headings_rad = {0.0};
  }
  const std::size_t nh = b.headings_rad.size();
  const std::string per_h = "6 x " + std::to_string(nh) + " x " + std::to_string(nf) + " values (DOF x heading x frequency)";
  auto excitation = [&](const std::string& group, std::vector<core::Matrix6Xcd>& out) {
    const H5Array re = Read(path, h + group + "re", 6 * nh * nf, per_h);
    const H5Array im = Read(path, h + group + "im", 6 * nh * nf, per_h);
    const double scale = b.rho_kg_m3 * b.g_m_s2;
    for (std::size_t f = 0; f < nf; ++f) {
      core::Matrix6Xcd x(6, static_cast<Eigen::Index>(nh));
      for (std::size_t i = 0; i < 6; ++i)
        for (std::size_t k = 0; k < nh; ++k) {
          const std::size_t at = (i * nh + k) * nf + f;
          x(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = scale * std::complex<double>(re.data[at], im.data[at]);
        }
      out.push_back(x);
    }
  };
  if (HasPath(path, h + "excitation/re")) excitation("excitation/", b.excitation);
  if (HasPath(path, h + "excitation/scattering/re")) excitation("excitation/scattering/", b.scattering);
  return b;
}

bool IsBemioFile(const std::string& path) { return HasPath(path, "body1/hydro_coeffs/added_mass/all"); }

}  // namespace breach::database
