"""The heave free decay of the BEMIO sphere run by `breach simulate` (its CSV) against HydroChrono's
extremes (../shared/reference/runtime/hydrochrono-sphere-decay.md, a 1 m release), scaled to the
release: each of the first eight extremes within 2 % of the release, its time within 1 %.

    check_sphere_decay.py run.csv release_m
"""
import csv
import sys

REF_T = [2.205, 4.410, 6.600, 8.790, 10.980, 13.170, 15.345, 17.535]
REF_Z = [-0.8698, 0.6425, -0.4773, 0.3520, -0.2627, 0.1931, -0.1449, 0.1058]


def main():
    path, release = sys.argv[1], float(sys.argv[2])
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    head = rows[0]
    t = [float(r[head.index("t_s")]) for r in rows[1:]]
    z = [float(r[head.index("heave_m")]) for r in rows[1:]]
    z0 = z[0] - release  # the equilibrium
    dt = t[1] - t[0]
    ex = []
    for i in range(1, len(z) - 1):
        a, b, c = z[i - 1], z[i], z[i + 1]
        if (b >= a and b > c) or (b <= a and b < c):
            cc = a - 2 * b + c
            d = 0.5 * (a - c) / cc if cc != 0 else 0.0
            ex.append((t[i] + d * dt, b - 0.25 * (a - c) * d - z0))
    bad = []
    for k in range(8):
        tt, zz = ex[k]
        if abs(zz / release - REF_Z[k]) > 0.02 or abs(tt - REF_T[k]) > 0.01 * REF_T[k]:
            bad.append(f"extreme {k + 1}: ours {zz / release:.4f} at {tt:.3f} s, HydroChrono's {REF_Z[k]} at {REF_T[k]} s")
    if bad:
        print("check_sphere_decay: " + "; ".join(bad))
        sys.exit(1)
    print(f"check_sphere_decay: ok (first extreme {ex[0][1] / release:.4f} at {ex[0][0]:.3f} s)")


main()
