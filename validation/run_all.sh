#!/usr/bin/env bash
# Runs every validation check at full size and draws its plots.
#   validation/run_all.sh BUILD_DIR [OUT_DIR]
set -uo pipefail
BUILD="${1:?usage: run_all.sh BUILD_DIR [OUT_DIR]}"
OUT="${2:-out/validation}"
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
PY=/usr/bin/python3
status=0
for check in "$BUILD"/validation/check_*; do
  name="$(basename "$check")"; name="${name#check_}"
  echo "== $name (full size) =="
  "$check" --out "$OUT/$name" || status=1
  if [ -f "$HERE/$name/plot_$name.py" ]; then "$PY" "$HERE/$name/plot_$name.py" "$OUT/$name" || status=1; fi
done
echo "results and plots in $OUT"
exit $status
