#!/usr/bin/env python3
"""Checks a database's frequency refinement independently of it:

    check_refinement.py BREACH CASE.toml ship.h5

The database (intact, heel 0, one heading) must have added frequencies around the peak of the
roll RAO, each with its reason. Then, at the midpoints of the final intervals around that peak,
a plain `breach bem CASE --omega ...` run (the same equilibrium: the intact 0 deg entry equals it)
gives the true roll RAO, and linear interpolation of the database's roll RAO must match it within
2 % of the peak: what the refinement promises. Exit 1 on a failure."""
import json
import subprocess
import sys

import h5py
import numpy as np


def main():
    breach, case, db = sys.argv[1:4]
    with h5py.File(db, "r") as f:
        omega = f["omega"][()]
        added = f["omega_added"][()]
        reasons = f["omega_added"].attrs["reasons"].decode()
        rao = f["rao"][()]  # (condition, heel, omega, heading, dof, complex)
        heading = f["heading"][()]
    roll = np.hypot(rao[0, 0, :, 0, 3, 0], rao[0, 0, :, 0, 3, 1])
    n_added = int(added.sum())
    print(f"check_refinement: {len(omega)} frequencies, {n_added} added")
    if n_added == 0:
        print("check_refinement: FAIL no frequency was added")
        sys.exit(1)
    if len(reasons.splitlines()) != n_added or "roll RAO" not in reasons:
        print("check_refinement: FAIL the reasons do not name one line per added frequency and the roll RAO:\n" + reasons)
        sys.exit(1)
    k = int(np.argmax(roll))
    lo, hi = max(k - 3, 0), min(k + 3, len(omega) - 1)
    mids = [0.5 * (omega[i] + omega[i + 1]) for i in range(lo, hi)]
    out = subprocess.run([breach, "bem", case, "--omega", ",".join("%.12g" % w for w in mids), "--heading", "%.12g" % np.degrees(heading[0]),
                          "--json", "--quiet"], capture_output=True, text=True)
    if out.returncode != 0:
        print("check_refinement: FAIL breach bem: " + out.stderr)
        sys.exit(1)
    res = json.loads(out.stdout)
    peak = roll.max()
    worst = 0.0
    for f in res["frequencies"]:
        w = f["omega_rad_s"]
        true = abs(complex(*f["rao"][0][3]))  # [heading][dof][re, im]
        lin = np.interp(w, omega, roll)
        worst = max(worst, abs(lin - true) / peak)
    print(f"check_refinement: roll RAO peak {peak:.4g} rad/m at {omega[k]:.4g} rad/s; linear interpolation of the database at "
          f"{len(mids)} midpoints around it within {100 * worst:.3g} % of the peak")
    if not worst < 0.02:
        print("check_refinement: FAIL more than 2 % of the peak")
        sys.exit(1)
    print("check_refinement: ok")


if __name__ == "__main__":
    main()
