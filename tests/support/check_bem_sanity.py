#!/usr/bin/env python3
"""Reads a `breach bem` HDF5 result as a user would (h5py) and checks its sanity figures
against limits given on the command line:

    check_bem_sanity.py FILE.h5 --energy 0.02 --haskind 0.02 --symmetry 0.02

Every frequency: every diagonal damping >= 0, B positive semi-definite (normalised smallest
eigenvalue >= -1e-3), the radiated-energy balance, Haskind against the direct excitation and
the asymmetry of A and B within the limits. Prints the worst figures; exit 1 on a failure."""
import argparse
import sys

import h5py
import numpy as np


def main():
    p = argparse.ArgumentParser()
    p.add_argument("file")
    p.add_argument("--energy", type=float, required=True)
    p.add_argument("--haskind", type=float, required=True)
    p.add_argument("--symmetry", type=float, required=True)
    a = p.parse_args()
    with h5py.File(a.file, "r") as f:
        omega = f["omega_rad_s"][()]
        b = f["damping"][()]
        s = {k: f["sanity/" + k][()] for k in f["sanity"]}
    bad = []
    for i, w in enumerate(omega):
        d = np.diag(b[i])
        scale = np.abs(d).max()
        if (d < -1e-9 * scale).any():
            bad.append(f"omega {w:g}: a diagonal damping is negative: {d}")
        if s["damping_min_eigenvalue"][i] < -1e-3:
            bad.append(f"omega {w:g}: B not positive semi-definite ({s['damping_min_eigenvalue'][i]:.3g})")
        for key, limit in (("energy_error", a.energy), ("haskind_error", a.haskind),
                           ("added_mass_asymmetry", a.symmetry), ("damping_asymmetry", a.symmetry)):
            if not s[key][i] <= limit:
                bad.append(f"omega {w:g}: {key} {s[key][i]:.4f} over {limit}")
    print("check_bem_sanity: %d frequencies, worst energy %.4f, Haskind %.4f, A asymmetry %.4f, B asymmetry %.4f" % (
        len(omega), s["energy_error"].max(), s["haskind_error"].max(), s["added_mass_asymmetry"].max(), s["damping_asymmetry"].max()))
    for line in bad:
        print("check_bem_sanity: " + line)
    if bad:
        sys.exit(1)
    print("check_bem_sanity: ok")


if __name__ == "__main__":
    main()
