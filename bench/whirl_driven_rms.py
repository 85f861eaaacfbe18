#!/usr/bin/env python3
"""The driven whirl rod of issue 17 through the CLI: RMS error of the mid-span orbit, steps, failures.

    bench/whirl_driven_rms.py [--build build/release] [--out out/bench/whirl_driven]
                              [--elements 200,1600] [--rtol 1e-5] [--ratio 0.5] [--t-end 0.2]
                              [--set KEY=VALUE]... [--variant LABEL@RTOL:KEY=VALUE,...]... [--repeats N]

The case is cases/whirl_rod_driven.toml (steel 1.0 m x 10 mm, half-sine bow delta0 = 1 mm,
pinned, spin held by the drive) with the drive and the initial spin at RATIO x f1, f1 =
(pi / (2 L^2)) sqrt(E I / (rho A)) = 20.311 Hz its analytic first whirling speed, to t_end 0.2 s, the mid-span node recorded every 1 ms.
IDA's absolute tolerances are scaled with rtol as WithRtol does.

Exact first-mode answer (Euler-Bernoulli, mode sin(pi x / L), the bow turning with the spin):
with w = y + i z at mid-span, w'' + w1^2 (w - delta0 e^{i W t}) = 0, w(0) = delta0,
w'(0) = i W delta0 (the bowed rod spinning rigidly, the case's initial state), r = W / w1:
    w = A e^{i W t} + B e^{i w1 t} + C e^{-i w1 t},  A = delta0 / (1 - r^2),
    B + C = delta0 - A,  B - C = r (B + C).
Rotary inertia, shear and gyroscopic terms shift w1 by O((pi r_g / L)^2) ~ 6e-5 here, below
the errors reported. (Until 2026-12-21 f1 was rounded to 20.3 Hz, 5.5e-4 low: that alone put a
0.17 % floor under the error and let an integrator's phase lag partly cancel against it.)
CPU is the child's user + system time (resource.getrusage), wall the solver's own.
--variant runs settings side by side instead of the --rtol sweep: each variant at its own rtol
with its own extra keys (after --set), all variants one after the other, the whole round
--repeats times (default 1), so CPU times compare within one run, e.g.
    --variant default@2e-6: --variant turn@3e-6:solver.jacobian_max_turn=0.05 --repeats 2 The error is RMS_t |w - w_exact| / RMS_t |w_exact| over the outputs.
"""
import argparse
import cmath
import csv
import json
import math
import os
import re
import resource
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# The case's rod: E [Pa], rho [kg/m^3], diameter [m], length [m].
E_PA, RHO_KG_M3, DIAMETER_M, LENGTH_M = 210e9, 7850.0, 0.010, 1.0
F1_HZ = math.pi / (2 * LENGTH_M ** 2) * math.sqrt(E_PA * DIAMETER_M ** 2 / (16 * RHO_KG_M3))  # EI/(rho A) = E d^2 / 16 rho
BOW_M = 1.0e-3


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    p.add_argument("--out", default=os.path.join(ROOT, "out", "bench", "whirl_driven"))
    p.add_argument("--elements", default="200,1600")
    p.add_argument("--rtol", default="1e-5")
    p.add_argument("--ratio", type=float, default=0.5)
    p.add_argument("--t-end", type=float, default=0.2)
    p.add_argument("--set", action="append", default=[])
    p.add_argument("--variant", action="append", default=[])
    p.add_argument("--repeats", type=int, default=1)
    p.add_argument("--case", default=os.path.join(ROOT, "cases", "whirl_rod_driven.toml"),
                   help="a variant of the driven rod (e.g. penalty pins, no drive); same rod and bow")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    spin = args.ratio * 2 * math.pi * F1_HZ
    with open(args.case) as f:
        text = f.read()
    text = re.sub(r"^spin_rate = [0-9.]+", f"spin_rate = {spin:.6f}", text, flags=re.M)
    text = re.sub(r"^nodes = \[.*\]", "nodes = [{ part = \"rod\", x = 0.5 }]", text, flags=re.M)
    text = re.sub(r"^snapshot_times = \[.*\]", "snapshot_times = []", text, flags=re.M)
    case = os.path.join(args.out, "whirl_driven.toml")
    with open(case, "w") as f:
        f.write(text)
    w1 = 2 * math.pi * F1_HZ
    r = spin / w1
    a = BOW_M / (1 - r * r)
    bc = BOW_M - a
    b, c = bc * (1 + r) / 2, bc * (1 - r) / 2

    def exact(t):
        return a * cmath.exp(1j * spin * t) + b * cmath.exp(1j * w1 * t) + c * cmath.exp(-1j * w1 * t)

    print(f"spin {spin:.4f} rad/s ({args.ratio} f1), t_end {args.t_end} s")
    plan = []  # (label, rtol, extra sets)
    for v in args.variant:
        head, _, keys = v.partition(":")
        label, _, rtol_text = head.partition("@")
        if not label or not rtol_text:
            sys.exit(f"--variant {v}: expected LABEL@RTOL:KEY=VALUE,...")
        plan.append((label, float(rtol_text), [k for k in keys.split(",") if k]))
    repeats = args.repeats if plan else 1
    if not plan:
        plan = [("", float(x), []) for x in args.rtol.split(",")]
    runs = [(n, *entry) for n in [int(e) for e in args.elements.split(",")] for _ in range(repeats) for entry in plan]
    for n, label, rtol, extra in runs:
        scale = rtol / 1e-6  # the case's rtol; atols are the defaults (lib/solve/solver.h) scaled alike
        out = os.path.join(args.out, f"n{n}-rtol{rtol:g}" + (f"-{label}" if label else ""))
        sets = [f"part.rod.elements={n}", f"run.t_end={args.t_end}", f"solver.rtol={rtol:g}",
                f"solver.atol_position={1e-9 * scale:g}", f"solver.atol_velocity={1e-6 * scale:g}",
                f"solver.atol_orientation={1e-9 * scale:g}", f"solver.atol_angular_velocity={1e-3 * scale:g}"]
        cmd = [os.path.join(args.build, "apps", "shotdyn"), "run", case, "-o", out, "--quiet"]
        for s in sets + args.set + extra:
            cmd += ["--set", s]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        proc = subprocess.run(cmd, capture_output=True, text=True)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        if proc.returncode != 0:
            print(f"{n} elements rtol {rtol:g}: exit {proc.returncode}: {proc.stderr.strip()[-400:]}")
            continue
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        with open(os.path.join(out, "history.csv")) as f:
            rows = list(csv.DictReader(f))
        ykey = next(k for k in rows[0] if k.endswith(".y_m") and "rod.node" in k)
        zkey = ykey[:-3] + "z_m"
        num = den = 0.0
        for row in rows:
            t = float(row["t"])
            e = exact(t)
            num += abs(complex(float(row[ykey]), float(row[zkey])) - e) ** 2
            den += abs(e) ** 2
        ss = s["solver_summary"]
        print(f"{label + '  ' if label else ''}{n:5d} el rtol {rtol:7.1e}  wall {s['timing']['solver_wall_time_s']:7.3f} s  cpu {cpu:7.3f} s  steps {ss['steps']:6d}  "
              f"ncf {ss['convergence_failures']:4d}  etf {ss['error_test_failures']:4d}  "
              f"nni {ss['newton_iterations']:5d}  jac {ss['jacobian_evaluations']:4d}  last step {ss['step_last_s']:.3g} s  "
              f"RMS error {100 * math.sqrt(num / den):.3f} %  ({ykey})", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
