// `breach db export`: BEMIO HDF5, WAMIT numeric outputs and CSV from one (condition, heel).
#include "breach/database/export.h"

#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <sstream>

#include "breach/core/atomic_file.h"
#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/database/hdf5.h"

namespace breach::database {
namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9E", v);
  return buf;
}

}  // namespace

BemioProperties BodyPropertiesOf(const DatabaseSlice& s, const std::string& name) {
  BemioProperties p;
  p.name = name;
  const double m = s.mass(0, 0);
  // RigidBodyMass: M(5, 1) = m x_g, M(3, 2) = m y_g, M(4, 0) = m z_g about the reference point.
  if (m > 0.0) p.cg = core::Vec3(s.mass(5, 1), s.mass(3, 2), s.mass(4, 0)) / m;
  p.cb = s.centre_of_buoyancy_m;
  p.displaced_volume_m3 = s.displaced_volume_m3;
  return p;
}

void WriteBemio(const std::string& path, const DatabaseSlice& s, const BemioProperties& body, const RadiationIrf* irf) {
  const std::size_t nw = s.omega_rad_s.size(), nb = s.headings_rad.size();
  const double rho = s.rho_kg_m3, g = s.g_m_s2;
  H5Writer f(path);
  f.StringDataset("/bem_data/code", "breach");
  const std::string sp = "/simulation_parameters/";
  f.Dataset(sp + "g", {1, 1}, {g}, "m/s^2");
  f.Dataset(sp + "rho", {1, 1}, {rho}, "kg/m^3");
  f.Dataset(sp + "scaled", {1, 1}, {0.0}, "1");
  std::vector<double> period(nw), dirs(nb);
  for (std::size_t w = 0; w < nw; ++w) period[w] = 2.0 * core::kPi / s.omega_rad_s[w];
  for (std::size_t b = 0; b < nb; ++b) dirs[b] = core::RadToDeg(s.headings_rad[b]);
  f.Dataset(sp + "w", {nw, 1}, s.omega_rad_s, "rad/s");
  f.Dataset(sp + "T", {nw, 1}, period, "s");
  f.Dataset(sp + "wave_dir", {nb, 1}, dirs, "deg");
  if (std::isfinite(s.depth_m))
    f.Dataset(sp + "water_depth", {1, 1}, {s.depth_m}, "m");
  else
    f.StringDataset(sp + "water_depth", "infinite");
  const std::string pr = "/body1/properties/";
  f.StringDataset(pr + "name", body.name);
  f.Dataset(pr + "body_number", {1, 1}, {1.0}, "1");
  f.Dataset(pr + "cg", {3, 1}, {body.cg.x(), body.cg.y(), body.cg.z()}, "m");
  f.Dataset(pr + "cb", {3, 1}, {body.cb.x(), body.cb.y(), body.cb.z()}, "m");
  f.Dataset(pr + "disp_vol", {1, 1}, {body.displaced_volume_m3}, "m^3");
  f.Dataset(pr + "dof", {1, 1}, {6.0}, "1");
  f.Dataset(pr + "dof_start", {1, 1}, {1.0}, "1");
  f.Dataset(pr + "dof_end", {1, 1}, {6.0}, "1");
  const std::string hc = "/body1/hydro_coeffs/";
  // [i][j][f] = M(i, j) / norm: row i the force, column j the motion (as ReadBemio reads it).
  auto per_omega = [&](const std::vector<core::Matrix66>& m, const std::function<double(std::size_t)>& norm) {
    std::vector<double> d(36 * nw);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        for (std::size_t w = 0; w < nw; ++w) d[(static_cast<std::size_t>(6 * i + j)) * nw + w] = m[w](i, j) / norm(w);
    return d;
  };
  auto one = [](const core::Matrix66& m, double norm) {
    std::vector<double> d(36);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) d[static_cast<std::size_t>(6 * i + j)] = m(i, j) / norm;
    return d;
  };
  f.Dataset(hc + "linear_restoring_stiffness", {6, 6}, one(s.stiffness, rho * g), "C / (rho g)");
  f.Dataset(hc + "added_mass/all", {6, 6, nw}, per_omega(s.added_mass, [&](std::size_t) { return rho; }), "A / rho");
  f.Dataset(hc + "added_mass/inf_freq", {6, 6}, one(s.added_mass_infinite, rho), "A / rho");
  f.Dataset(hc + "radiation_damping/all", {6, 6, nw}, per_omega(s.damping, [&](std::size_t w) { return rho * s.omega_rad_s[w]; }), "B / (rho omega)");
  if (irf && !irf->t_s.empty()) {
    const std::size_t nt = irf->t_s.size();
    std::vector<double> k(36 * nt);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        for (std::size_t t = 0; t < nt; ++t) k[(static_cast<std::size_t>(6 * i + j)) * nt + t] = irf->k[t](i, j) / rho;
    const std::string ir = hc + "radiation_damping/impulse_response_fun/";
    f.Dataset(ir + "K", {6, 6, nt}, k, "K / rho");
    f.Dataset(ir + "t", {nt, 1}, irf->t_s, "s");
    f.Dataset(ir + "w", {nw, 1}, s.omega_rad_s, "rad/s");
  }
  // X / (rho g) per unit wave amplitude, [i][heading][f].
  auto excitation = [&](const std::string& group, const std::vector<core::Matrix6Xcd>& x) {
    std::vector<double> re(6 * nb * nw), im(re.size()), mag(re.size()), ph(re.size());
    for (int i = 0; i < 6; ++i)
      for (std::size_t b = 0; b < nb; ++b)
        for (std::size_t w = 0; w < nw; ++w) {
          const std::complex<double> v = x[w](i, static_cast<Eigen::Index>(b)) / (rho * g);
          const std::size_t at = (static_cast<std::size_t>(i) * nb + b) * nw + w;
          re[at] = v.real();
          im[at] = v.imag();
          mag[at] = std::abs(v);
          ph[at] = std::arg(v);
        }
    f.Dataset(group + "re", {6, nb, nw}, re, "X / (rho g)");
    f.Dataset(group + "im", {6, nb, nw}, im, "X / (rho g)");
    f.Dataset(group + "mag", {6, nb, nw}, mag, "|X| / (rho g)");
    f.Dataset(group + "phase", {6, nb, nw}, ph, "rad");
  };
  excitation(hc + "excitation/", s.excitation);
  excitation(hc + "excitation/scattering/", s.diffraction);
  excitation(hc + "excitation/froude-krylov/", s.froude_krylov);
  f.Attribute("/", "written_by", s.program + " (breach db export --format bemio)");
  f.Attribute("/", "source", s.file + ", condition " + s.condition + ", heel " + std::to_string(core::RadToDeg(s.heel_rad)) + " deg");
  f.Attribute("/", "note", "values normalised as BEMIO stores them (A / rho, B / (rho omega), C and X / (rho g), K / rho); the units attributes name the normalisation; time convention e^{+i omega t}");
  f.Commit();
}

std::vector<std::string> WriteWamit(const std::string& stem, const DatabaseSlice& s) {
  const std::size_t nw = s.omega_rad_s.size(), nb = s.headings_rad.size();
  const double rho = s.rho_kg_m3, g = s.g_m_s2;
  std::vector<std::string> written;
  auto pairs = [](const core::Matrix66& m, const std::function<void(int, int, double)>& row) {
    const double scale = m.cwiseAbs().maxCoeff();
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        if (std::abs(m(i, j)) > 1e-12 * scale || i == j) row(i, j, m(i, j));
  };
  {
    std::ostringstream o;
    // PER = -1: omega = 0, PER = 0: omega = infinity (A only); then the periods, longest first.
    pairs(s.added_mass_zero, [&](int i, int j, double a) { o << Num(-1.0) << ' ' << i + 1 << ' ' << j + 1 << ' ' << Num(a / rho) << '\n'; });
    pairs(s.added_mass_infinite, [&](int i, int j, double a) { o << Num(0.0) << ' ' << i + 1 << ' ' << j + 1 << ' ' << Num(a / rho) << '\n'; });
    for (std::size_t w = 0; w < nw; ++w) {
      const double omega = s.omega_rad_s[w], per = 2.0 * core::kPi / omega;
      core::Matrix66 both = s.added_mass[w].cwiseAbs() + s.damping[w].cwiseAbs();
      const double scale = both.maxCoeff();
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
          if (both(i, j) > 1e-12 * scale || i == j)
            o << Num(per) << ' ' << i + 1 << ' ' << j + 1 << ' ' << Num(s.added_mass[w](i, j) / rho) << ' ' << Num(s.damping[w](i, j) / (rho * omega)) << '\n';
    }
    core::WriteFileAtomically(stem + ".1", [&](std::ostream& out) { out << o.str(); });
    written.push_back(stem + ".1");
  }
  auto per_heading = [&](const std::string& ext, const std::vector<core::Matrix6Xcd>& x, const std::function<double(int)>& norm) {
    std::ostringstream o;
    for (std::size_t w = 0; w < nw; ++w)
      for (std::size_t b = 0; b < nb; ++b)
        for (int i = 0; i < 6; ++i) {
          const std::complex<double> v = x[w](i, static_cast<Eigen::Index>(b)) / norm(i);
          o << Num(2.0 * core::kPi / s.omega_rad_s[w]) << ' ' << Num(core::RadToDeg(s.headings_rad[b])) << ' ' << i + 1 << ' ' << Num(std::abs(v)) << ' '
            << Num(core::RadToDeg(std::arg(v))) << ' ' << Num(v.real()) << ' ' << Num(v.imag()) << '\n';
        }
    core::WriteFileAtomically(stem + ext, [&](std::ostream& out) { out << o.str(); });
    written.push_back(stem + ext);
  };
  per_heading(".3", s.excitation, [&](int) { return rho * g; });
  if (!s.rao.empty()) per_heading(".4", s.rao, [](int) { return 1.0; });
  {
    std::ostringstream o;
    pairs(s.stiffness, [&](int i, int j, double c) { o << i + 1 << ' ' << j + 1 << ' ' << Num(c / (rho * g)) << '\n'; });
    core::WriteFileAtomically(stem + ".hst", [&](std::ostream& out) { out << o.str(); });
    written.push_back(stem + ".hst");
  }
  return written;
}

std::vector<std::string> WriteCsv(const std::string& stem, const DatabaseSlice& s) {
  const std::size_t nw = s.omega_rad_s.size(), nb = s.headings_rad.size();
  std::vector<std::string> written;
  {
    std::ostringstream o;
    o << "omega_rad_s";
    for (const char* q : {"A", "B"})
      for (int i = 1; i <= 6; ++i)
        for (int j = 1; j <= 6; ++j) o << ',' << q << i << j;
    o << '\n';
    for (std::size_t w = 0; w < nw; ++w) {
      o << Num(s.omega_rad_s[w]);
      for (const auto* m : {&s.added_mass[w], &s.damping[w]})
        for (int i = 0; i < 6; ++i)
          for (int j = 0; j < 6; ++j) o << ',' << Num((*m)(i, j));
      o << '\n';
    }
    core::WriteFileAtomically(stem + "-radiation.csv", [&](std::ostream& out) { out << o.str(); });
    written.push_back(stem + "-radiation.csv");
  }
  {
    std::ostringstream o;
    o << "omega_rad_s,heading_deg";
    for (int i = 1; i <= 6; ++i) o << ",X" << i << "_re,X" << i << "_im";
    o << '\n';
    for (std::size_t w = 0; w < nw; ++w)
      for (std::size_t b = 0; b < nb; ++b) {
        o << Num(s.omega_rad_s[w]) << ',' << Num(core::RadToDeg(s.headings_rad[b]));
        for (int i = 0; i < 6; ++i) o << ',' << Num(s.excitation[w](i, static_cast<Eigen::Index>(b)).real()) << ',' << Num(s.excitation[w](i, static_cast<Eigen::Index>(b)).imag());
        o << '\n';
      }
    core::WriteFileAtomically(stem + "-excitation.csv", [&](std::ostream& out) { out << o.str(); });
    written.push_back(stem + "-excitation.csv");
  }
  return written;
}

}  // namespace breach::database
