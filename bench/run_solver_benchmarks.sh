#!/usr/bin/env bash
# Runs the solver benchmarks at the sizes docs/solvers.md reports and writes their CSVs and
# PNGs under OUT (default out/bench):
#
#   bench/run_solver_benchmarks.sh [BUILD_DIR] [OUT]
#
# BUILD_DIR defaults to build/release (tools/dev.sh's). Minutes on a 2-core machine, most of
# it the explicit Runge–Kutta runs, which are stability-bound.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build/release}"
OUT="${2:-$ROOT/out/bench}"
cmake --build "$BUILD" --target work_precision scaling >&2
"$BUILD/bench/work_precision" --out "$OUT" --t-end 0.01
"$BUILD/bench/scaling" --out "$OUT" --t-end 0.01 --solvers ida-klu,ida-dense,arkode-dopri5,genalpha
