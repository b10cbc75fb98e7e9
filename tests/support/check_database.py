"""Reads a breach database as a user would (xarray on h5netcdf, no breach code) and checks it.

usage: check_database.py SHIP.h5 PLAIN_BEM.json [OTHER.h5 | --field DAMAGED_BEM.json]
- labelled axes (condition, heel, omega, heading, radiating_dof, influenced_dof, complex), a
  units attribute on every variable, the provenance attributes;
- the intact 0 deg entry against a plain `breach bem CASE --json` run of the same case (the
  database's fixed-heel equilibrium and the free one differ by round-off only);
- with --field DAMAGED_BEM.json (the case's damaged box barge, its hold 4 m x 10 m across the
  whole breadth, and one field point of the case's well away from the hull): the field points'
  layout (NaN beyond each entry's count), each damaged entry's free-surface points covering the
  hold's waterplane (4 x 10 / cos(heel) m^2), the long-wave limit (the elevation of the free body
  and of its hold's water within 5 % of the incident wave at the lowest frequency), and the
  damaged 0 deg entry's elevations against `breach bem CASE --condition damaged --field POINTS
  --json` at that entry's points;
- with OTHER.h5: every variable equal to OTHER's within 1e-12 of its largest value (a resumed
  build against an uninterrupted one: the parts taken from the checkpoint are bit for bit, those
  solved again differ in the order of OpenMP's partial sums only).
"""
import json
import math
import sys

import numpy as np
import xarray as xr


def fail(msg):
    print("check_database: " + msg)
    sys.exit(1)


ds = xr.open_dataset(sys.argv[1], engine="h5netcdf")
for dim in ("condition", "heel", "omega", "heading", "radiating_dof", "influenced_dof", "complex"):
    if dim not in ds.dims:
        fail("no dimension '%s' (found %s)" % (dim, list(ds.dims)))
if ds["added_mass"].dims != ("condition", "heel", "omega", "radiating_dof", "influenced_dof"):
    fail("added_mass dims %s" % (ds["added_mass"].dims,))
if ds["excitation_force"].dims[-1] != "complex":
    fail("excitation_force has no trailing complex dimension")
for name, var in ds.variables.items():
    if "units" not in var.attrs:
        fail("variable '%s' has no units attribute" % name)
for attr in ("schema", "program", "case_text", "mesh_hash", "rho", "g", "water_depth", "time_convention", "dof_order"):
    if attr not in ds.attrs:
        fail("no provenance attribute '%s'" % attr)
names = ds["condition"].attrs["names"].split(",")
if names[0] != "intact":
    fail("first condition %s" % names)

plain = json.load(open(sys.argv[2]))
i0 = int(np.argmin(np.abs(ds["heel"].values)))
if abs(ds["heel"].values[i0]) > 0:
    fail("no 0 deg heel in the database")
worst = 0.0
for f in plain["frequencies"]:
    w = f["omega_rad_s"]
    a_db = ds["added_mass"].sel(condition=0, heel=0.0, omega=w).values  # [radiating][influenced]
    b_db = ds["radiation_damping"].sel(condition=0, heel=0.0, omega=w).values
    a = np.array(f["added_mass"]).T
    b = np.array(f["damping"]).T
    for mine, ref in ((a_db, a), (b_db, b)):
        scale = np.abs(np.diag(ref)).max()
        worst = max(worst, np.abs(mine - ref).max() / scale)
    xj = np.array(f["excitation"])  # heading x dof x [re, im]
    x = (xj[..., 0] + 1j * xj[..., 1]).T
    xd = ds["excitation_force"].sel(condition=0, heel=0.0, omega=w).values
    xdb = (xd[..., 0] + 1j * xd[..., 1]).T  # influenced x heading
    worst = max(worst, np.abs(xdb - x).max() / np.abs(x).max())
print("check_database: intact 0 deg against the plain run: largest difference %.3g of the peak" % worst)
if not worst < 1e-8:
    fail("the intact 0 deg entry differs from the plain bem run by %.3g of the peak" % worst)

# K(t): K(0) = (2/pi) integral of B dw, B linear from 0 at w = 0 and zero beyond the last
# frequency (docs/database.md); the state-space realisations reproduce the samples they fit.
if "radiation_irf" in ds.data_vars:
    omega = ds["omega"].values
    wq = np.concatenate(([0.0], omega))
    B = ds["radiation_damping"].values  # (c, h, w, radiating, influenced)
    K = ds["radiation_irf"].values      # (c, h, t, radiating, influenced)
    k0 = 2.0 / np.pi * np.trapz(np.concatenate((np.zeros(B.shape[:2] + (1, 6, 6)), B), axis=2), wq, axis=2)
    d = np.abs(K[:, :, 0] - k0).max() / np.abs(k0).max()
    print("check_database: K(0) against (2/pi) integral of B: %.3g of the peak" % d)
    if not d < 1e-9:
        fail("K(0) differs from the integral of B by %.3g of its peak" % d)
    order = ds["state_space_order"].values.astype(int)
    A, Bs, Cs = ds["state_space_a"].values, ds["state_space_b"].values, ds["state_space_c"].values
    fitted = 0
    for idx in zip(*np.nonzero(order)):
        m = order[idx]
        a, b, c = A[idx][:m, :m], Bs[idx][:m], Cs[idx][:m]
        x, err, energy = b.copy(), 0.0, 0.0
        ks = K[idx[0], idx[1], 1:, idx[2], idx[3]]
        for kv in ks:
            err += (c @ x - kv) ** 2
            energy += kv ** 2
            x = a @ x
        if not 1.0 - err / energy >= 0.9995:
            fail("state space of pair %s does not reproduce its K samples (R^2 %.6f)" % (idx, 1.0 - err / energy))
        fitted += 1
    print("check_database: %d state-space realisations reproduce their K samples" % fitted)

if len(sys.argv) > 4 and sys.argv[3] == "--field":
    for name, dims in (("field_point_position", ("condition", "heel", "field_point", "xyz")),
                       ("wave_elevation", ("condition", "heel", "omega", "heading", "field_point", "complex")),
                       ("wave_elevation_fixed", ("condition", "heel", "omega", "heading", "field_point", "complex"))):
        if name not in ds.data_vars or ds[name].dims != dims:
            fail("no %s with dims %s" % (name, dims))
    count = ds["field_point_count"].values.astype(int)
    pos, area = ds["field_point_position"].values, ds["field_point_area"].values
    eta = ds["wave_elevation"].values[..., 0] + 1j * ds["wave_elevation"].values[..., 1]
    heels = ds["heel"].values
    beam = list(ds["heading"].values).index(min(ds["heading"].values, key=lambda b: abs(b - np.pi / 2)))
    for c, cname in enumerate(names):
        for h in range(len(heels)):
            n = count[c, h]
            if not np.isnan(pos[c, h, n:]).all() or np.isnan(pos[c, h, :n]).any():
                fail("%s at heel %d: positions not NaN exactly beyond the %d points" % (cname, h, n))
            if abs(abs(eta[c, h, 0, beam, 0]) - 1.0) > 0.05:
                fail("%s at heel %d: the case's far point's elevation %.3f at the lowest omega, not the incident wave's" % (cname, h, abs(eta[c, h, 0, beam, 0])))
            if cname == "intact":
                if n != 1:
                    fail("intact entry with %d field points, expected the case's one" % n)
                continue
            a = area[c, h, 1:n]
            expected = 40.0 / np.cos(heels[h])
            if abs(a.sum() - expected) > 1e-6 * expected:
                fail("%s at heel %d: free-surface points stand for %.6f m^2, the hold's waterplane is %.6f" % (cname, h, a.sum(), expected))
            mean = (np.abs(eta[c, h, 0, beam, 1:n]) * a).sum() / a.sum()
            print("check_database: %s at %.3g deg: %d free-surface points, %.4f m^2; the hold's mean elevation %.4f at %.2g rad/s" % (cname, np.degrees(heels[h]), n - 1, a.sum(), mean, ds["omega"].values[0]))
            if abs(mean - 1.0) > 0.05:
                fail("%s at heel %d: the hold's water moves %.3f of a long incident wave" % (cname, h, mean))
    direct = json.load(open(sys.argv[4]))
    c = names.index("damaged")
    worst = 0.0
    for f in direct["frequencies"]:
        w = list(ds["omega"].values).index(f["omega_rad_s"])
        pts = f["field_points"]
        if len(pts) != count[c, i0]:
            fail("the direct damaged run has %d field points, the database %d" % (len(pts), count[c, i0]))
        for q, p in enumerate(pts):
            if np.abs(np.array(p["point_m"]) - pos[c, i0, q]).max() > 1e-9:
                fail("field point %d at %s in the direct run, %s in the database" % (q, p["point_m"], pos[c, i0, q]))
            e = np.array(p["elevation_free"])
            worst = max(worst, np.abs((e[:, 0] + 1j * e[:, 1]) - eta[c, i0, w, :, q]).max())
    print("check_database: the damaged 0 deg entry's interior elevations against the direct run: largest difference %.3g m/m" % worst)
    if not worst < 1e-8:
        fail("the damaged 0 deg elevations differ from the direct run by %.3g" % worst)

if len(sys.argv) > 3 and sys.argv[3] != "--field":
    other = xr.open_dataset(sys.argv[3], engine="h5netcdf")
    worst = 0.0
    for name in ds.data_vars:
        if name.startswith("state_space_") and name != "state_space_order":
            continue  # a realisation is unique up to a change of state basis: K's samples are compared
        a, b = ds[name].values, other[name].values
        if a.shape != b.shape:
            fail("variable '%s' has shape %s, %s has %s" % (name, a.shape, sys.argv[3], b.shape))
        if not (np.isnan(a) == np.isnan(b)).all():
            fail("variable '%s' has NaN (no value) where %s has values, or the other way" % (name, sys.argv[3]))
        if np.isnan(b).all():
            continue
        scale = max(np.nanmax(np.abs(b)), 1e-300)
        d = np.nanmax(np.abs(a - b)) / scale
        worst = max(worst, d)
        if not d <= 1e-12:
            fail("variable '%s' differs from %s by %.3g of its largest value" % (name, sys.argv[3], d))
    print("check_database: every variable equals %s's (largest difference %.3g of its largest value)" % (sys.argv[3], worst))
print("check_database: ok")
