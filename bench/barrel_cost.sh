#!/bin/bash
# Cost of the coupled barrel run against the rigid-bore run of the same round (issue 14), side
# by side in one run: CASE as written (the shot in its flexible, recoiling [barrel]) and the
# same case with the [barrel] tables removed and bore.radius set to the barrel's bore (the
# shot on the rigid straight bore, same mesh, tolerance, bands, pressure and gravity),
# alternated round by round. Prints per round the user CPU (/usr/bin/time %U: on the shared
# 2-core machine wall time swings 2-4x with the load, user CPU of one run stays within ~10 %),
# steps, Jacobians and the pitch rate at exit of each, and at the end the median CPU of each
# and their ratio (median of the per-round ratios beside it).
#
# Usage: bench/barrel_cost.sh [SHOTDYN] [ROUNDS] [-- --set KEY=VALUE ...]
#   defaults build/release/apps/shotdyn, 5 rounds; CASE (cases/tank_gun_120mm.toml),
#   BORE_RADIUS (0.06: half the barrel's inner diameter at the muzzle); the --set arguments
#   go to both runs (e.g. shot elements).
set -euo pipefail
B=${1:-build/release/apps/shotdyn}
ROUNDS=${2:-5}
shift $(( $# >= 2 ? 2 : $# ))
[ "${1:-}" = "--" ] && shift
SETS=("$@")
CASE=${CASE:-cases/tank_gun_120mm.toml}
R=${BORE_RADIUS:-0.06}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
# The rigid-bore case: every [barrel] / [[barrel.*]] table dropped, bore.radius added.
/usr/bin/python3 - "$CASE" "$OUT/rigid.toml" "$R" <<'PY'
import re, sys
src, dst, radius = sys.argv[1:]
out, skip = [], False
for line in open(src).read().splitlines():
    m = re.match(r"\s*\[\[?\s*([A-Za-z0-9_.]+)\s*\]\]?", line)
    if m:
        skip = m.group(1) == "barrel" or m.group(1).startswith("barrel.")
        if not skip and m.group(1) == "bore" and line.strip() == "[bore]":
            out += [line, f"radius = {radius}"]
            continue
    if not skip:
        out.append(line)
open(dst, "w").write("\n".join(out) + "\n")
PY
echo "$CASE against its rigid-bore equivalent (bore.radius = $R), ${ROUNDS} rounds, extra: ${SETS[*]:-none}"
run() {  # label case
  /usr/bin/time -f "%U" -o "$OUT/$1.time" "$B" run "$2" "${SETS[@]}" -o "$OUT/$1" --quiet > /dev/null 2>&1
  /usr/bin/python3 - "$1" "$OUT/$1.time" "$OUT/$1/summary.json" <<'PY'
import json, sys
label, tpath, spath = sys.argv[1:]
user = float(open(tpath).read().split()[-1])
s = json.load(open(spath)); ss = s["solver_summary"]; e = s["launch"]["at_exit"]
print(f"{label:8s} user {user:7.2f} s  steps {ss['steps']:6d}  jacobians {ss['jacobian_evaluations']:4d}  "
      f"pitch rate {e['pitch_rate_rad_s']:+.6f} rad/s")
with open(tpath + ".all", "a") as f:
    f.write(f"{user}\n")
PY
}
for i in $(seq "$ROUNDS"); do
  echo "round $i"
  if (( i % 2 )); then run coupled "$CASE"; run rigid "$OUT/rigid.toml"; else run rigid "$OUT/rigid.toml"; run coupled "$CASE"; fi
done
/usr/bin/python3 - "$OUT/coupled.time.all" "$OUT/rigid.time.all" <<'PY'
import statistics, sys
c = [float(x) for x in open(sys.argv[1])]
r = [float(x) for x in open(sys.argv[2])]
mc, mr = statistics.median(c), statistics.median(r)
ratios = [a / b for a, b in zip(c, r)]
print(f"median user CPU: coupled {mc:.3f} s, rigid bore {mr:.3f} s; ratio {mc / mr:.3f} "
      f"(per-round ratios {min(ratios):.3f}-{max(ratios):.3f}, median {statistics.median(ratios):.3f})")
PY
