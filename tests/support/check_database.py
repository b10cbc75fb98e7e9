"""Reads a breach database as a user would (xarray on h5netcdf, no breach code) and checks it.

usage: check_database.py SHIP.h5 PLAIN_BEM.json [OTHER.h5]
- labelled axes (condition, heel, omega, heading, radiating_dof, influenced_dof, complex), a
  units attribute on every variable, the provenance attributes;
- the intact 0 deg entry against a plain `breach bem CASE --json` run of the same case (the
  database's fixed-heel equilibrium and the free one differ by round-off only);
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

if len(sys.argv) > 3:
    other = xr.open_dataset(sys.argv[3], engine="h5netcdf")
    worst = 0.0
    for name in ds.data_vars:
        if name.startswith("state_space_") and name != "state_space_order":
            continue  # a realisation is unique up to a change of state basis: K's samples are compared
        a, b = ds[name].values, other[name].values
        if a.shape != b.shape:
            fail("variable '%s' has shape %s, %s has %s" % (name, a.shape, sys.argv[3], b.shape))
        scale = max(np.abs(b).max(), 1e-300)
        d = np.abs(a - b).max() / scale
        worst = max(worst, d)
        if not d <= 1e-12:
            fail("variable '%s' differs from %s by %.3g of its largest value" % (name, sys.argv[3], d))
    print("check_database: every variable equals %s's (largest difference %.3g of its largest value)" % (sys.argv[3], worst))
print("check_database: ok")
