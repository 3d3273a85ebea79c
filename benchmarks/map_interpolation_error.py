"""Interpolation error of a map of base functions (docs/map.md, "Measurements"): at off-grid
points, Omega of the interpolated drive (rfekit map query) against a fresh optimum there (a
one-node map: RunCase from the kind's initial drive), for a coarse and a finer grid.

    /usr/bin/python3 benchmarks/map_interpolation_error.py build/release/tools/rfekit WORKDIR [OPTIONS...]

OPTIONS go to every map build (default: --boom rigid). Prints one line per point and the median
and maximum of (Omega_interpolated - Omega_fresh) / Omega_fresh per grid, and how many
interpolated drives are feasible."""
import json
import os
import statistics
import subprocess
import sys

rfekit, work = sys.argv[1], sys.argv[2]
options = sys.argv[3:] or ["--boom", "rigid"]
os.makedirs(work, exist_ok=True)
grids = {
    "2x2": ["load.mass=8000,12000", "deck.heave_amplitude=0.5,1.5"],
    "3x3": ["load.mass=8000,10000,12000", "deck.heave_amplitude=0.5,1,1.5"],
}
points = [(9000, 0.75), (11000, 1.25), (9000, 1.25), (11000, 0.75), (9500, 1.1), (10500, 0.6)]


def run(args):
    # Exit 3: finished, outputs written, the drive infeasible (reported in summary.json).
    r = subprocess.run([rfekit] + args, capture_output=True, text=True)
    if r.returncode not in (0, 3):
        raise RuntimeError("rfekit %s: exit %d\n%s" % (" ".join(args), r.returncode, r.stderr))
    return r.stdout


def build(name, axes):
    path = os.path.join(work, name + ".h5")
    args = ["map", "build", "--quiet", "--threads", "2", "--out", path] + options
    for a in axes:
        args += ["--axis", a]
    run(args)
    return path


maps = {name: build(name, axes) for name, axes in grids.items()}
errors = {name: [] for name in grids}
feasible = {name: 0 for name in grids}
for m, a in points:
    fresh_map = build("fresh_%g_%g" % (m, a), ["load.mass=%g" % m, "deck.heave_amplitude=%g" % a])
    out = os.path.join(work, "q")
    run(["map", "query", fresh_map, "--at", "load.mass=%g" % m, "--at",
         "deck.heave_amplitude=%g" % a, "--out", out, "--quiet"])
    fresh = json.load(open(os.path.join(out, "summary.json")))["interpolated"]
    line = "load.mass=%g deck.heave_amplitude=%g: fresh %.5f%s" % (
        m, a, fresh["objective"], "" if fresh["feasible"] else " (infeasible)")
    for name, path in maps.items():
        run(["map", "query", path, "--at", "load.mass=%g" % m, "--at",
             "deck.heave_amplitude=%g" % a, "--out", out, "--quiet"])
        q = json.load(open(os.path.join(out, "summary.json")))["interpolated"]
        e = (q["objective"] - fresh["objective"]) / fresh["objective"]
        errors[name].append(e)
        feasible[name] += bool(q["feasible"])
        line += "; %s %.5f (%+.2f %%%s)" % (name, q["objective"], 100 * e,
                                            "" if q["feasible"] else ", infeasible")
    print(line)
for name in grids:
    e = errors[name]
    print("%s: relative difference median %+.2f %%, max |.| %.2f %%; %d of %d interpolated drives feasible"
          % (name, 100 * statistics.median(e), 100 * max(abs(x) for x in e), feasible[name], len(e)))
