#!/usr/bin/env bash
# Runs the solver benchmarks at the sizes docs/solvers.md and the README report and writes
# their CSVs and PNGs under OUT (default out/bench):
#
#   bench/run_solver_benchmarks.sh [BUILD_DIR] [OUT]
#
#   OUT/whirl/   work-precision (50 elements) and scaling (50-3200 elements) of the whirl rod
#   OUT/fired/   issue 17's side-by-side of the default round at 160 + 48 elements through the
#                CLI (bench/fired_round_precision.py): ida-klu rtol 1e-4..1e-7 and genalpha
#                h = 4, 2, 1 us and arkode-dopri5 rtol 1e-4, 1e-5 against ida-klu rtol 1e-9
#   OUT/whirl_driven/  the driven whirl rod at 0.5 f1 to 0.2 s, 200 and 1600 elements, against
#                the exact first-mode orbit (bench/whirl_driven_rms.py)
#   OUT/inbore/  the same for the default in-bore round (cases/apfsds_120mm.toml) to 5.6 ms,
#                just past shot exit: work-precision at the default 40-element penetrator,
#                scaling with the penetrator refined from 50 to 3200 elements, and explicit
#                RK at 1600 elements for 300 s of wall time (rk1600.csv: the time it reached)
#   OUT/barrel_cost.txt  the tank gun (shot + flexible barrel) against its rigid-bore run, user
#                CPU side by side (bench/barrel_cost.sh, docs/firing.md §11)
#
# BUILD_DIR defaults to build/release (tools/dev.sh's). About 45 minutes on a 2-core
# machine, most of it the dense and explicit runs.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/release}"
OUT="${2:-$ROOT/out/bench}"
CASE="$ROOT/cases/apfsds_120mm.toml"
cmake --build "$BUILD" --target work_precision scaling element_kernels_bench shotdyn >&2
mkdir -p "$OUT/whirl" "$OUT/inbore"
python3 "$ROOT/bench/fired_round_precision.py" --build "$BUILD" --out "$OUT/fired"
python3 "$ROOT/bench/whirl_driven_rms.py" --build "$BUILD" --out "$OUT/whirl_driven" --elements 200,1600 --rtol 1e-5
"$BUILD/bench/work_precision" --out "$OUT/whirl" --t-end 0.01
"$BUILD/bench/scaling" --out "$OUT/whirl" --t-end 0.01 --solvers ida-klu,ida-dense,arkode-dopri5,genalpha
"$BUILD/bench/work_precision" --out "$OUT/inbore" --case "$CASE" --t-end 5.6e-3 --elements 40
"$BUILD/bench/scaling" --out "$OUT/inbore" --case "$CASE" --t-end 5.6e-3 --elements 50,200,400,1000,1600,3200 \
    --solvers ida-klu,genalpha,ida-dense,arkode-dopri5 --genalpha-step 1e-6 --budget 400
"$BUILD/bench/scaling" --child 1600 --solver arkode-dopri5 --case "$CASE" --t-end 5.6e-3 --budget 300 \
    > "$OUT/inbore/rk1600.csv"
"$BUILD/bench/element_kernels_bench" --benchmark_min_time=0.5 --benchmark_out="$OUT/inbore/kernels.json" \
    --benchmark_out_format=json
# The coupled barrel run against its rigid-bore equivalent (issue 14), 5 alternated rounds.
"$ROOT/bench/barrel_cost.sh" "$BUILD/apps/shotdyn" 5 > "$OUT/barrel_cost.txt"
