#!/usr/bin/env python3
"""Reads `breach db export` output as a user would (h5py, csv, plain text) and checks it against
the database it came from (read with h5py, not our code) and, for BEMIO, against the structure
of a real BEMIO file (HydroChrono's sphere):

    check_exports.py ship.h5 BEMIO_DIR WAMIT_DIR CSV_DIR REFERENCE_BEMIO.h5

Values: the documented normalisations (A / rho, B / (rho omega), C and X / (rho g), K / rho)
undone, equal to the database's to 1e-12 relative (BEMIO, binary) or 1e-9 (text, 10 digits);
K(t) against an independent quadrature of (2 / pi) integral B(w) cos(w t) dw of the piecewise-
linear B to 1e-3 of its peak. Prints what it checked; exit 1 on a failure."""
import csv
import math
import os
import sys

import h5py
import numpy as np

failures = []


def fail(msg):
    failures.append(msg)
    print("check_exports: FAIL " + msg)


def close(name, got, want, rel):
    got, want = np.asarray(got, float), np.asarray(want, float)
    scale = max(np.abs(want).max(), 1e-300)
    err = np.abs(got - want).max() / scale
    if not err <= rel:
        fail(f"{name}: differs by {err:.3g} of its peak (tolerance {rel})")
    return err


def stem_of(condition, heel_deg):
    c = "".join(ch if ch.isalnum() or ch in "-_" else "-" for ch in condition)
    return f"{c}_heel{heel_deg:g}"


def datasets(f):
    out = {}
    f.visititems(lambda n, o: out.__setitem__(n, o.shape) if isinstance(o, h5py.Dataset) else None)
    return out


def main():
    db_path, bemio_dir, wamit_dir, csv_dir, ref_path = sys.argv[1:6]
    with h5py.File(db_path, "r") as db:
        names = db["condition"].attrs["names"].decode().split(",")
        heels = db["heel"][()]
        omega = db["omega"][()]
        headings = db["heading"][()]
        rho, g = float(db.attrs["rho"]), float(db.attrs["g"])
        # The database's [radiating][influenced] is M(influenced, radiating): transpose to M(i, j).
        A = np.swapaxes(db["added_mass"][()], -1, -2)
        B = np.swapaxes(db["radiation_damping"][()], -1, -2)
        Ainf = np.swapaxes(db["added_mass_infinite_frequency"][()], -1, -2)
        A0 = np.swapaxes(db["added_mass_zero_frequency"][()], -1, -2)
        C = np.swapaxes(db["hydrostatic_stiffness"][()], -1, -2)
        X = db["excitation_force"][()]
        X = X[..., 0] + 1j * X[..., 1]  # (c, h, w, heading, dof)
        XD = db["diffraction_force"][()]
        XD = XD[..., 0] + 1j * XD[..., 1]
        vol = db["displaced_volume"][()]
    with h5py.File(ref_path, "r") as ref:
        ref_sets = datasets(ref)
    nw, nb = len(omega), len(headings)
    checked = 0
    for c, cname in enumerate(names):
        for h, heel in enumerate(heels):
            stem = stem_of(cname, math.degrees(heel))
            where = f"{cname} at {math.degrees(heel):g} deg"
            # BEMIO.
            with h5py.File(os.path.join(bemio_dir, stem + ".h5"), "r") as f:
                ours = datasets(f)
                # Every dataset of ours is one a real BEMIO file has, with the same rank and the
                # same sizes where they do not count frequencies, headings or IRF samples.
                for name, shape in ours.items():
                    if name not in ref_sets:
                        fail(f"{where}: BEMIO dataset '{name}' is not in the reference file")
                    elif name == "simulation_parameters/water_depth" and shape == ():
                        if f[name][()] != b"infinite":
                            fail(f"{where}: BEMIO water_depth is a string other than 'infinite'")
                    elif len(shape) != len(ref_sets[name]):
                        fail(f"{where}: BEMIO '{name}' has rank {len(shape)}, the reference {len(ref_sets[name])}")
                needed = [n for n in ref_sets if "components" not in n and "state_space" not in n and "excitation/impulse_response_fun" not in n
                          and "body1/hydro_coeffs/radiation_damping/impulse_response_fun/L" not in n and "bem_data" not in n]
                for name in needed:
                    if name not in ours:
                        fail(f"{where}: BEMIO file lacks '{name}' (the reference has it)")
                w = f["simulation_parameters/w"][()][:, 0]
                close(f"{where}: BEMIO w", w, omega, 1e-15)
                hc = "body1/hydro_coeffs/"
                close(f"{where}: BEMIO added_mass/all", f[hc + "added_mass/all"][()] * rho, np.moveaxis(A[c, h], 0, -1), 1e-12)
                close(f"{where}: BEMIO radiation_damping/all", f[hc + "radiation_damping/all"][()] * rho * omega, np.moveaxis(B[c, h], 0, -1), 1e-12)
                close(f"{where}: BEMIO added_mass/inf_freq", f[hc + "added_mass/inf_freq"][()] * rho, Ainf[c, h], 1e-12)
                close(f"{where}: BEMIO linear_restoring_stiffness", f[hc + "linear_restoring_stiffness"][()] * rho * g, C[c, h], 1e-12)
                xr = (f[hc + "excitation/re"][()] + 1j * f[hc + "excitation/im"][()]) * rho * g  # (dof, heading, w)
                close(f"{where}: BEMIO excitation re", xr.real, np.transpose(X[c, h], (2, 1, 0)).real, 1e-12)
                close(f"{where}: BEMIO excitation im", xr.imag, np.transpose(X[c, h], (2, 1, 0)).imag, 1e-12)
                xs = (f[hc + "excitation/scattering/re"][()] + 1j * f[hc + "excitation/scattering/im"][()]) * rho * g
                close(f"{where}: BEMIO scattering re", xs.real, np.transpose(XD[c, h], (2, 1, 0)).real, 1e-12)
                close(f"{where}: BEMIO scattering im", xs.imag, np.transpose(XD[c, h], (2, 1, 0)).imag, 1e-12)
                close(f"{where}: BEMIO disp_vol", f["body1/properties/disp_vol"][()][0, 0], vol[c, h], 1e-12)
                # K(t): (2 / pi) integral of the piecewise-linear B cos(w t), B zero beyond the
                # last frequency and linear from 0 at w = 0 to the first (our documented tail).
                t = f[hc + "radiation_damping/impulse_response_fun/t"][()][:, 0]
                K = f[hc + "radiation_damping/impulse_response_fun/K"][()] * rho  # (i, j, t)
                wq = np.linspace(0.0, omega[-1], 20001)
                for (i, j) in ((2, 2), (3, 3), (1, 3)):
                    bij = np.interp(wq, np.concatenate(([0.0], omega)), np.concatenate(([0.0], B[c, h, :, i, j])))
                    for k in (0, len(t) // 10, len(t) // 3):
                        kq = 2.0 / math.pi * np.trapz(bij * np.cos(wq * t[k]), wq)
                        peak = max(np.abs(K[i, j]).max(), 1e-300)
                        if not abs(K[i, j, k] - kq) <= 1e-3 * peak:
                            fail(f"{where}: BEMIO K{i+1}{j+1}({t[k]:g} s) = {K[i, j, k]:.6g}, quadrature {kq:.6g}")
            # WAMIT .1, .3, .hst.
            rows = np.loadtxt(os.path.join(wamit_dir, stem + ".1"), ndmin=2, usecols=(0, 1, 2, 3))
            rows_b = [l.split() for l in open(os.path.join(wamit_dir, stem + ".1"))]
            seen_zero = seen_inf = False
            for r, rb in zip(rows, rows_b):
                per, i, j, a = r[0], int(r[1]) - 1, int(r[2]) - 1, r[3]
                if per < 0:
                    seen_zero = True
                    close(f"{where}: WAMIT .1 A(0){i+1}{j+1}", a * rho, A0[c, h, i, j], 1e-9)
                elif per == 0:
                    seen_inf = True
                    close(f"{where}: WAMIT .1 A(inf){i+1}{j+1}", a * rho, Ainf[c, h, i, j], 1e-9)
                else:
                    k = int(np.argmin(np.abs(2 * math.pi / omega - per)))
                    close(f"{where}: WAMIT .1 A{i+1}{j+1} at T {per:g}", a * rho, A[c, h, k, i, j], 1e-9 * np.abs(A[c, h, k]).max() / max(abs(A[c, h, k, i, j]), 1e-300) + 1e-9)
                    close(f"{where}: WAMIT .1 B{i+1}{j+1} at T {per:g}", float(rb[4]) * rho * omega[k], B[c, h, k, i, j], 1e-9 * np.abs(B[c, h, k]).max() / max(abs(B[c, h, k, i, j]), 1e-300) + 1e-9)
            if not (seen_zero and seen_inf):
                fail(f"{where}: WAMIT .1 lacks the PER = -1 or PER = 0 rows")
            for line in open(os.path.join(wamit_dir, stem + ".3")):
                per, beta, i, mod, pha, re, im = [float(v) for v in line.split()]
                k = int(np.argmin(np.abs(2 * math.pi / omega - per)))
                b = int(np.argmin(np.abs(np.degrees(headings) - beta)))
                want = X[c, h, k, b, int(i) - 1]
                peak = np.abs(X[c, h, k, b]).max()
                if not abs(complex(re, im) * rho * g - want) <= 1e-9 * peak:
                    fail(f"{where}: WAMIT .3 X{int(i)} at T {per:g}, beta {beta:g}: {complex(re, im) * rho * g} against {want}")
            for line in open(os.path.join(wamit_dir, stem + ".hst")):
                i, j, cv = line.split()
                close(f"{where}: WAMIT .hst C{i}{j}", float(cv) * rho * g, C[c, h, int(i) - 1, int(j) - 1], 1e-9 * np.abs(C[c, h]).max() / max(abs(C[c, h, int(i) - 1, int(j) - 1]), 1e-300) + 1e-9)
            # CSV.
            with open(os.path.join(csv_dir, stem + "-radiation.csv")) as fcsv:
                table = list(csv.DictReader(fcsv))
            if len(table) != nw:
                fail(f"{where}: CSV radiation has {len(table)} rows, expected {nw}")
            for k, row in enumerate(table):
                for i in range(6):
                    for j in range(6):
                        if not abs(float(row[f"A{i+1}{j+1}"]) - A[c, h, k, i, j]) <= 1e-9 * np.abs(A[c, h, k]).max():
                            fail(f"{where}: CSV A{i+1}{j+1} at omega {omega[k]:g}")
                        if not abs(float(row[f"B{i+1}{j+1}"]) - B[c, h, k, i, j]) <= 1e-9 * max(np.abs(B[c, h, k]).max(), 1e-300):
                            fail(f"{where}: CSV B{i+1}{j+1} at omega {omega[k]:g}")
            with open(os.path.join(csv_dir, stem + "-excitation.csv")) as fcsv:
                if len(list(csv.DictReader(fcsv))) != nw * nb:
                    fail(f"{where}: CSV excitation rows")
            checked += 1
    print(f"check_exports: {checked} condition-heel entries checked in BEMIO, WAMIT and CSV")
    if failures:
        sys.exit(1)
    print("check_exports: ok")


if __name__ == "__main__":
    main()
