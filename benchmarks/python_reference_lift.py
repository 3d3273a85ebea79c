#!/usr/bin/python3
"""A plain-Python reference of rfekit's m = 3 onshore lift, timed beside rfekit in one run.

The same equations as rfekit's reduced onshore crane (docs/onshore-crane.md: the floating-frame
modal boom of docs/rfe-model.md section 6, the luffing and hoist ropes, the drum, the load and the
heaving deck), written out with Python floats and lists and integrated by a textbook RK4 at the
model's 1 ms step over the 9 s lift; the objective is the paper's eq. (17),
Omega = max over the steps in [t_A, t_B) of k_r dl / (m_N g).

The script needs no eigen-solver and no static solve: it takes the model's constants (the modal
basis J_O, S_1, h, d, psi_T, Omega^2, C_p, the rope, drum, load and deck data, the initial state
of the static equilibrium and the initial torque drive's knots) from `rfekit bench --reference`,
which it runs first; the same `rfekit bench` run times rfekit's own lift of that drive (median of
`--repeat` runs, CPU time). It then prints both objectives, their relative difference (the two
codes solve the same model: expect ~1e-12, rounding only; it fails above 1e-6), both times and
their ratio (docs/benchmarks.md).

Usage (from the repository root, after building the release preset):
    /usr/bin/python3 benchmarks/python_reference_lift.py [--rfekit build/release/tools/rfekit]
        [--repeat 3] [--rfekit-repeat 21] [--model MODEL.toml]
Standard library only.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time


def load_reference(rfekit, model, repeat):
    """Runs `rfekit bench --reduced-only --reference FILE --json FILE` and reads both files."""
    with tempfile.TemporaryDirectory() as folder:
        ref_path = os.path.join(folder, "reference.json")
        bench_path = os.path.join(folder, "bench.json")
        command = [rfekit, "bench", "--reduced-only", "--no-same-integrator", "--quiet",
                   "--repeat", str(repeat), "--reference", ref_path, "--json", bench_path]
        if model:
            command.insert(2, model)
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
        with open(ref_path) as f:
            reference = json.load(f)
        with open(bench_path) as f:
            bench = json.load(f)
    return reference, bench


class Lift:
    """The m-mode onshore crane: x = [phi, alpha, x_N, y_N, p_1..p_m, and their rates]."""

    def __init__(self, c):
        b = c["boom"]
        self.m = len(b["omega"])
        self.L, self.J_O, self.S_1 = b["length"], b["J_O"], b["S_1"]
        self.h, self.d, self.psi = b["h"], b["d"], b["psi_tip"]
        self.omega2 = [w * w for w in b["omega"]]
        self.C = b["damping"]
        self.hh = sum(v * v for v in self.h)
        self.g, self.m_N = c["gravity"], c["load_mass"]
        lf = c["luffing"]
        self.P_L, self.k_L, self.b_L, self.l_L0 = (lf["anchor"], lf["stiffness"], lf["damping"],
                                                   lf["unstretched"])
        ho = c["hoist"]
        self.D, self.EA, self.beta_r, self.r_b = ho["drum"], ho["EA"], ho["damping_time"], \
            ho["drum_radius"]
        self.l_u0, self.l_u_min = ho["unstretched_at_zero"], ho["min_unstretched"]
        w = c["winch"]
        if not w["torque_driven"]:
            raise SystemExit("the reference is written for the torque variant")
        self.J_b, self.b_alpha = w["inertia"], w["viscous_damping"]
        dk = c["deck"]
        self.y_d0, self.r_d, self.w_d, self.beta_d = (dk["mean"], dk["amplitude"],
                                                      dk["frequency"], dk["phase"])
        self.k_c, self.b_c, self.mu, self.v_eps = (dk["contact_stiffness"], dk["contact_damping"],
                                                   dk["friction_coefficient"],
                                                   dk["friction_velocity"])
        dr = c["drive"]
        if dr["interpolation"] != "piecewise_linear":
            raise SystemExit("the reference evaluates piecewise-linear drives only")
        self.knots = dr["times"]
        self.values = [v * dr["scale"] for v in dr["values"]]
        self.nq = 4 + self.m

    def torque(self, t):
        """The drive M(t) (N m), piecewise linear (paper eq. 21), constant outside the knots."""
        k, v = self.knots, self.values
        if t <= k[0]:
            return v[0]
        if t >= k[-1]:
            return v[-1]
        i = 0
        while t > k[i + 1]:
            i += 1
        return v[i] + (t - k[i]) * (v[i + 1] - v[i]) / (k[i + 1] - k[i])

    def evaluate(self, t, x):
        """Returns (x', elongation ratio k_r dl / (m_N g)); None when the rope is wound up."""
        m, nq = self.m, self.nq
        phi, alpha, x_N, y_N = x[0], x[1], x[2], x[3]
        phi_d, alpha_d, vx_N, vy_N = x[nq], x[nq + 1], x[nq + 2], x[nq + 3]
        p = x[4:4 + m]
        p_d = x[nq + 4:nq + 4 + m]
        c, s = math.cos(phi), math.sin(phi)
        L = self.L
        # The tip r_T = R(phi) [L, w_T] and its velocity.
        w_T = sum(a * b for a, b in zip(self.psi, p))
        w_T_d = sum(a * b for a, b in zip(self.psi, p_d))
        x_T, y_T = c * L - s * w_T, s * L + c * w_T
        dT = (-c * w_T - s * L, -s * w_T + c * L)  # dr_T / dphi
        e_n = (-s, c)
        vx_T = phi_d * dT[0] + w_T_d * e_n[0]
        vy_T = phi_d * dT[1] + w_T_d * e_n[1]
        # Luffing rope P_L -> tip.
        dx, dy = self.P_L[0] - x_T, self.P_L[1] - y_T
        l_L = math.hypot(dx, dy)
        ex, ey = dx / l_L, dy / l_L
        S_L = 0.0
        if l_L > self.l_L0:
            S_L = max(0.0, self.k_L * (l_L - self.l_L0) - self.b_L * (ex * vx_T + ey * vy_T))
        # Hoist rope drum D -> tip sheave -> load.
        d1x, d1y = self.D[0] - x_T, self.D[1] - y_T
        d2x, d2y = x_N - x_T, y_N - y_T
        l1, l2 = math.hypot(d1x, d1y), math.hypot(d2x, d2y)
        e1x, e1y, e2x, e2y = d1x / l1, d1y / l1, d2x / l2, d2y / l2
        l_u = self.l_u0 - self.r_b * alpha
        if not l_u > self.l_u_min:
            return None
        k_r = self.EA / l_u
        dl = l1 + l2 - l_u
        dl_d = (-(e1x * vx_T + e1y * vy_T) + e2x * (vx_N - vx_T) + e2y * (vy_N - vy_T)
                + self.r_b * alpha_d)
        S = max(0.0, k_r * (dl + self.beta_r * dl_d)) if dl > 0.0 else 0.0
        # Deck (eq. 15) and its contact with the load.
        y_d = self.y_d0 + self.r_d * math.sin(self.w_d * t + self.beta_d)
        y_d_d = self.r_d * self.w_d * math.cos(self.w_d * t + self.beta_d)
        delta = y_d - y_N
        F_c = max(0.0, self.k_c * delta + self.b_c * (y_d_d - vy_N)) if delta > 0.0 else 0.0
        F_f = -self.mu * F_c * math.tanh(vx_N / self.v_eps) if F_c > 0.0 else 0.0
        # Forces at the tip and on the load; the drum.
        Fx = S_L * ex + S * (e1x + e2x)
        Fy = S_L * ey + S * (e1y + e2y)
        alpha_dd = (self.torque(t) - S * self.r_b - self.b_alpha * alpha_d) / self.J_b
        # The modal boom (Schur complement of the identity block).
        Q_theta = Fx * dT[0] + Fy * dT[1]
        Q_n = Fx * e_n[0] + Fy * e_n[1]
        pp = sum(v * v for v in p)
        r_theta = (-2.0 * phi_d * sum(a * b for a, b in zip(p, p_d))
                   - self.g * (self.S_1 * c - s * sum(a * b for a, b in zip(self.d, p))) + Q_theta)
        r_p = [phi_d * phi_d * p[k] - self.omega2[k] * p[k]
               - sum(self.C[k][j] * p_d[j] for j in range(m))
               - self.g * c * self.d[k] + Q_n * self.psi[k] for k in range(m)]
        phi_dd = (r_theta - sum(a * b for a, b in zip(self.h, r_p))) / (self.J_O + pp - self.hh)
        p_dd = [r_p[k] - self.h[k] * phi_dd for k in range(m)]
        xdot = x[nq:] + [phi_dd, alpha_dd, (F_f - S * e2x) / self.m_N,
                         (F_c - S * e2y) / self.m_N - self.g] + p_dd
        return xdot, k_r * dl / (self.m_N * self.g)


def run_lift(lift, x0, t_A, t_B, h):
    """RK4 at step h from t_A to t_B; Omega = max of the elongation ratio over [t_A, t_B)."""
    n = round((t_B - t_A) / h)
    x = list(x0)
    size = len(x)
    omega = -math.inf
    t = t_A
    for k in range(n):
        t = t_A + k * h
        k1, ratio = lift.evaluate(t, x)
        omega = max(omega, ratio)  # the sample at the step's start: t in [t_A, t_B)
        r = lift.evaluate(t + 0.5 * h, [x[i] + 0.5 * h * k1[i] for i in range(size)])
        k2 = r[0]
        r = lift.evaluate(t + 0.5 * h, [x[i] + 0.5 * h * k2[i] for i in range(size)])
        k3 = r[0]
        r = lift.evaluate(t + h, [x[i] + h * k3[i] for i in range(size)])
        k4 = r[0]
        x = [x[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]) for i in range(size)]
    return omega, x


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rfekit", default="build/release/tools/rfekit")
    parser.add_argument("--model", default="", help="a model file (default: the built-in one)")
    parser.add_argument("--repeat", type=int, default=3, help="Python lifts (median)")
    parser.add_argument("--rfekit-repeat", type=int, default=21, help="rfekit lifts (median)")
    args = parser.parse_args()

    reference, bench = load_reference(args.rfekit, args.model, args.rfekit_repeat)
    entry = next(e for e in bench["models"] if e["name"] == "modal-3")
    lift = Lift(reference)
    times = []
    omega = math.nan
    for _ in range(args.repeat):
        start = time.process_time()
        omega, _ = run_lift(lift, reference["initial_state"], reference["t_A"], reference["t_B"],
                            reference["dt"])
        times.append(time.process_time() - start)
    python_seconds = sorted(times)[len(times) // 2]
    rfekit_omega = entry["objective"]
    rfekit_seconds = entry["lift_seconds"]
    relative = abs(omega - rfekit_omega) / abs(rfekit_omega)
    print(f"model: {reference['model']}, RK4 at {reference['dt']} s over "
          f"[{reference['t_A']}, {reference['t_B']}] s, the initial torque drive")
    print(f"Omega  python {omega:.12g}  rfekit {rfekit_omega:.12g}  relative difference "
          f"{relative:.2e}")
    print(f"lift   python {python_seconds * 1e3:.1f} ms (median of {args.repeat}, CPU)  rfekit "
          f"{rfekit_seconds * 1e3:.3f} ms (median of {args.rfekit_repeat}, CPU)  ratio "
          f"{python_seconds / rfekit_seconds:.0f}x")
    print(f"python {sys.version.split()[0]}; rfekit machine {json.dumps(bench.get('machine'))}")
    if not relative <= 1e-6:
        print("error: the two codes disagree by more than 1e-6 (relative): not the same model")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
