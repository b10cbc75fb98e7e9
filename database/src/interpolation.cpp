#include "breach/database/interpolation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/database/hdf5.h"

namespace breach::database {

namespace {

// The cell [x_i, x_{i+1}] holding x (the last cell for x at the end).
std::size_t Cell(const std::vector<double>& x, double v) {
  const auto it = std::upper_bound(x.begin(), x.end(), v);
  const auto i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - x.begin()) - 1));
  return std::min(i, x.size() - 2);
}

// out += c00 a + c10 b + c01 c + c11 d over n values (the query's inner loop). (GCC's
// target_clones for AVX2 was tried: the dispatch cost more than it saved, 246 against 224 ns.)
inline void Accumulate4(double* out, const double* block, std::size_t n, double c00, double c10, double c01, double c11) {
  for (std::size_t k = 0; k < n; ++k) out[k] += c00 * block[k] + c10 * block[n + k] + c01 * block[2 * n + k] + c11 * block[3 * n + k];
}

// The three-point slope at node k as weights of nodes first, first+1, first+2: the parabola
// through them differentiated at x_k (non-centred at the ends; the secant with two nodes).
HeelOmegaGrid::SlopeRule SlopeAt(const std::vector<double>& x, std::size_t k) {
  HeelOmegaGrid::SlopeRule r;
  const std::size_t n = x.size();
  if (n == 2) {
    const double d = 1.0 / (x[1] - x[0]);
    r.first = 0;
    r.w = {-d, d, 0.0};
    return r;
  }
  r.first = k == 0 ? 0 : (k == n - 1 ? n - 3 : k - 1);
  const double x0 = x[r.first], x1 = x[r.first + 1], x2 = x[r.first + 2], xk = x[k];
  r.w = {((xk - x1) + (xk - x2)) / ((x0 - x1) * (x0 - x2)), ((xk - x0) + (xk - x2)) / ((x1 - x0) * (x1 - x2)),
         ((xk - x0) + (xk - x1)) / ((x2 - x0) * (x2 - x1))};
  return r;
}

}  // namespace

HeelOmegaGrid::HeelOmegaGrid(std::vector<double> heel, std::vector<double> omega, std::size_t n, const std::vector<double>& values, Outside outside)
    : heel_(std::move(heel)), omega_(std::move(omega)), n_(n), values_(values), outside_(outside) {
  if (heel_.empty() || omega_.size() < 2) throw core::InputError("interpolation: need at least one heel and two frequencies");
  for (std::size_t k = 1; k < heel_.size(); ++k)
    if (!(heel_[k] > heel_[k - 1])) throw core::InputError("interpolation: the heels must increase");
  for (std::size_t k = 1; k < omega_.size(); ++k)
    if (!(omega_[k] > omega_[k - 1])) throw core::InputError("interpolation: the frequencies must increase");
  const std::size_t nh = heel_.size(), nw = omega_.size();
  if (values_.size() != nh * nw * n_)
    throw core::InputError("interpolation: " + std::to_string(values_.size()) + " values for a grid of " + std::to_string(nh * nw * n_));
  for (std::size_t k = 0; k < nw; ++k) omega_slopes_.push_back(SlopeAt(omega_, k));
  heel_slopes_.assign(nh * nw * n_, 0.0);
  // Monotone slopes in heel (Fritsch and Butland): zero at a local extremum, else the weighted
  // harmonic mean of the neighbouring secants; one-sided secants at the ends.
  if (nh > 1)
    for (std::size_t w = 0; w < nw; ++w)
      for (std::size_t k = 0; k < n_; ++k)
        for (std::size_t h = 0; h < nh; ++h) {
          auto val = [&](std::size_t hh) { return values_[(hh * nw + w) * n_ + k]; };
          double m = 0.0;
          if (nh == 2) {
            m = (val(1) - val(0)) / (heel_[1] - heel_[0]);
          } else if (h == 0 || h == nh - 1) {
            // The ends: the three-point (non-centred) slope, kept monotone (zero against the
            // end secant's sign, at most three times it where the data turn).
            const std::size_t e = h == 0 ? 0 : nh - 1, i1 = h == 0 ? 1 : nh - 2, i2 = h == 0 ? 2 : nh - 3;
            const double h0 = std::abs(heel_[i1] - heel_[e]), h1 = std::abs(heel_[i2] - heel_[i1]);
            const double s = h == 0 ? 1.0 : -1.0;  // secants in increasing heel
            const double d0 = s * (val(i1) - val(e)) / h0, d1 = s * (val(i2) - val(i1)) / h1;
            m = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
            if (m * d0 <= 0.0) m = 0.0;
            else if (d0 * d1 <= 0.0 && std::abs(m) > 3.0 * std::abs(d0)) m = 3.0 * d0;
          } else {
            const double h0 = heel_[h] - heel_[h - 1], h1 = heel_[h + 1] - heel_[h];
            const double d0 = (val(h) - val(h - 1)) / h0, d1 = (val(h + 1) - val(h)) / h1;
            if (d0 * d1 > 0.0) {
              const double w0 = 2 * h1 + h0, w1 = h1 + 2 * h0;
              m = (w0 + w1) / (w0 / d0 + w1 / d1);
            }
          }
          heel_slopes_[(h * nw + w) * n_ + k] = m;
        }
  // Per heel cell and omega node, the values and heel slopes of both ends side by side: a query
  // then reads four contiguous blocks.
  if (nh > 1) {
    cells_.assign((nh - 1) * nw * 4 * n_, 0.0);
    for (std::size_t h = 0; h + 1 < nh; ++h)
      for (std::size_t w = 0; w < nw; ++w) {
        double* c = &cells_[(h * nw + w) * 4 * n_];
        std::copy_n(&values_[(h * nw + w) * n_], n_, c);
        std::copy_n(&heel_slopes_[(h * nw + w) * n_], n_, c + n_);
        std::copy_n(&values_[((h + 1) * nw + w) * n_], n_, c + 2 * n_);
        std::copy_n(&heel_slopes_[((h + 1) * nw + w) * n_], n_, c + 3 * n_);
      }
  }
}

void HeelOmegaGrid::Evaluate(double heel, double omega, double* out) const {

  auto range = [&](const std::vector<double>& x, double& v, const char* what, const char* unit, double scale) {
    if (v >= x.front() && v <= x.back()) return;
    if (outside_ == Outside::kError || !std::isfinite(v)) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "database: %s %.6g %s lies outside the table (%.6g to %.6g %s)", what, v * scale, unit, x.front() * scale, x.back() * scale, unit);
      throw core::InputError(buf);
    }
    if (!warned_) {
      std::fprintf(stderr, "database: warning: %s %.6g %s outside the table (%.6g to %.6g %s): the nearest edge is used (warned once)\n", what, v * scale, unit,
                   x.front() * scale, x.back() * scale, unit);
      warned_ = true;
    }
    v = std::clamp(v, x.front(), x.back());
  };
  range(heel_, heel, "heel", "deg", 180.0 / core::kPi);
  range(omega_, omega, second_what_.c_str(), second_unit_.c_str(), 1.0);
  const std::size_t nw = omega_.size(), iw = Cell(omega_, omega);
  // Weights of the omega nodes iw-1 .. iw+2: cubic Hermite on [w_i, w_i+1] with the three-point
  // slopes (third order on smooth data); linear in the data, so one set serves all 72 values.
  std::array<double, 4> ww{0.0, 0.0, 0.0, 0.0};
  {
    const double hw = omega_[iw + 1] - omega_[iw], t = (omega - omega_[iw]) / hw;
    const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = hw * t * (1 - t) * (1 - t), h01 = t * t * (3 - 2 * t), h11 = hw * t * t * (t - 1);
    ww[1] += h00;
    ww[2] += h01;
    for (int e = 0; e < 2; ++e) {
      const SlopeRule& r = omega_slopes_[iw + static_cast<std::size_t>(e)];
      const double c = e == 0 ? h10 : h11;
      for (int q = 0; q < 3; ++q) ww[r.first + static_cast<std::size_t>(q) + 1 - iw] += c * r.w[static_cast<std::size_t>(q)];
    }
  }
  // Heel: Hermite on [h_i, h_i+1] with the stored monotone slopes (one node: no heel axis).
  std::size_t ih = 0;
  double g00 = 1.0, g10 = 0.0, g01 = 0.0, g11 = 0.0;
  if (heel_.size() > 1) {
    ih = Cell(heel_, heel);
    const double hh = heel_[ih + 1] - heel_[ih], t = (heel - heel_[ih]) / hh;
    g00 = (1 + 2 * t) * (1 - t) * (1 - t);
    g10 = hh * t * (1 - t) * (1 - t);
    g01 = t * t * (3 - 2 * t);
    g11 = hh * t * t * (t - 1);
  }
  std::fill(out, out + n_, 0.0);
  for (int q = 0; q < 4; ++q) {
    const std::ptrdiff_t node = static_cast<std::ptrdiff_t>(iw) - 1 + q;
    if (ww[static_cast<std::size_t>(q)] == 0.0 || node < 0 || node >= static_cast<std::ptrdiff_t>(nw)) continue;
    const auto wn = static_cast<std::size_t>(node);
    const double c = ww[static_cast<std::size_t>(q)];
    if (heel_.size() > 1) {
      const double* block = &cells_[(ih * nw + wn) * 4 * n_];
      Accumulate4(out, block, n_, c * g00, c * g10, c * g01, c * g11);
    } else {
      const double* v0 = &values_[wn * n_];
      for (std::size_t k = 0; k < n_; ++k) out[k] += c * v0[k];
    }
  }
}

namespace {

std::vector<double> HydroValues(const std::vector<double>& heel, const std::vector<double>& omega, const std::vector<std::vector<core::Matrix66>>& a,
                                const std::vector<std::vector<core::Matrix66>>& b) {
  if (a.size() != heel.size() || b.size() != heel.size()) throw core::InputError("interpolation: one row of matrices per heel expected");
  std::vector<double> v;
  v.reserve(heel.size() * omega.size() * 72);
  for (std::size_t h = 0; h < heel.size(); ++h) {
    if (a[h].size() != omega.size() || b[h].size() != omega.size()) throw core::InputError("interpolation: one matrix per frequency expected");
    for (std::size_t w = 0; w < omega.size(); ++w) {
      v.insert(v.end(), a[h][w].data(), a[h][w].data() + 36);
      v.insert(v.end(), b[h][w].data(), b[h][w].data() + 36);
    }
  }
  return v;
}

// The condition's index among the file's names and their count (InputError naming the file and
// listing them when it is not there).
std::size_t ConditionIndex(const std::string& path, const std::string& condition, std::size_t* count) {
  const std::string names = ReadStringAttribute(path, "/condition", "names");
  std::size_t c = 0, index = static_cast<std::size_t>(-1), start = 0;
  while (start <= names.size()) {
    const std::size_t end = std::min(names.find(',', start), names.size());
    if (names.substr(start, end - start) == condition) index = c;
    ++c;
    start = end + 1;
  }
  if (index == static_cast<std::size_t>(-1))
    throw core::InputError("database " + path + ": no condition '" + condition + "' (it holds: " + names + ")");
  *count = c;
  return index;
}

void PushComplex(std::vector<double>& v, const core::Matrix6Xcd& m, std::size_t nb, const char* what) {
  if (static_cast<std::size_t>(m.cols()) != nb) throw core::InputError(std::string("interpolation: ") + what + ": one column per heading expected");
  for (std::size_t b = 0; b < nb; ++b)
    for (int k = 0; k < 6; ++k) {
      v.push_back(m(k, static_cast<Eigen::Index>(b)).real());
      v.push_back(m(k, static_cast<Eigen::Index>(b)).imag());
    }
}

// Per node: X (re, im per DOF, heading after heading), then the RAOs the same way.
std::vector<double> ExcitationValues(std::size_t nh, std::size_t nw, std::size_t nb, const std::vector<std::vector<core::Matrix6Xcd>>& x,
                                     const std::vector<std::vector<core::Matrix6Xcd>>& rao) {
  if (x.size() != nh || (!rao.empty() && rao.size() != nh)) throw core::InputError("interpolation: one row of excitation (and RAOs) per heel expected");
  std::vector<double> v;
  for (std::size_t h = 0; h < nh; ++h) {
    if (x[h].size() != nw || (!rao.empty() && rao[h].size() != nw)) throw core::InputError("interpolation: one excitation (and RAO) per frequency expected");
    for (std::size_t w = 0; w < nw; ++w) {
      PushComplex(v, x[h][w], nb, "the excitation");
      if (!rao.empty()) PushComplex(v, rao[h][w], nb, "the RAO");
    }
  }
  return v;
}

}  // namespace

HydroTable::HydroTable(std::vector<double> heel, std::vector<double> omega, const std::vector<std::vector<core::Matrix66>>& a,
                       const std::vector<std::vector<core::Matrix66>>& b, Outside outside)
    : grid_(heel, omega, 72, HydroValues(heel, omega, a, b), outside) {}

HydroTable HydroTable::Read(const std::string& path, const std::string& condition, Outside outside) {
  const H5Array heel = ReadDataset(path, "/heel"), omega = ReadDataset(path, "/omega");
  std::size_t c = 0;
  const std::size_t index = ConditionIndex(path, condition, &c);
  const H5Array a = ReadDataset(path, "/added_mass"), b = ReadDataset(path, "/radiation_damping");
  const std::size_t nh = heel.data.size(), nw = omega.data.size();
  const std::vector<std::uint64_t> shape{c, nh, nw, 6, 6};
  if (a.shape != shape || b.shape != shape)
    throw core::InputError("database " + path + ": added_mass or radiation_damping is not (condition, heel, omega, 6, 6)");
  std::vector<std::vector<core::Matrix66>> am(nh, std::vector<core::Matrix66>(nw)), bm(nh, std::vector<core::Matrix66>(nw));
  for (std::size_t h = 0; h < nh; ++h)
    for (std::size_t w = 0; w < nw; ++w)
      for (int j = 0; j < 6; ++j)
        for (int k = 0; k < 6; ++k) {
          const std::size_t at = (((index * nh + h) * nw + w) * 6 + static_cast<std::size_t>(j)) * 6 + static_cast<std::size_t>(k);
          am[h][w](k, j) = a.data[at];  // the file's [radiating j][influenced k]
          bm[h][w](k, j) = b.data[at];
        }
  return HydroTable(heel.data, omega.data, am, bm, outside);
}

void HydroTable::AddedMassDamping(double heel, double omega, core::Matrix66& a, core::Matrix66& b) const {
  std::array<double, 72> out;
  grid_.Evaluate(heel, omega, out.data());
  std::copy(out.begin(), out.begin() + 36, a.data());
  std::copy(out.begin() + 36, out.end(), b.data());
}

ExcitationTable::ExcitationTable(std::vector<double> heel, std::vector<double> omega, std::vector<double> headings,
                                 const std::vector<std::vector<core::Matrix6Xcd>>& x, const std::vector<std::vector<core::Matrix6Xcd>>& rao, Outside outside)
    : headings_(std::move(headings)),
      has_rao_(!rao.empty()),
      grid_(heel, omega, headings_.size() * 12 * (rao.empty() ? 1 : 2), ExcitationValues(heel.size(), omega.size(), headings_.size(), x, rao), outside) {
  if (headings_.empty()) throw core::InputError("interpolation: the excitation needs at least one heading");
}

ExcitationTable ExcitationTable::Read(const std::string& path, const std::string& condition, Outside outside) {
  const H5Array heel = ReadDataset(path, "/heel"), omega = ReadDataset(path, "/omega"), heading = ReadDataset(path, "/heading");
  std::size_t nc = 0;
  const std::size_t c = ConditionIndex(path, condition, &nc);
  const std::size_t nh = heel.data.size(), nw = omega.data.size(), nb = heading.data.size();
  auto read = [&](const std::string& name) {
    const H5Array a = ReadDataset(path, "/" + name);
    if (a.shape != std::vector<std::uint64_t>{nc, nh, nw, nb, 6, 2})
      throw core::InputError("database " + path + ": " + name + " is not (condition, heel, omega, heading, 6, complex)");
    std::vector<std::vector<core::Matrix6Xcd>> out(nh, std::vector<core::Matrix6Xcd>(nw, core::Matrix6Xcd(6, static_cast<Eigen::Index>(nb))));
    for (std::size_t h = 0; h < nh; ++h)
      for (std::size_t w = 0; w < nw; ++w)
        for (std::size_t b = 0; b < nb; ++b)
          for (int k = 0; k < 6; ++k) {
            const std::size_t at = ((((c * nh + h) * nw + w) * nb + b) * 6 + static_cast<std::size_t>(k)) * 2;
            out[h][w](k, static_cast<Eigen::Index>(b)) = {a.data[at], a.data[at + 1]};
          }
    return out;
  };
  const auto x = read("excitation_force");
  const auto rao = HasDataset(path, "/rao") ? read("rao") : std::vector<std::vector<core::Matrix6Xcd>>{};
  return ExcitationTable(heel.data, omega.data, heading.data, x, rao, outside);
}

void ExcitationTable::At(double heel, double omega, core::Matrix6Xcd& x, core::Matrix6Xcd* rao) const {
  std::vector<double> out(grid_.size());
  grid_.Evaluate(heel, omega, out.data());
  const std::size_t nb = headings_.size();
  x.resize(6, static_cast<Eigen::Index>(nb));
  if (rao && has_rao_) rao->resize(6, static_cast<Eigen::Index>(nb));
  for (std::size_t b = 0; b < nb; ++b)
    for (int k = 0; k < 6; ++k) {
      const std::size_t at = b * 12 + static_cast<std::size_t>(k) * 2;
      x(k, static_cast<Eigen::Index>(b)) = {out[at], out[at + 1]};
      if (rao && has_rao_) (*rao)(k, static_cast<Eigen::Index>(b)) = {out[12 * nb + at], out[12 * nb + at + 1]};
    }
}

namespace {

std::vector<double> IrfValues(std::size_t nh, std::size_t nt, const std::vector<std::vector<core::Matrix66>>& k) {
  if (k.size() != nh) throw core::InputError("interpolation: one row of K(t) per heel expected");
  std::vector<double> v;
  v.reserve(nh * nt * 36);
  for (const auto& row : k) {
    if (row.size() != nt) throw core::InputError("interpolation: one K per time expected");
    for (const auto& m : row) v.insert(v.end(), m.data(), m.data() + 36);
  }
  return v;
}

}  // namespace

IrfTable::IrfTable(std::vector<double> heel, std::vector<double> t, const std::vector<std::vector<core::Matrix66>>& k, Outside outside)
    : grid_(heel, t, 36, IrfValues(heel.size(), t.size(), k), outside) {
  grid_.NameSecondAxis("time", "s");
}

IrfTable IrfTable::Read(const std::string& path, const std::string& condition, Outside outside) {
  if (!HasDataset(path, "/radiation_irf"))
    throw core::InputError("database " + path + ": no radiation_irf (K(t)); rebuild it with this breach's `db build`");
  const H5Array heel = ReadDataset(path, "/heel"), t = ReadDataset(path, "/irf_time");
  std::size_t nc = 0;
  const std::size_t c = ConditionIndex(path, condition, &nc);
  const std::size_t nh = heel.data.size(), nt = t.data.size();
  const H5Array k = ReadDataset(path, "/radiation_irf");
  if (k.shape != std::vector<std::uint64_t>{nc, nh, nt, 6, 6})
    throw core::InputError("database " + path + ": radiation_irf is not (condition, heel, irf_time, 6, 6)");
  std::vector<std::vector<core::Matrix66>> m(nh, std::vector<core::Matrix66>(nt));
  for (std::size_t h = 0; h < nh; ++h)
    for (std::size_t n = 0; n < nt; ++n)
      for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 6; ++i) m[h][n](i, j) = k.data[(((c * nh + h) * nt + n) * 6 + static_cast<std::size_t>(j)) * 6 + static_cast<std::size_t>(i)];
  return IrfTable(heel.data, t.data, m, outside);
}

core::Matrix66 IrfTable::At(double heel, double t) const {
  core::Matrix66 k;
  grid_.Evaluate(heel, t, k.data());
  return k;
}

std::vector<core::Matrix66> IrfTable::Samples(double heel) const {
  std::vector<core::Matrix66> out;
  for (double t : grid_.omega_rad_s()) out.push_back(At(heel, t));
  return out;
}

}  // namespace breach::database

