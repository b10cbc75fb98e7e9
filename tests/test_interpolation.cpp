// The database's interpolation (database/interpolation.h): nodes reproduced exactly, a smooth
// analytic field at third order in omega and in heel (asserted above 2.7), no overshoot in heel
// across a step, and the table's edges (an error, or a clamp that warns once).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <vector>

#include "breach/core/error.h"
#include "breach/database/interpolation.h"
#include "support/convergence.h"

using namespace breach;

namespace {

double Field(double heel, double w, int j, int k) { return (1.0 + 0.1 * j + 0.01 * k) * std::exp(0.3 * w) * std::sin(1.0 + w) * (2.0 + heel + 0.3 * std::sin(2.0 * heel)); }

database::HydroTable Table(int nh, int nw, database::HydroTable::Outside outside = database::HydroTable::Outside::kError) {
  std::vector<double> heel, omega;
  for (int h = 0; h < nh; ++h) heel.push_back(-0.5 + 1.0 * h / (nh - 1));
  for (int w = 0; w < nw; ++w) omega.push_back(0.2 + 1.8 / (nw - 1) * (w + 0.2 * std::sin(3.0 * w)));  // not equally spaced
  std::vector<std::vector<core::Matrix66>> a(heel.size(), std::vector<core::Matrix66>(omega.size())), b = a;
  for (std::size_t h = 0; h < heel.size(); ++h)
    for (std::size_t w = 0; w < omega.size(); ++w)
      for (int j = 0; j < 6; ++j)
        for (int k = 0; k < 6; ++k) {
          a[h][w](j, k) = Field(heel[h], omega[w], j, k);
          b[h][w](j, k) = -2.0 * Field(heel[h], omega[w], k, j);
        }
  return database::HydroTable(heel, omega, a, b, outside);
}

double MaxError(const database::HydroTable& t) {
  double worst = 0.0;
  for (int i = 0; i < 37; ++i)
    for (int m = 0; m < 41; ++m) {
      const double heel = -0.5 + 1.0 * i / 36.0, w = 0.2 + 1.8 * m / 40.0;
      core::Matrix66 a, b;
      t.AddedMassDamping(heel, std::clamp(w, t.omega_rad_s().front(), t.omega_rad_s().back()), a, b);
      for (int j = 0; j < 6; ++j)
        for (int k = 0; k < 6; ++k) worst = std::max(worst, std::abs(a(j, k) - Field(heel, std::clamp(w, t.omega_rad_s().front(), t.omega_rad_s().back()), j, k)));
    }
  return worst;
}

}  // namespace

TEST_CASE("Database interpolation: nodes exactly, third order in heel and omega, monotone in heel, the table's edges", "[unit][database]") {
  const database::HydroTable t = Table(7, 11);
  for (std::size_t h = 0; h < t.heel_rad().size(); ++h)
    for (std::size_t w = 0; w < t.omega_rad_s().size(); ++w) {
      core::Matrix66 a, b;
      t.AddedMassDamping(t.heel_rad()[h], t.omega_rad_s()[w], a, b);
      CHECK(a(2, 3) == Field(t.heel_rad()[h], t.omega_rad_s()[w], 2, 3));
      CHECK(b(4, 1) == -2.0 * Field(t.heel_rad()[h], t.omega_rad_s()[w], 1, 4));
    }
  // Refining both axes by 2: the error falls by 2^3 (measured orders printed on failure).
  std::vector<double> err;
  for (int n : {1, 2, 4}) err.push_back(MaxError(Table(4 * n + 1, 6 * n + 1)));
  {
    std::vector<double> eh, ew;
    for (int n : {1, 2, 4, 8}) {
      eh.push_back(MaxError(Table(4 * n + 1, 120)));
      ew.push_back(MaxError(Table(120, 6 * n + 1)));
    }
    const auto ph = test::ObservedOrders(eh), pw = test::ObservedOrders(ew);
    // Each axis alone (the other resolved by 120 nodes): measured 3.14, 3.10 in heel, 3.06, 3.04
    // in omega (the monotone slopes keep third order on monotone data, the ends included).
    INFO("heel orders " << ph[0] << " " << ph[1] << "; omega orders " << pw[0] << " " << pw[1]);
    CHECK(ph[1] > 2.7);
    CHECK(pw[1] > 2.7);
  }
  const auto p = test::ObservedOrders(err);
  INFO("errors " << err[0] << ", " << err[1] << ", " << err[2] << "; orders " << p[0] << ", " << p[1]);  // measured 3.01, 3.00
  CHECK(p[1] > 2.7);
  // Monotone in heel: a step between two heel nodes gives no overshoot.
  {
    std::vector<double> heel{0.0, 0.1, 0.2, 0.3, 0.4}, omega{0.5, 1.0};
    std::vector<std::vector<core::Matrix66>> a(5, std::vector<core::Matrix66>(2, core::Matrix66::Zero())), b = a;
    for (int h = 3; h < 5; ++h)
      for (int w = 0; w < 2; ++w) a[static_cast<std::size_t>(h)][static_cast<std::size_t>(w)].setConstant(1.0);
    const database::HydroTable s(heel, omega, a, b);
    for (int i = 0; i <= 400; ++i) {
      core::Matrix66 x, y;
      s.AddedMassDamping(0.4 * i / 400.0, 0.75, x, y);
      CHECK(x(0, 0) >= 0.0);
      CHECK(x(0, 0) <= 1.0 + 1e-12);
    }
  }
  core::Matrix66 a, b;
  CHECK_THROWS_WITH(t.AddedMassDamping(0.0, 5.0, a, b), Catch::Contains("omega 5 rad/s lies outside the table"));
  CHECK_THROWS_WITH(t.AddedMassDamping(1.0, 1.0, a, b), Catch::Contains("heel 57.2958 deg lies outside the table"));
  const database::HydroTable c = Table(7, 11, database::HydroTable::Outside::kClamp);
  core::Matrix66 edge, dummy;
  c.AddedMassDamping(0.5, 1.0, edge, dummy);
  c.AddedMassDamping(2.0, 1.0, a, b);
  CHECK(a == edge);
}

#include <complex>
#include <filesystem>

#include "breach/database/hydro_db.h"

namespace {

// A smooth complex field for the excitation table: real and imaginary parts of different shape,
// monotone in heel (at a heel extremum the monotone slopes are zero by design, second order there).
std::complex<double> XField(double heel, double w, int k, int b) {
  return {(1.0 + 0.2 * k + b) * std::cos(1.0 + 1.5 * w) * (1.0 + 0.5 * heel + 0.2 * heel * heel * heel), (0.5 - 0.1 * k) * std::exp(-w) * std::sin(0.3 + 2.0 * heel)};
}

database::ExcitationTable XTable(int nh, int nw) {
  std::vector<double> heel, omega, headings{0.0, 1.0};
  for (int h = 0; h < nh; ++h) heel.push_back(-0.5 + 1.0 * h / (nh - 1));
  for (int w = 0; w < nw; ++w) omega.push_back(0.2 + 1.8 / (nw - 1) * (w + 0.2 * std::sin(3.0 * w)));
  std::vector<std::vector<core::Matrix6Xcd>> x(heel.size(), std::vector<core::Matrix6Xcd>(omega.size(), core::Matrix6Xcd(6, 2))), rao = x;
  for (std::size_t h = 0; h < heel.size(); ++h)
    for (std::size_t w = 0; w < omega.size(); ++w)
      for (int k = 0; k < 6; ++k)
        for (int b = 0; b < 2; ++b) {
          x[h][w](k, b) = XField(heel[h], omega[w], k, b);
          rao[h][w](k, b) = 2.0 * std::conj(XField(heel[h], omega[w], 5 - k, 1 - b));
        }
  return database::ExcitationTable(heel, omega, headings, x, rao);
}

}  // namespace

TEST_CASE("Excitation and RAO interpolation: nodes exactly, third order in heel and omega together", "[unit][database]") {
  const auto t = XTable(7, 11);
  REQUIRE(t.has_rao());
  core::Matrix6Xcd x, r;
  t.At(t.heel_rad()[3], t.omega_rad_s()[4], x, &r);
  CHECK(x(2, 1) == XField(t.heel_rad()[3], t.omega_rad_s()[4], 2, 1));
  CHECK(r(4, 0) == 2.0 * std::conj(XField(t.heel_rad()[3], t.omega_rad_s()[4], 1, 1)));
  std::vector<double> err;
  for (int n : {1, 2, 4}) {
    const auto tn = XTable(4 * n + 1, 6 * n + 1);
    double worst = 0.0;
    for (int i = 0; i < 37; ++i)
      for (int m = 0; m < 41; ++m) {
        const double heel = -0.5 + 1.0 * i / 36.0, w = std::clamp(0.2 + 1.8 * m / 40.0, tn.omega_rad_s().front(), tn.omega_rad_s().back());
        tn.At(heel, w, x, &r);
        for (int k = 0; k < 6; ++k)
          for (int b = 0; b < 2; ++b) {
            worst = std::max(worst, std::abs(x(k, b) - XField(heel, w, k, b)));
            worst = std::max(worst, std::abs(r(k, b) - 2.0 * std::conj(XField(heel, w, 5 - k, 1 - b))));
          }
      }
    err.push_back(worst);
  }
  const auto p = test::ObservedOrders(err);
  INFO("errors " << err[0] << ", " << err[1] << ", " << err[2] << "; orders " << p[0] << ", " << p[1]);
  CHECK(p[1] > 2.7);
  CHECK_THROWS_WITH(t.At(0.0, 5.0, x), Catch::Contains("omega 5 rad/s lies outside the table"));
}

TEST_CASE("Impulse-response interpolation in heel: nodes exactly, third order between them", "[unit][database]") {
  auto kf = [](double heel, double t, int i, int j) { return (1.0 + 0.1 * i + 0.05 * j) * std::exp(-0.3 * t) * std::cos(1.2 * t) * (1.0 + 0.8 * heel + 0.3 * heel * heel * heel); };
  auto table = [&](int nh) {
    std::vector<double> heel, t;
    for (int h = 0; h < nh; ++h) heel.push_back(-0.5 + 1.0 * h / (nh - 1));
    for (int n = 0; n <= 200; ++n) t.push_back(0.1 * n);
    std::vector<std::vector<core::Matrix66>> k(heel.size(), std::vector<core::Matrix66>(t.size()));
    for (std::size_t h = 0; h < heel.size(); ++h)
      for (std::size_t n = 0; n < t.size(); ++n)
        for (int i = 0; i < 6; ++i)
          for (int j = 0; j < 6; ++j) k[h][n](i, j) = kf(heel[h], t[n], i, j);
    return database::IrfTable(heel, t, k);
  };
  const auto t5 = table(5);
  CHECK(t5.Samples(t5.heel_rad()[1])[37](2, 4) == kf(t5.heel_rad()[1], t5.t_s()[37], 2, 4));
  std::vector<double> err;
  for (int n : {1, 2, 4}) {
    const auto tn = table(4 * n + 1);
    double worst = 0.0;
    for (int q = 0; q <= 40; ++q) {
      const double heel = -0.5 + q / 40.0;
      const auto s = tn.Samples(heel);
      for (std::size_t m = 0; m < s.size(); m += 7) worst = std::max(worst, std::abs(s[m](1, 3) - kf(heel, tn.t_s()[m], 1, 3)));
    }
    err.push_back(worst);
  }
  const auto p = test::ObservedOrders(err);
  INFO("errors " << err[0] << ", " << err[1] << ", " << err[2] << "; orders " << p[0] << ", " << p[1]);
  CHECK(p[1] > 2.7);
  CHECK_THROWS_WITH(t5.At(0.0, 30.0), Catch::Contains("time 30 s lies outside the table"));
}

TEST_CASE("Database file: written, read back by the interpolation at its nodes exactly, conditions by name", "[unit][database]") {
  database::DatabaseAxes axes;
  axes.conditions = {"intact", "damaged"};
  axes.heel_rad = {0.0, 0.1, 0.2};
  axes.omega_rad_s = {0.5, 0.7, 0.9, 1.1};
  axes.headings_rad = {0.0, 1.5};
  std::vector<database::DatabaseEntry> entries;
  auto value = [](std::size_t c, std::size_t h, std::size_t w, int j, int k) { return 1000.0 * c + 100.0 * h + 10.0 * w + j + 0.1 * k; };
  for (std::size_t c = 0; c < 2; ++c)
    for (std::size_t h = 0; h < 3; ++h) {
      database::DatabaseEntry e;
      e.condition = c;
      e.heel = h;
      e.result.complete = true;
      for (std::size_t w = 0; w < 4; ++w) {
        bem::FrequencyRecord r;
        r.result.omega_rad_s = axes.omega_rad_s[w];
        for (int j = 0; j < 6; ++j)
          for (int k = 0; k < 6; ++k) {
            r.result.added_mass(j, k) = value(c, h, w, j, k);
            r.result.damping(j, k) = -value(c, h, w, j, k);
          }
        r.result.excitation = r.result.froude_krylov = r.result.diffraction = core::Matrix6Xcd::Zero(6, 2);
        for (int k = 0; k < 6; ++k) r.result.excitation(k, 1) = {value(c, h, w, k, 1), -value(c, h, w, k, 2)};
        e.result.frequencies.push_back(r);
      }
      entries.push_back(e);
    }
  // K(t) on three samples per entry, the value encoding (c, h, sample).
  axes.irf_dt_s = 0.5;
  for (auto& e : entries)
    for (int n = 0; n < 3; ++n) e.irf.push_back(core::Matrix66::Constant(value(e.condition, e.heel, static_cast<std::size_t>(n), 1, 1)));
  const std::string path = (std::filesystem::temp_directory_path() / "breach-test-db.h5").string();
  database::WriteDatabase(path, axes, entries, {});
  const auto k = database::IrfTable::Read(path, "damaged");
  REQUIRE(k.t_s().size() == 3);
  CHECK(k.t_s()[2] == 1.0);
  CHECK(k.At(0.2, 0.5)(3, 4) == value(1, 2, 1, 1, 1));
  CHECK(k.Samples(0.1)[2](0, 0) == value(1, 1, 2, 1, 1));
  CHECK_THROWS_WITH(k.At(0.1, 2.0), Catch::Contains("time 2 s lies outside the table"));
  const auto t = database::HydroTable::Read(path, "damaged");
  core::Matrix66 a, b;
  t.AddedMassDamping(0.1, 0.9, a, b);
  CHECK(a(2, 4) == value(1, 1, 2, 2, 4));
  CHECK(b(5, 0) == -value(1, 1, 2, 5, 0));
  CHECK_THROWS_WITH(database::HydroTable::Read(path, "flooded"), Catch::Contains("no condition 'flooded'") && Catch::Contains("intact,damaged"));
  // The excitation from the same file, at a node: exactly; no RAOs in this file.
  const auto x = database::ExcitationTable::Read(path, "damaged");
  CHECK_FALSE(x.has_rao());
  core::Matrix6Xcd xv, rv;
  x.At(0.1, 0.9, xv, &rv);
  CHECK(xv(3, 1) == std::complex<double>(value(1, 1, 2, 3, 1), -value(1, 1, 2, 3, 2)));
  CHECK(xv(3, 0) == std::complex<double>(0.0, 0.0));
  entries.pop_back();
  CHECK_THROWS_WITH(database::WriteDatabase(path + "2", axes, entries, {}), Catch::Contains("condition 'damaged' at heel") && Catch::Contains("is missing"));
  CHECK_FALSE(std::filesystem::exists(path + "2"));
  std::filesystem::remove(path);
}
