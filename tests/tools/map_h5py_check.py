"""Reads a map file with h5py as a user's script would (docs/map.md), run by ctest with Debian's
/usr/bin/python3 (python3-h5py, python3-numpy):

    map_h5py_check.py RFEKIT WORKDIR

builds a 2 x 2 map on the rigid boom with the given rfekit, then checks the layout the docs
describe: shapes, names, the grid reshaping of node datasets, the stored model text and its hash.
Exit 77 (ctest: skipped) when h5py is not installed."""
import json
import os
import subprocess
import sys

try:
    import h5py
    import numpy as np
except ImportError as e:  # pragma: no cover
    print("h5py/numpy not available:", e)
    sys.exit(77)

rfekit, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
path = os.path.join(work, "map.h5")
subprocess.run([rfekit, "map", "build", "--axis", "load.mass=8000,12000",
                "--axis", "deck.heave_phase=0,180", "--boom", "rigid",
                "--max-evaluations", "30", "--threads", "1", "--quiet", "--out", path],
               check=True)


def fnv1a(text):
    h = 14695981039346656037
    for byte in text.encode("utf-8"):
        h = ((h ^ byte) * 1099511628211) % 2**64
    return "%016x" % h


with h5py.File(path, "r") as f:
    assert f.attrs["format"] == "rfekit map 1", f.attrs["format"]
    assert f.attrs["kind"] == "onshore"
    assert f.attrs["variant"] == "torque"
    assert f.attrs["model_hash"] == fnv1a(f.attrs["model_text"])
    options = json.loads(f.attrs["options"])
    assert options["boom"] == "rigid" and options["max_evaluations"] == 30, options
    names = list(f["axes/names"].asstr()[:])
    assert names == ["load.mass", "deck.heave_phase"], names
    assert list(f["axes/periodic"][:]) == [0, 1]
    shape = tuple(f["axes/shape"][:])
    assert shape == (2, 2)
    assert np.array_equal(f["axes/values/load.mass"][:], [8000.0, 12000.0])
    nodes = int(np.prod(shape))
    decision = f["nodes/decision"][:]
    assert decision.shape == (nodes, f["decision/time"].shape[0])
    assert np.all(np.isfinite(decision))
    assert list(f["decision/channel_names"].asstr()[:]) == ["torque"]
    # Row-major nodes: reshaping to the grid puts load.mass along the first index.
    point = f["nodes/point"][:].reshape(shape + (2,))
    assert np.all(point[1, :, 0] == 12000.0) and np.all(point[:, 1, 1] == 180.0)
    omega = f["nodes/objective_optimal"][:].reshape(shape)
    assert np.all(omega > 0), omega
    assert np.all(f["nodes/objective_initial"][:] >= f["nodes/objective_optimal"][:] - 1e-12)
    constraints = list(f["constraints/names"].asstr()[:])
    assert "final_height" in constraints, constraints
    assert f["nodes/constraint_values"].shape == (nodes, len(constraints))
    assert f["nodes/feasible"].dtype == np.int8
    assert np.all(f["nodes/evaluations"][:] > 0)
    assert "verification_objective" not in f["nodes"]  # not verified
print("map read back with h5py", h5py.__version__, ": Omega* =", omega.tolist())
