"""Reduction study: the hoist-rope force of the reduced models (m = 0..6 modes) against the full
RFE model, for the onshore crane's initial drive (docs/python.md).
Usage: python3 examples/python/reduction_study.py [OUT_DIR]   (writes reduction_rope_force.png)"""
import pathlib
import sys

import matplotlib.pyplot as plt
import numpy as np
import rfekit

model = rfekit.load_model(pathlib.Path(__file__).resolve().parents[1] / "onshore.toml")
out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out/python")
out.mkdir(parents=True, exist_ok=True)
full = rfekit.simulate(model, boom="full")
fig, ax = plt.subplots(figsize=(8, 4.5))
for m in range(7):
    run = rfekit.simulate(model, modes=m, integrator="cvode")  # RK4 at 1 ms is unstable for m >= 5
    difference = run.rope_force - np.interp(run.t, full.t, full.rope_force)
    ax.plot(run.t, difference / 1e3, label=f"m = {m}: max |dS| = {np.abs(difference).max() / 1e3:.2f} kN")
ax.set(xlabel="t [s]", ylabel="S(m) - S(full) [kN]", title=f"Rope force, reduced minus full ({full.model})")
ax.legend(fontsize="small")
fig.savefig(out / "reduction_rope_force.png", dpi=120, bbox_inches="tight")
print(f"wrote {out / 'reduction_rope_force.png'}")
