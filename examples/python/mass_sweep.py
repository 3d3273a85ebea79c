"""Parameter sweep: the optimal objective Omega* of the onshore study over the load mass, each
optimised on the reduced model (m = 3) with a small budget (docs/python.md).
Usage: python3 examples/python/mass_sweep.py [OUT_DIR]   (writes mass_sweep.png)"""
import pathlib
import sys

import matplotlib.pyplot as plt
import rfekit

base = rfekit.load_model(pathlib.Path(__file__).resolve().parents[1] / "onshore.toml")
out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out/python")
out.mkdir(parents=True, exist_ok=True)
masses = [6000.0, 8000.0, 10000.0, 12000.0]  # kg
initial, optimal = [], []
for mass in masses:
    model = base.copy()
    model.set("load.mass", mass)  # the same checks as a model file
    study = rfekit.optimize(model, max_evaluations=60, rigid=False, verify=False)
    initial.append(study.initial_objective)
    optimal.append(study.objective)
    print(f"m_N = {mass:7.0f} kg: Omega {study.initial_objective:.4f} -> {study.objective:.4f} m "
          f"({'feasible' if study.feasible else 'infeasible'})")
fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(masses, initial, "o--", label="initial drive")
ax.plot(masses, optimal, "o-", label="optimised (60 evaluations)")
ax.set(xlabel="load mass m_N [kg]", ylabel="Omega [m]", title="Optimal objective over the load mass")
ax.legend()
fig.savefig(out / "mass_sweep.png", dpi=120, bbox_inches="tight")
print(f"wrote {out / 'mass_sweep.png'}")
