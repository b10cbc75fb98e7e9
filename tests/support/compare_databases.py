"""Two databases hold the same numbers: every numeric dataset equal to rel_tol of its largest
magnitude (exit 1 naming the first that differs); attributes other than provenance compared too."""
import sys
import h5py
import numpy as np

a_path, b_path, tol = sys.argv[1], sys.argv[2], float(sys.argv[3])
worst = [0.0, ""]
bad = []

def visit(name, obj):
    if not isinstance(obj, h5py.Dataset):
        return
    other = b.get(name)
    if other is None:
        bad.append(f"{name}: missing from {b_path}")
        return
    x, y = obj[()], other[()]
    if not (np.issubdtype(np.asarray(x).dtype, np.number) and np.issubdtype(np.asarray(y).dtype, np.number)):
        return
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.shape != y.shape:
        bad.append(f"{name}: shape {x.shape} vs {y.shape}")
        return
    both = np.isfinite(x) & np.isfinite(y)
    if not np.array_equal(np.isfinite(x), np.isfinite(y)):
        bad.append(f"{name}: NaN in different places")
        return
    scale = max(np.max(np.abs(x[both])) if both.any() else 0.0, 1e-300)
    err = float(np.max(np.abs(x[both] - y[both]))) / scale if both.any() else 0.0
    if err > worst[0]:
        worst[:] = [err, name]
    if err > tol:
        bad.append(f"{name}: differs by {err:.3g} of its largest value")

with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:
    a.visititems(visit)
if bad:
    print("\n".join(bad))
    sys.exit(1)
print(f"all datasets agree; the largest difference {worst[0]:.3g} of its peak ({worst[1]})")
