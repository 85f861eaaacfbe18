#!/usr/bin/python3
"""Accuracy and cost of `shotdyn sensitivity` variants against central differences of runs.

For one parameter KEY on a fired case: the launch values' derivatives at shot exit from
`shotdyn sensitivity` in each variant (how (dF/dy) s is evaluated, sensitivities in the
error test or not, their tolerance factor), against central differences of two plain runs
at p (1 +- REL) at the case's tolerance and at a tighter reference tolerance. User CPU of
each child process from getrusage, side by side in one run.

Usage: bench/sensitivity_accuracy.py --value P [--shotdyn B] [--case C] [--set KEY=VALUE]... [--key KEY]
           [--rel 1e-2 | --step H] [--ref-rtol 1e-10] ["--variant=ARGS"]...   (--variant=... with the =)
"""
import argparse
import csv
import json
import os
import resource
import shutil
import subprocess
import tempfile

QUANTITIES = ["t_exit_s", "axial_velocity_m_s", "bounce_y_m", "bounce_z_m", "bounce_velocity_y_m_s",
              "bounce_velocity_z_m_s", "pitch_rad", "yaw_rad", "pitch_rate_rad_s", "yaw_rate_rad_s"]
SUMMARY_NAME = {"t_exit_s": "t_s"}


def run(cmd):
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    return resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime - before


def plain(args, sets, out):
    cpu = run([args.shotdyn, "run", args.case, "-o", out, "--quiet"] + sum((["--set", s] for s in sets), []))
    with open(os.path.join(out, "summary.json")) as f:
        doc = json.load(f)
    exit_values = doc["launch"]["at_exit"]
    values = {q: exit_values[SUMMARY_NAME.get(q, q)] for q in QUANTITIES}
    return cpu, values, doc["solver_summary"]["steps"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--shotdyn", default="build/release/apps/shotdyn")
    ap.add_argument("--case", default="cases/rifled_30mm.toml")
    ap.add_argument("--set", action="append", default=[], help="KEY=VALUE for every run")
    ap.add_argument("--key", default="part.projectile.material.E")
    ap.add_argument("--value", type=float, required=True, help="the key's value in the case (after --set)")
    ap.add_argument("--rel", type=float, default=1e-2)
    ap.add_argument("--step", type=float, default=None,
                    help="the difference step h itself (for a key whose value is 0, e.g. a band's tilt)")
    ap.add_argument("--ref-rtol", type=float, default=1e-10)
    ap.add_argument("--variant", action="append", default=[],
                    help="extra `shotdyn sensitivity` arguments of one variant (repeatable)")
    args = ap.parse_args()
    variants = args.variant or ["--sensitivity-error-test", "--no-sensitivity-error-test"]
    tmp = tempfile.mkdtemp()
    try:
        p = args.value
        h = args.step if args.step is not None else args.rel * args.value
        base_cpu, base, base_steps = plain(args, args.set, os.path.join(tmp, "base"))
        print(f"plain run: {base_cpu:.2f} s user, {base_steps} steps")
        fd = {}
        for label, extra in (("case rtol", []), (f"rtol {args.ref_rtol:g}", [f"solver.rtol={args.ref_rtol!r}"])):
            cpu = 0.0
            sides = []
            steps = []
            for sign in (1, -1):
                c, v, st = plain(args, args.set + extra + [f"{args.key}={p + sign * h!r}"],
                                os.path.join(tmp, f"fd{len(fd)}{sign}"))
                cpu += c
                steps.append(st)
                sides.append(v)
            fd[label] = {q: (sides[0][q] - sides[1][q]) / (2 * h) for q in QUANTITIES}
            print(f"central differences ({label}, step h = {h:g}): 2 runs {cpu:.2f} s user, steps {steps}")
        ref = fd[f"rtol {args.ref_rtol:g}"]
        rows = [("FD case rtol", None, None, fd["case rtol"])]
        for i, v in enumerate(variants):
            out = os.path.join(tmp, f"sens{i}")
            cmd = [args.shotdyn, "sensitivity", args.case, "--param", args.key, "-o", out] + \
                sum((["--set", s] for s in args.set), []) + v.split()
            cpu = run(cmd)
            with open(os.path.join(out, "summary.json")) as f:
                steps = json.load(f)["solver_summary"]["steps"]
            with open(os.path.join(out, "sensitivity.csv")) as f:
                d = {r["quantity"]: float(r["dq_dp"]) for r in csv.DictReader(f)}
            rows.append((v, cpu, steps, d))
        print(f"\nreference: central differences at rtol {args.ref_rtol:g}; entries: dq/dp and (in brackets) "
              "its relative difference from the reference")
        print("| variant | user CPU [s] | x plain | steps | " + " | ".join(QUANTITIES) + " |")
        print("|---" * (4 + len(QUANTITIES)) + "|")
        print("| reference | | | | " + " | ".join(f"{ref[q]:.4e}" for q in QUANTITIES) + " |")
        for name, cpu, steps, d in rows:
            cells = []
            for q in QUANTITIES:
                r = (d[q] - ref[q]) / abs(ref[q]) if ref[q] != 0 else float("nan")
                cells.append(f"{d[q]:.4e} ({100 * r:+.2f} %)")
            cpu_cell = f"{cpu:.2f} | {cpu / base_cpu:.1f}" if cpu is not None else " | "
            print(f"| {name} | {cpu_cell} | {steps if steps is not None else ''} | " + " | ".join(cells) + " |")
    finally:
        shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
