#include "breach/database/hydro_db.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <functional>
#include <string>

#include "breach/core/error.h"
#include "breach/core/units.h"
#include "breach/database/hdf5.h"

namespace breach::database {

namespace {

// Units of a 6 x 6 coefficient by DOF pair (translation or rotation, force or moment).
std::string PairUnits(const std::string& base) {
  return base + " (kg; kg m where one DOF is a rotation; kg m^2 where both are; per s for damping)";
}

}  // namespace

void WriteDatabase(const std::string& path, const DatabaseAxes& axes, const std::vector<DatabaseEntry>& entries, const DatabaseProvenance& prov) {
  const std::size_t nc = axes.conditions.size(), nh = axes.heel_rad.size(), nw = axes.omega_rad_s.size(), nb = axes.headings_rad.size();
  std::vector<const DatabaseEntry*> at(nc * nh, nullptr);
  for (const auto& e : entries) {
    if (e.condition >= nc || e.heel >= nh) throw core::InputError("database: an entry outside the axes (condition " + std::to_string(e.condition) + ", heel " + std::to_string(e.heel) + ")");
    at[e.condition * nh + e.heel] = &e;
  }
  for (std::size_t c = 0; c < nc; ++c)
    for (std::size_t h = 0; h < nh; ++h) {
      const DatabaseEntry* e = at[c * nh + h];
      const std::string what = "database: condition '" + axes.conditions[c] + "' at heel " + std::to_string(core::RadToDeg(axes.heel_rad[h])) + " deg";
      if (!e) throw core::InputError(what + " is missing");
      if (!e->result.complete || e->result.frequencies.size() != nw) throw core::InputError(what + ": its sweep is not complete");
      for (std::size_t w = 0; w < nw; ++w)
        if (e->result.frequencies[w].result.omega_rad_s != axes.omega_rad_s[w] || e->result.frequencies[w].result.excitation.cols() != static_cast<Eigen::Index>(nb))
          throw core::InputError(what + ": its frequencies or headings differ from the database's");
    }
  H5Writer f(path);
  std::vector<double> cond(nc), dofs{1, 2, 3, 4, 5, 6};
  for (std::size_t c = 0; c < nc; ++c) cond[c] = static_cast<double>(c);
  f.Dimension("condition", cond, "1");
  f.Dimension("heel", axes.heel_rad, "rad");
  f.Dimension("omega", axes.omega_rad_s, "rad/s");
  f.Dimension("heading", axes.headings_rad, "rad");
  f.Dimension("radiating_dof", dofs, "1");
  f.Dimension("influenced_dof", dofs, "1");
  f.Dimension("complex", {0.0, 1.0}, "1");
  f.Dimension("xyz", {0.0, 1.0, 2.0}, "1");
  std::string names;
  for (const auto& c : axes.conditions) names += (names.empty() ? "" : ",") + c;
  f.Attribute("/condition", "names", names);
  f.Attribute("/condition", "long_name", "loading condition (its name: the attribute names, comma-separated, in index order)");
  f.Attribute("/heel", "long_name", "heel angle, starboard down positive");
  f.Attribute("/omega", "long_name", "wave circular frequency");
  f.Attribute("/heading", "long_name", "wave heading: direction of travel from +x towards +y (earth-aligned frame)");
  f.Attribute("/radiating_dof", "long_name", "motion DOF: 1 surge, 2 sway, 3 heave, 4 roll, 5 pitch, 6 yaw");
  f.Attribute("/influenced_dof", "long_name", "force DOF: 1 surge, 2 sway, 3 heave, 4 roll, 5 pitch, 6 yaw");
  f.Attribute("/complex", "long_name", "0: real part, 1: imaginary part");
  f.Attribute("/xyz", "long_name", "0: x, 1: y, 2: z (earth-aligned)");

  // Fill helpers: value(c, h, ...) in C order over the named dimensions.
  auto per_pair = [&](const std::string& name, const std::function<core::Matrix66(const DatabaseEntry&, std::size_t)>& m, bool with_omega,
                      const std::string& units) {
    std::vector<double> data;
    data.reserve(nc * nh * (with_omega ? nw : 1) * 36);
    for (std::size_t c = 0; c < nc; ++c)
      for (std::size_t h = 0; h < nh; ++h) {
        const DatabaseEntry& e = *at[c * nh + h];
        for (std::size_t w = 0; w < (with_omega ? nw : 1); ++w) {
          const core::Matrix66 v = m(e, w);
          // [radiating j][influenced k] = M(k, j): row k the force, column j the motion.
          for (int j = 0; j < 6; ++j)
            for (int k = 0; k < 6; ++k) data.push_back(v(k, j));
        }
      }
    std::vector<std::string> dims{"condition", "heel"};
    if (with_omega) dims.push_back("omega");
    dims.insert(dims.end(), {"radiating_dof", "influenced_dof"});
    f.Variable("/" + name, dims, data, units);
  };
  per_pair("added_mass", [](const DatabaseEntry& e, std::size_t w) { return e.result.frequencies[w].result.added_mass; }, true, PairUnits("added mass"));
  per_pair("radiation_damping", [](const DatabaseEntry& e, std::size_t w) { return e.result.frequencies[w].result.damping; }, true, PairUnits("damping"));
  per_pair("added_mass_zero_frequency", [](const DatabaseEntry& e, std::size_t) { return e.result.limits.zero; }, false, PairUnits("added mass"));
  per_pair("added_mass_infinite_frequency", [](const DatabaseEntry& e, std::size_t) { return e.result.limits.infinite; }, false, PairUnits("added mass"));
  per_pair("mass_matrix", [](const DatabaseEntry& e, std::size_t) { return e.mass; }, false, "kg, kg m, kg m^2 by DOF pair");
  per_pair("hydrostatic_stiffness", [](const DatabaseEntry& e, std::size_t) { return e.stiffness; }, false, "N/m, N, N m/rad by DOF pair");
  // Complex per heading: (condition, heel, omega, heading, influenced_dof, complex).
  auto per_heading = [&](const std::string& name, const std::function<core::Matrix6Xcd(const bem::FrequencyRecord&)>& x, const std::string& dof_dim,
                         const std::string& units) {
    std::vector<double> data;
    data.reserve(nc * nh * nw * nb * 12);
    for (std::size_t c = 0; c < nc; ++c)
      for (std::size_t h = 0; h < nh; ++h)
        for (std::size_t w = 0; w < nw; ++w) {
          const core::Matrix6Xcd v = x(at[c * nh + h]->result.frequencies[w]);
          for (std::size_t b = 0; b < nb; ++b)
            for (int k = 0; k < 6; ++k) {
              data.push_back(v(k, static_cast<Eigen::Index>(b)).real());
              data.push_back(v(k, static_cast<Eigen::Index>(b)).imag());
            }
        }
    f.Variable("/" + name, {"condition", "heel", "omega", "heading", dof_dim, "complex"}, data, units);
  };
  const std::string force_units = "N/m (force), N m/m (moment), per metre of wave amplitude";
  per_heading("excitation_force", [](const bem::FrequencyRecord& r) { return r.result.excitation; }, "influenced_dof", force_units);
  per_heading("froude_krylov_force", [](const bem::FrequencyRecord& r) { return r.result.froude_krylov; }, "influenced_dof", force_units);
  per_heading("diffraction_force", [](const bem::FrequencyRecord& r) { return r.result.diffraction; }, "influenced_dof", force_units);
  bool all_rao = true;
  for (const auto& e : entries)
    for (const auto& r : e.result.frequencies) all_rao &= r.rao.has_value();
  if (all_rao)
    per_heading("rao", [](const bem::FrequencyRecord& r) { return *r.rao; }, "radiating_dof", "m/m (translation), rad/m (rotation), per metre of wave amplitude");
  if (!axes.gz_heel_rad.empty()) {
    if (axes.gz_m.size() != nc) throw core::InputError("database: " + std::to_string(axes.gz_m.size()) + " GZ curves for " + std::to_string(nc) + " conditions");
    std::vector<double> data;
    for (const auto& curve : axes.gz_m) {
      if (curve.size() != axes.gz_heel_rad.size()) throw core::InputError("database: a GZ curve of another length than its heel axis");
      data.insert(data.end(), curve.begin(), curve.end());
    }
    f.Dimension("gz_heel", axes.gz_heel_rad, "rad");
    f.Attribute("/gz_heel", "long_name", "heel angle of the GZ curve, starboard down positive");
    f.Variable("/gz", {"condition", "gz_heel"}, data, "m");
    f.Attribute("/gz", "long_name", "righting arm, free in sinkage and trim at constant displacement (damaged: lost buoyancy); NaN: no equilibrium");
  }
  // Field points: each entry's own (a damaged entry's flooded free surface is remeshed at each
  // heel), padded with NaN to the most any entry has; the elevations per metre of wave amplitude
  // with the body held fixed (incident + diffracted) and, with the RAOs, free (the radiated
  // waves of its motions added). Over a flooded compartment they are its interior free
  // surface's motion: its piston and sloshing resonances.
  std::size_t np = 0;
  for (const auto* e : at) np = std::max(np, e->field_points_m.size());
  if (np > 0) {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    for (const auto* e : at) {
      const std::size_t n = e->field_points_m.size();
      if (e->field_point_areas_m2.size() != n) throw core::InputError("database: field points and their areas differ in number");
      for (const auto& r : e->result.frequencies)
        if (n > 0 && (!r.field || r.field->eta_fixed.rows() != static_cast<Eigen::Index>(n) || r.field->eta_fixed.cols() != static_cast<Eigen::Index>(nb)))
          throw core::InputError("database: a frequency without the elevations at its entry's field points");
    }
    std::vector<double> index(np);
    for (std::size_t q = 0; q < np; ++q) index[q] = static_cast<double>(q);
    f.Dimension("field_point", index, "1");
    f.Attribute("/field_point", "long_name", "field point index (each condition and heel its own points; NaN beyond field_point_count)");
    std::vector<double> count, position, area;
    for (const auto* e : at) {
      const std::size_t n = e->field_points_m.size();
      count.push_back(static_cast<double>(n));
      for (std::size_t q = 0; q < np; ++q) {
        for (int k = 0; k < 3; ++k) position.push_back(q < n ? e->field_points_m[q][k] : nan);
        area.push_back(q < n ? e->field_point_areas_m2[q] : nan);
      }
    }
    f.Variable("/field_point_count", {"condition", "heel"}, count, "1");
    f.Variable("/field_point_position", {"condition", "heel", "field_point", "xyz"}, position, "m (earth-aligned at the floating position, waterplane z = 0)");
    f.Attribute("/field_point_position", "long_name", "field point; NaN: no point of that index in this entry");
    f.Variable("/field_point_area", {"condition", "heel", "field_point"}, area, "m^2");
    f.Attribute("/field_point_area", "long_name", "free-surface area the point stands for (a flooded compartment's free-surface panel); 0: a point of the case's field_points_m");
    bool free = true;
    for (const auto* e : at)
      for (const auto& r : e->result.frequencies) free &= e->field_points_m.empty() || (r.field && r.field->eta_free.size() > 0);
    auto elevation = [&](const std::string& name, bool body_free, const std::string& long_name) {
      std::vector<double> data;
      data.reserve(nc * nh * nw * nb * np * 2);
      for (const auto* e : at)
        for (std::size_t w = 0; w < nw; ++w) {
          const auto& r = e->result.frequencies[w];
          const std::size_t n = e->field_points_m.size();
          for (std::size_t b = 0; b < nb; ++b)
            for (std::size_t q = 0; q < np; ++q) {
              // On z = 0 only: elsewhere an elevation means nothing (the pressure is in the bem files).
              const bool on = q < n && std::abs(e->field_points_m[q].z()) < 1e-9;
              const std::complex<double> v = on ? (body_free ? r.field->eta_free : r.field->eta_fixed)(static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(b)) : std::complex<double>(nan, nan);
              data.push_back(v.real());
              data.push_back(v.imag());
            }
        }
      f.Variable("/" + name, {"condition", "heel", "omega", "heading", "field_point", "complex"}, data, "m/m (per metre of wave amplitude)");
      f.Attribute("/" + name, "long_name", long_name);
    };
    elevation("wave_elevation_fixed", false, "wave elevation at the field point with the body held fixed: incident + diffracted waves");
    if (free) elevation("wave_elevation", true, "wave elevation at the field point with the body free (its RAOs): incident + diffracted + radiated waves");
  }
  // Per (condition, heel): the equilibrium and the problem's size; per frequency its sanity.
  auto scalar = [&](const std::string& name, const std::function<double(const DatabaseEntry&)>& v, const std::string& units) {
    std::vector<double> data;
    for (std::size_t c = 0; c < nc; ++c)
      for (std::size_t h = 0; h < nh; ++h) data.push_back(v(*at[c * nh + h]));
    f.Variable("/" + name, {"condition", "heel"}, data, units);
  };
  scalar("equilibrium_z", [](const DatabaseEntry& e) { return e.z_m; }, "m");
  scalar("equilibrium_trim", [](const DatabaseEntry& e) { return e.trim_rad; }, "rad");
  scalar("body_panels", [](const DatabaseEntry& e) { return static_cast<double>(e.body_panels); }, "1");
  scalar("thin_panels", [](const DatabaseEntry& e) { return static_cast<double>(e.thin_panels); }, "1");
  scalar("lid_panels", [](const DatabaseEntry& e) { return static_cast<double>(e.lid_panels); }, "1");
  scalar("displaced_volume", [](const DatabaseEntry& e) { return e.displaced_volume_m3; }, "m^3");
  {
    std::vector<double> data;
    for (std::size_t c = 0; c < nc; ++c)
      for (std::size_t h = 0; h < nh; ++h)
        for (int k = 0; k < 3; ++k) data.push_back(at[c * nh + h]->centre_of_buoyancy_m[k]);
    f.Variable("/centre_of_buoyancy", {"condition", "heel", "xyz"}, data, "m (earth-aligned, from the reference point)");
  }
  auto per_omega = [&](const std::string& name, const std::function<double(const bem::FrequencyRecord&)>& v, const std::string& units) {
    std::vector<double> data;
    for (std::size_t c = 0; c < nc; ++c)
      for (std::size_t h = 0; h < nh; ++h)
        for (std::size_t w = 0; w < nw; ++w) data.push_back(v(at[c * nh + h]->result.frequencies[w]));
    f.Variable("/" + name, {"condition", "heel", "omega"}, data, units);
  };
  per_omega("sanity_ok", [](const bem::FrequencyRecord& r) { return r.sanity.ok() ? 1.0 : 0.0; }, "1");
  per_omega("sanity_energy_error", [](const bem::FrequencyRecord& r) { return r.sanity.energy_error; }, "1");
  per_omega("sanity_haskind_error", [](const bem::FrequencyRecord& r) { return r.sanity.haskind_error; }, "1");
  per_omega("sanity_damping_asymmetry", [](const bem::FrequencyRecord& r) { return r.sanity.damping_asymmetry; }, "1");
  // K(t), its state-space realisations (padded to the largest order; order 0: none) and checks.
  if (axes.irf_dt_s > 0.0) {
    const std::size_t nt = at[0]->irf.size();
    std::vector<double> t(nt);
    for (std::size_t n = 0; n < nt; ++n) t[n] = axes.irf_dt_s * static_cast<double>(n);
    for (const auto* e : at)
      if (e->irf.size() != nt) throw core::InputError("database: every entry's K(t) must have the same samples");
    f.Dimension("irf_time", t, "s");
    f.Attribute("/irf_time", "long_name", "time of the radiation impulse response samples");
    std::vector<double> k;
    k.reserve(nc * nh * nt * 36);
    for (const auto* e : at)  // at: condition-major, heel-minor, as the dimensions
      for (std::size_t n = 0; n < nt; ++n)
        for (int j = 0; j < 6; ++j)
          for (int i = 0; i < 6; ++i) k.push_back(e->irf[n](i, j));
    f.Variable("/radiation_irf", {"condition", "heel", "irf_time", "radiating_dof", "influenced_dof"}, k, PairUnits("damping") + " per s");
    f.Attribute("/radiation_irf", "long_name", "K(t) = (2/pi) integral of B(w) cos(w t) dw, B linear between the frequencies and zero beyond them");
    std::size_t order = 1;
    for (const auto* e : at)
      for (const auto& p : e->state_space) order = std::max<std::size_t>(order, static_cast<std::size_t>(p.a.rows()));
    std::vector<double> state(order);
    for (std::size_t q = 0; q < order; ++q) state[q] = static_cast<double>(q);
    f.Dimension("state", state, "1");
    f.Dimension("state_from", state, "1");  // A's second index (netCDF dimensions of a variable are distinct)
    std::vector<double> ord(nc * nh * 36, 0.0), r2(nc * nh * 36, 0.0), sa(nc * nh * 36 * order * order, 0.0), sb(nc * nh * 36 * order, 0.0), sc(sb.size(), 0.0);
    for (std::size_t ch = 0; ch < at.size(); ++ch)
      for (const auto& p : at[ch]->state_space) {
        const std::size_t pair = ch * 36 + static_cast<std::size_t>(p.j * 6 + p.i), m = static_cast<std::size_t>(p.a.rows());
        ord[pair] = static_cast<double>(m);
        r2[pair] = p.r2;
        for (std::size_t r = 0; r < m; ++r) {
          sb[pair * order + r] = p.b[static_cast<Eigen::Index>(r)];
          sc[pair * order + r] = p.c[static_cast<Eigen::Index>(r)];
          for (std::size_t q = 0; q < m; ++q) sa[(pair * order + r) * order + q] = p.a(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(q));
        }
      }
    const std::vector<std::string> pair_dims{"condition", "heel", "radiating_dof", "influenced_dof"};
    f.Variable("/state_space_order", pair_dims, ord, "1");
    f.Attribute("/state_space_order", "long_name", "order of the discrete realisation K(m dt) = c A^(m-1) b (m >= 1, dt the irf_time step); 0: none (the convolution serves)");
    f.Variable("/state_space_r2", pair_dims, r2, "1");
    auto with = [&](std::vector<std::string> d, std::initializer_list<const char*> more) {
      for (const char* m : more) d.push_back(m);
      return d;
    };
    f.Variable("/state_space_a", with(pair_dims, {"state", "state_from"}), sa, "1");
    f.Variable("/state_space_b", with(pair_dims, {"state"}), sb, "1");
    f.Variable("/state_space_c", with(pair_dims, {"state"}), sc, "kg/s^2, kg m/s^2, kg m^2/s^2 (by DOF pair)");
    scalar("irf_check_added_mass_error", [](const DatabaseEntry& e) { return e.ogilvie_added_mass_error; }, "1");
    scalar("irf_check_damping_error", [](const DatabaseEntry& e) { return e.ogilvie_damping_error; }, "1");
    scalar("state_space_response_error", [](const DatabaseEntry& e) { return e.state_space_response_error; }, "1");
  }
  // Which frequencies the refinement added, and why (all the user's when none were).
  {
    std::vector<double> added(nw, 0.0);
    std::string reasons;
    if (axes.omega_added_reason.size() == nw)
      for (std::size_t w = 0; w < nw; ++w)
        if (!axes.omega_added_reason[w].empty()) {
          added[w] = 1.0;
          char head[48];
          std::snprintf(head, sizeof head, "%.9g rad/s: ", axes.omega_rad_s[w]);
          reasons += (reasons.empty() ? "" : "\n") + std::string(head) + axes.omega_added_reason[w];
        }
    f.Variable("/omega_added", {"omega"}, added, "1");
    f.Attribute("/omega_added", "long_name", "1: added by the frequency refinement at a peak (database/refine.h), 0: from the case");
    f.Attribute("/omega_added", "reasons", reasons.empty() ? "none added" : reasons);
  }
  // Provenance.
  f.Attribute("/", "schema", "breach database 1");
  f.Attribute("/", "program", prov.program);
  f.Attribute("/", "case_path", prov.case_path);
  f.Attribute("/", "case_text", prov.case_text);
  f.Attribute("/", "mesh_hash", prov.mesh_hash);
  f.Attribute("/", "rho", prov.rho_kg_m3);
  f.Attribute("/", "g", prov.g_m_s2);
  f.Attribute("/", "water_depth", std::isfinite(prov.depth_m) ? prov.depth_m : -1.0);
  f.Attribute("/", "water_depth_note", "m below the calm waterplane; -1: infinite (deep water)");
  f.Attribute("/", "time_convention", "e^{+i omega t}: a complex amplitude X means Re(X e^{i omega t}) (docs/conventions.md)");
  f.Attribute("/", "dof_order", "surge, sway, heave, roll, pitch, yaw; rotations about the reference point");
  f.Attribute("/", "reference_point",
              "per (condition, heel): the point of the calm waterplane above the case's pivot, earth-aligned (the body frame's axes heeled)");
  f.Attribute("/", "frame", "earth-aligned, z up, calm waterplane z = 0, x forward and y to port at zero heel (docs/conventions.md)");
  f.Commit();
}

DatabaseSummary ReadDatabaseSummary(const std::string& path) {
  DatabaseSummary d;
  try {
    d.schema = ReadStringAttribute(path, "/", "schema");
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    if (what.find("no attribute") == std::string::npos && what.find("schema") == std::string::npos) throw;  // no file, not HDF5, truncated
    throw core::InputError("database " + path + ": not a breach database (no 'schema' attribute; `breach db build` writes one)");
  }
  if (d.schema != "breach database 1")
    throw core::InputError("database " + path + ": schema '" + d.schema + "', this breach reads 'breach database 1'");
  d.program = ReadStringAttribute(path, "/", "program");
  d.case_path = ReadStringAttribute(path, "/", "case_path");
  d.mesh_hash = ReadStringAttribute(path, "/", "mesh_hash");
  d.rho_kg_m3 = ReadDoubleAttribute(path, "/", "rho");
  d.g_m_s2 = ReadDoubleAttribute(path, "/", "g");
  d.depth_m = ReadDoubleAttribute(path, "/", "water_depth");
  const std::string names = ReadStringAttribute(path, "/condition", "names");
  for (std::size_t start = 0; start <= names.size();) {
    const std::size_t end = std::min(names.find(',', start), names.size());
    d.axes.conditions.push_back(names.substr(start, end - start));
    start = end + 1;
  }
  d.axes.heel_rad = ReadDataset(path, "/heel").data;
  d.axes.omega_rad_s = ReadDataset(path, "/omega").data;
  d.axes.headings_rad = ReadDataset(path, "/heading").data;
  const std::size_t nc = d.axes.conditions.size(), nh = d.axes.heel_rad.size(), nw = d.axes.omega_rad_s.size();
  auto per_heel = [&](const std::string& name) {
    const H5Array a = ReadDataset(path, "/" + name);
    if (a.shape != std::vector<std::uint64_t>{nc, nh})
      throw core::InputError("database " + path + ": variable '" + name + "' is not (condition, heel) = (" + std::to_string(nc) + ", " + std::to_string(nh) + ")");
    return a.data;
  };
  d.z_m = per_heel("equilibrium_z");
  d.trim_rad = per_heel("equilibrium_trim");
  d.body_panels = per_heel("body_panels");
  d.thin_panels = per_heel("thin_panels");
  d.lid_panels = per_heel("lid_panels");
  const H5Array ok = ReadDataset(path, "/sanity_ok");
  if (ok.shape != std::vector<std::uint64_t>{nc, nh, nw}) throw core::InputError("database " + path + ": variable 'sanity_ok' is not (condition, heel, omega)");
  if (HasDataset(path, "/omega_added"))
    for (double v : ReadDataset(path, "/omega_added").data) d.omega_added += v > 0.5 ? 1 : 0;
  if (HasDataset(path, "/irf_check_added_mass_error")) {
    d.irf_added_mass_error = per_heel("irf_check_added_mass_error");
    d.irf_damping_error = per_heel("irf_check_damping_error");
    d.state_space_error = per_heel("state_space_response_error");
  }
  d.sanity_failures.assign(nc * nh, 0.0);
  for (std::size_t k = 0; k < nc * nh; ++k)
    for (std::size_t w = 0; w < nw; ++w) d.sanity_failures[k] += ok.data[k * nw + w] > 0.5 ? 0.0 : 1.0;
  return d;
}

DatabaseSlice ReadDatabaseSlice(const std::string& path, const std::string& condition, std::size_t heel_index) {
  const DatabaseSummary d = ReadDatabaseSummary(path);
  const auto& names = d.axes.conditions;
  const auto found = std::find(names.begin(), names.end(), condition);
  if (found == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw core::InputError("database " + path + ": no condition '" + condition + "' (the file holds: " + list + ")");
  }
  const std::size_t nc = names.size(), nh = d.axes.heel_rad.size(), nw = d.axes.omega_rad_s.size(), nb = d.axes.headings_rad.size();
  if (heel_index >= nh) throw core::InputError("database " + path + ": heel index " + std::to_string(heel_index) + " out of range (the file has " + std::to_string(nh) + " heels)");
  const std::size_t c = static_cast<std::size_t>(found - names.begin()), ch = c * nh + heel_index;
  DatabaseSlice s;
  s.file = path;
  s.condition = condition;
  s.program = d.program;
  s.case_path = d.case_path;
  s.heel_rad = d.axes.heel_rad[heel_index];
  s.z_m = d.z_m[ch];
  s.trim_rad = d.trim_rad[ch];
  s.rho_kg_m3 = d.rho_kg_m3;
  s.g_m_s2 = d.g_m_s2;
  s.depth_m = d.depth_m < 0.0 ? std::numeric_limits<double>::infinity() : d.depth_m;
  s.omega_rad_s = d.axes.omega_rad_s;
  s.headings_rad = d.axes.headings_rad;
  auto read = [&](const std::string& name, const std::vector<std::uint64_t>& shape) {
    H5Array a = ReadDataset(path, "/" + name);
    if (a.shape != shape) {
      std::string want;
      for (auto n : shape) want += (want.empty() ? "" : " x ") + std::to_string(n);
      throw core::InputError("database " + path + ": variable '" + name + "' is not " + want);
    }
    return a.data;
  };
  // [radiating j][influenced k] = M(k, j).
  auto matrix = [](const double* p) {
    core::Matrix66 m;
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) m(k, j) = p[j * 6 + k];
    return m;
  };
  const auto a = read("added_mass", {nc, nh, nw, 6, 6}), b = read("radiation_damping", {nc, nh, nw, 6, 6});
  for (std::size_t w = 0; w < nw; ++w) {
    s.added_mass.push_back(matrix(a.data() + (ch * nw + w) * 36));
    s.damping.push_back(matrix(b.data() + (ch * nw + w) * 36));
  }
  s.added_mass_zero = matrix(read("added_mass_zero_frequency", {nc, nh, 6, 6}).data() + ch * 36);
  s.added_mass_infinite = matrix(read("added_mass_infinite_frequency", {nc, nh, 6, 6}).data() + ch * 36);
  s.mass = matrix(read("mass_matrix", {nc, nh, 6, 6}).data() + ch * 36);
  s.stiffness = matrix(read("hydrostatic_stiffness", {nc, nh, 6, 6}).data() + ch * 36);
  auto complex = [&](const std::string& name, std::vector<core::Matrix6Xcd>& out) {
    const auto x = read(name, {nc, nh, nw, nb, 6, 2});
    for (std::size_t w = 0; w < nw; ++w) {
      core::Matrix6Xcd m(6, static_cast<Eigen::Index>(nb));
      const double* p = x.data() + (ch * nw + w) * nb * 12;
      for (std::size_t h = 0; h < nb; ++h)
        for (int k = 0; k < 6; ++k) m(k, static_cast<Eigen::Index>(h)) = {p[(h * 6 + static_cast<std::size_t>(k)) * 2], p[(h * 6 + static_cast<std::size_t>(k)) * 2 + 1]};
      out.push_back(m);
    }
  };
  s.displaced_volume_m3 = read("displaced_volume", {nc, nh})[ch];
  const auto cb = read("centre_of_buoyancy", {nc, nh, 3});
  s.centre_of_buoyancy_m = core::Vec3(cb[ch * 3], cb[ch * 3 + 1], cb[ch * 3 + 2]);
  complex("excitation_force", s.excitation);
  complex("froude_krylov_force", s.froude_krylov);
  complex("diffraction_force", s.diffraction);
  if (HasDataset(path, "/rao")) complex("rao", s.rao);
  if (HasDataset(path, "/radiation_irf")) {
    s.irf_t_s = ReadDataset(path, "/irf_time").data;
    const std::size_t nt = s.irf_t_s.size();
    const auto k = read("radiation_irf", {nc, nh, nt, 6, 6});
    for (std::size_t t = 0; t < nt; ++t) s.irf.push_back(matrix(k.data() + (ch * nt + t) * 36));
  }
  return s;
}

}  // namespace breach::database
