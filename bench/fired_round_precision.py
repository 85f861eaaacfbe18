#!/usr/bin/env python3
"""Work-precision of the fired round through the CLI, one run each, side by side (issue 17).

    bench/fired_round_precision.py [--build build/release] [--out out/bench/fired]
                                   [--case cases/apfsds_120mm.toml] [--set KEY=VALUE]...
                                   [--ida-rtol 1e-4,1e-5,1e-6,1e-7] [--genalpha-step 4e-6,2e-6,1e-6]
                                   [--dopri5-rtol 1e-4,1e-5] [--repeats 1]
                                   [--reference-rtol 1e-9] [--reference DIR] [--tol KEY=VALUE]...
                                   [--skip-genalpha]

Defaults: the default round at 160 + 48 elements (penetrator + sabot). Each run is
`shotdyn run CASE --set ...` to shot exit; the launch state is summary.json launch.at_exit and
the counters are summary.json solver_summary. Errors are against ida-klu at --reference-rtol,
each relative to its own reference magnitude (issue 17's "1 % in every launch rate and bounce
velocity"). IDA's absolute tolerances are scaled with rtol as
WithRtol (lib/solve/solver.cpp) does, so rtol alone moves the accuracy; genalpha keeps the
case's tolerances (they set only its Newton test) and its step is fixed. arkode-dopri5 (explicit,
max-norm error test) gets its rtol and atols scaled as IDA's; --dopri5-rtol "" skips it.
The swept runs alternate solver by solver (ida, genalpha, dopri5, ida, ...), --repeats times,
and each run's user CPU time (getrusage of the child) is recorded: on the shared machine wall
time swings 2-4x, user time about 10 %. user_s is the median of the repeats.
--tol atol_orientation=1e-7 replaces one [solver] tolerance of the case (at the case's rtol,
then scaled with rtol) for the swept IDA runs, not the reference. --reference DIR reuses the
summary.json of an earlier reference run (OUT/reference of a previous call) instead of
running it again (≈ 30 s at 160 + 48 elements).
Writes OUT/fired_round_precision.csv and prints the table. bench/ measures speed; no test
asserts it.
"""
import argparse
import csv
import json
import os
import resource
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RATES = ("pitch_rate_rad_s", "yaw_rate_rad_s")
BOUNCE = ("bounce_velocity_y_m_s", "bounce_velocity_z_m_s")
COUNTERS = ("steps", "convergence_failures", "error_test_failures", "jacobian_evaluations",
            "linear_setups", "residual_evaluations", "newton_iterations")


def case_atols(case):
    """The [solver] tolerances of CASE (tomllib: Python ≥ 3.11, Debian 12 has 3.11)."""
    import tomllib
    with open(case, "rb") as f:
        solver = tomllib.load(f).get("solver", {})
    # Defaults as lib/solve/solver.h SolverOptions when the case leaves one out.
    return {k: solver.get(k, d) for k, d in (("rtol", 1e-6), ("atol_position", 1e-9), ("atol_velocity", 1e-6),
                                              ("atol_orientation", 1e-9), ("atol_angular_velocity", 1e-6))}


def run(args, label, extra):
    out = os.path.join(args.out, label)
    cmd = [os.path.join(args.build, "apps", "shotdyn"), "run", args.case, "-o", out, "--quiet"]
    for s in args.set + extra:
        cmd += ["--set", s]
    start = time.monotonic()
    user0 = resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime
    proc = subprocess.run(cmd, capture_output=True, text=True)
    user = resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime - user0
    wall = time.monotonic() - start
    path = os.path.join(out, "summary.json")
    if proc.returncode != 0 or not os.path.exists(path):
        sys.stderr.write(f"{label}: exit {proc.returncode}\n{proc.stderr}\n")
        return None
    with open(path) as f:
        summary = json.load(f)
    summary["process_wall_s"] = wall
    summary["process_user_s"] = user
    return summary


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    p.add_argument("--out", default=os.path.join(ROOT, "out", "bench", "fired"))
    p.add_argument("--case", default=os.path.join(ROOT, "cases", "apfsds_120mm.toml"))
    p.add_argument("--set", action="append", default=None)
    p.add_argument("--ida-rtol", default="1e-4,1e-5,1e-6,1e-7")
    p.add_argument("--genalpha-step", default="4e-6,2e-6,1e-6")
    p.add_argument("--dopri5-rtol", default="1e-4,1e-5")
    p.add_argument("--repeats", type=int, default=1)
    p.add_argument("--reference-rtol", type=float, default=1e-9)
    p.add_argument("--reference", default="")
    p.add_argument("--tol", action="append", default=[])
    p.add_argument("--skip-genalpha", action="store_true")
    args = p.parse_args()
    if args.set is None:
        args.set = ["part.penetrator.elements=160", "part.sabot.elements=48"]
    os.makedirs(args.out, exist_ok=True)
    case_tol = case_atols(args.case)
    swept_tol = dict(case_tol)
    for kv in args.tol:
        key, value = kv.split("=", 1)
        if key not in swept_tol or key == "rtol":
            sys.exit(f"--tol {kv}: expected one of {', '.join(k for k in swept_tol if k != 'rtol')}")
        swept_tol[key] = float(value)

    def scaled_sets(solver, rtol, tol):
        scale = rtol / tol["rtol"]
        return [f"run.solver={solver}", f"solver.rtol={rtol:g}"] + [
            f"solver.{k}={tol[k] * scale:g}" for k in tol if k != "rtol"]

    def values(text):
        return [float(v) for v in text.split(",") if v]

    sweeps = [[(f"ida-{r:g}", "ida-klu", r, scaled_sets("ida-klu", r, swept_tol)) for r in values(args.ida_rtol)]]
    if not args.skip_genalpha:
        sweeps.append([(f"genalpha-{h:g}", "genalpha", h, ["run.solver=genalpha", f"solver.fixed_step={h:g}"])
                       for h in values(args.genalpha_step)])
    sweeps.append([(f"dopri5-{r:g}", "arkode-dopri5", r, scaled_sets("arkode-dopri5", r, swept_tol))
                   for r in values(args.dopri5_rtol)])
    # Alternate: the i-th setting of every solver, then the (i+1)-th, so slow drifts of the
    # machine's load fall on every solver alike.
    order = [sweep[i] for i in range(max(map(len, sweeps))) for sweep in sweeps if i < len(sweep)]
    runs = [] if args.reference else [("reference", "ida-klu", args.reference_rtol,
                                       scaled_sets("ida-klu", args.reference_rtol, case_tol))]
    runs += order * args.repeats

    rows = {}
    ref = None
    if args.reference:
        with open(os.path.join(args.reference, "summary.json")) as f:
            ref = json.load(f)["launch"]["at_exit"]
    for label, solver, parameter, extra in runs:
        s = run(args, label, extra)
        if s is None:
            rows.setdefault(label, {"label": label, "solver": solver, "parameter": parameter, "status": "failed"})
            continue
        if label in rows and "user_all_s" in rows[label]:
            rows[label]["user_all_s"].append(s["process_user_s"])
            print(f"{label:16s} user {s['process_user_s']:7.2f} s (repeat)", flush=True)
            continue
        exit_state = s["launch"]["at_exit"]
        if ref is None:
            ref = exit_state
        row = {"label": label, "solver": solver, "parameter": parameter, "status": s["solver_summary"]["status"],
               "solver_wall_s": s["timing"]["solver_wall_time_s"], "user_all_s": [s["process_user_s"]]}
        for k in COUNTERS:
            row[k] = s["solver_summary"].get(k)
        for k in RATES + BOUNCE:
            row[k] = exit_state[k]
            row["err_" + k] = abs(exit_state[k] - ref[k]) / abs(ref[k])
        row["max_err"] = max(row["err_" + k] for k in RATES + BOUNCE)
        rows[label] = row
        print(f"{label:16s} user {s['process_user_s']:7.2f} s wall {row['solver_wall_s']:7.3f} s steps {row['steps']:7d} "
              f"ncf {row['convergence_failures']:4d} etf {row['error_test_failures']:4d} "
              f"jac {row['jacobian_evaluations']:4d}  err pitch {row['err_pitch_rate_rad_s']:.2e} "
              f"yaw {row['err_yaw_rate_rad_s']:.2e} bvy {row['err_bounce_velocity_y_m_s']:.2e} "
              f"bvz {row['err_bounce_velocity_z_m_s']:.2e}", flush=True)
    rows = list(rows.values())
    for r in rows:
        if "user_all_s" in r:
            r["user_s"] = statistics.median(r["user_all_s"])
            r["user_all_s"] = " ".join(f"{u:.3f}" for u in r["user_all_s"])
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    path = os.path.join(args.out, "fired_round_precision.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {path}; reference yaw rate {ref[RATES[1]]:.6g} rad/s, pitch rate {ref[RATES[0]]:.6g} rad/s, "
          f"bounce vel y {ref[BOUNCE[0]]:.6g}, z {ref[BOUNCE[1]]:.6g} m/s" if ref else "reference failed")
    return 0 if ref else 1


if __name__ == "__main__":
    sys.exit(main())
