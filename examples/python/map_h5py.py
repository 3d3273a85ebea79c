"""A map of base functions read with h5py (docs/map.md), and queried with rfekit.map_query.
Builds a small map with the rfekit command line when none is given (3 x 3 nodes over load mass
and heave amplitude, rigid boom, 40 evaluations per node: about 5 s on 2 cores), draws the
optimal objective Omega* over the grid from the file's datasets, and marks the interpolated
drive's Omega at a point between the nodes.
Usage: python3 examples/python/map_h5py.py [OUT_DIR [MAP.h5]]   (writes map_omega.png)
The command line is $RFEKIT_BINARY, else `rfekit` on PATH."""
import os
import pathlib
import shutil
import subprocess
import sys

import h5py
import matplotlib.pyplot as plt
import numpy as np
import rfekit

out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out/python")
out.mkdir(parents=True, exist_ok=True)
path = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else out / "map.h5"
if len(sys.argv) <= 2:
    cli = os.environ.get("RFEKIT_BINARY") or shutil.which("rfekit") or sys.exit("rfekit not found")
    subprocess.run([cli, "map", "build", "--axis", "load.mass=6000,9000,12000",
                    "--axis", "deck.heave_amplitude=0.5,1,1.5", "--boom", "rigid",
                    "--max-evaluations", "40", "--quiet", "--out", str(path)], check=True)

with h5py.File(path, "r") as f:
    names = list(f["axes/names"].asstr()[:])          # axis keys, grid order
    shape = tuple(f["axes/shape"][:])                 # nodes per axis
    values = [f[f"axes/values/{n}"][:] for n in names]
    omega = f["nodes/objective_optimal"][:].reshape(shape)  # row-major: the last axis fastest
    feasible = f["nodes/feasible"][:].astype(bool).reshape(shape)
    print(f"{path}: {f.attrs['kind']} crane, variant {f.attrs['variant']}, axes {names}, "
          f"{int(feasible.sum())} of {feasible.size} optima feasible")

# A point between the nodes: the drive interpolated there, run on the map's model.
point = {n: float(np.mean(v[:2])) for n, v in zip(names, values)}
query = rfekit.map_query(path, point)
print(f"at {point}: interpolated Omega {query.objective:.4f} m "
      f"({'feasible' if query.feasible else 'infeasible'}), around it "
      + ", ".join(f"{n['objective']:.4f}" for n in query.nodes))

fig, ax = plt.subplots(figsize=(6, 4.5))
mesh = ax.pcolormesh(values[1], values[0], omega, shading="nearest", cmap="viridis")
fig.colorbar(mesh, ax=ax, label="Omega* [m]")
for i, j in zip(*np.nonzero(~feasible)):
    ax.plot(values[1][j], values[0][i], "wx", markersize=10)  # infeasible optima
ax.plot(point[names[1]], point[names[0]], "r*", markersize=14,
        label=f"query: Omega = {query.objective:.3f} m"
              + ("" if query.checks_passed else " (infeasible)"))
ax.set(xlabel=names[1], ylabel=names[0], title="Optimal Omega* over the map (x: infeasible)")
ax.legend(loc="upper right")
fig.savefig(out / "map_omega.png", dpi=120, bbox_inches="tight")
print(f"wrote {out / 'map_omega.png'}")
