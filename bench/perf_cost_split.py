#!/usr/bin/env python3
"""Where a shotdyn run's user CPU goes, from `perf record --call-graph dwarf` samples (issue 17).

    bench/perf_cost_split.py RUN.summary.json PERF.data [PERF.data ...]

Each sample (perf record -e cpu-clock:u, so user CPU only, whatever the machine's load) goes to
the first of these parts that any frame of its call stack names:
  jacobian     the model's Jacobian (Assembler/ShotModel::Jacobian, IDA's Jacobian callback with its
               cj shifts, the AD types only the Jacobian uses)
  factor       the Newton matrix's factorisation (IDA's linear set-up, genalpha's FactorAt, KLU factor)
  solve        linear solves (SUNLinSolSolve, KLU solve, ReducedKlu::Solve with its Schur reduction)
  residual     the model's residual (Assembler::Residual)
  output       the recorder (history, launch, snapshots, invariants)
  integrator   the rest of the stepping (IDASolve, genalpha's AttemptStep: vector operations, error
               test, prediction, interpolation)
  setup        everything else (loading, building the model, start-up)
Several PERF.data files (repeats of one setting) are pooled. With the run's counters from
RUN.summary.json it prints each part's share, its CPU [s] scaled to the pooled samples' mean, and
the cost per residual evaluation and per linear solve (one per Newton iteration). bench/
measures speed; no test asserts it.
"""
import json
import re
import subprocess
import sys

PARTS = [
    # The element's nested AD (over 11 unknowns) and the interface link's AD over 39 are the
    # Jacobian's only: their deep frames defeat the unwinder, so they are named themselves.
    ("jacobian", re.compile(r"Assembler8Jacobian|ShotModel8Jacobian|JacobianCallback|CjShiftedJacobian"
                            r"|MatrixIdLi39E|MatrixINS\d_INS\d_IdLi11E")),
    ("factor", re.compile(r"SUNLinSolSetup|idaLsSetup|klu_l_factor|klu_l_refactor|FactorAt|KluSystem6Factor")),
    ("solve", re.compile(r"SUNLinSolSolve|klu_l_solve|ReducedKlu5Solve|KluSystem5Solve|SolveCorrection")),
    ("residual", re.compile(r"Assembler8Residual")),
    ("output", re.compile(r"Recorder|CsvWriter|ComputeInvariants|PotentialEnergy|Snapshot")),
    ("integrator", re.compile(r"IDASolve|GenAlphaRun11AttemptStep|StepThroughOutputs")),
]


def samples(path):
    """Per-part user CPU [ns] of one perf.data file: the sum of its samples' periods (for the
    cpu-clock event a sample's period is the CPU time it stands for, whatever perf record's -F)."""
    text = subprocess.run(["perf", "script", "-i", path, "-F", "period,ip,sym", "--no-demangle"], capture_output=True,
                          text=True, check=True).stdout
    counts = {name: 0 for name, _ in PARTS}
    counts["setup"] = 0
    for stack in text.split("\n\n"):
        if not stack.strip():
            continue
        period = int(stack.split(None, 1)[0])  # the sample's first line is its period
        for name, pattern in PARTS:
            if pattern.search(stack):
                counts[name] += period
                break
        else:
            counts["setup"] += period
    return counts


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        s = json.load(f)["solver_summary"]
    files = sys.argv[2:]
    total = {}
    for path in files:
        for k, v in samples(path).items():
            total[k] = total.get(k, 0) + v
    n = sum(total.values())  # ns of user CPU in all files
    mean_s = n / len(files) * 1e-9
    print(f"{s['solver']}: {s['steps']} steps, {s['residual_evaluations']} residuals, {s['newton_iterations']} Newton "
          f"iterations (= solves), {s['linear_setups']} factorisations, {s['jacobian_evaluations']} model Jacobians; "
          f"{n * 1e-9:.3f} s of samples in {len(files)} runs, mean {mean_s:.3f} s user")
    for k, v in total.items():
        cpu = v / n * mean_s
        extra = ""
        if k == "residual" and s["residual_evaluations"]:
            extra = f"  {1e6 * cpu / s['residual_evaluations']:.1f} µs per residual"
        elif k == "solve" and s["newton_iterations"]:  # an explicit method (arkode-dopri5) solves nothing
            extra = f"  {1e6 * cpu / s['newton_iterations']:.1f} µs per solve"
        elif k == "factor" and s["linear_setups"]:
            extra = f"  {1e3 * cpu / s['linear_setups']:.2f} ms per factorisation"
        elif k == "jacobian" and s["jacobian_evaluations"]:
            extra = f"  {1e3 * cpu / s['jacobian_evaluations']:.2f} ms per model Jacobian"
        print(f"  {k:11s} {100 * v / n:5.1f} %  {cpu:6.3f} s  {1e6 * cpu / s['steps']:6.1f} µs/step{extra}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
