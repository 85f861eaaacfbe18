#!/bin/bash
# Side-by-side CPU time of shotdyn binaries on one run, alternated run by run (issue 17).
#
#   bench/ab_cpu_time.sh REPEATS LABEL=BINARY [LABEL=BINARY ...] -- CASE [--set KEY=VALUE ...]
#   e.g. bench/ab_cpu_time.sh 2 main=/tmp/shotdyn_main branch=build/release/apps/shotdyn -- \
#          cases/apfsds_120mm.toml --set part.penetrator.elements=160 --set part.sabot.elements=48
#
# On the shared 2-core machine wall time swings 2-4x with the other engineers' load; user CPU
# time (/usr/bin/time %U) of the same run stays within about 10 %, so that is what is printed,
# with the step count, the model Jacobians and the launch rates from summary.json (to see the
# binaries solve the same problem). Outputs go to OUT (default out/bench/ab)/LABEL.
# LABEL=BINARY,ARG,ARG... appends those arguments to that label's runs only, e.g.
#   reduced=build/release/apps/shotdyn,--set,solver.linear_solver=klu-reduced
set -euo pipefail
reps=$1; shift
bins=()
while [ "$1" != "--" ]; do bins+=("$1"); shift; done
shift
out=${OUT:-out/bench/ab}
mkdir -p "$out"
for _ in $(seq "$reps"); do
  for lb in "${bins[@]}"; do
    label=${lb%%=*}; spec=${lb#*=}
    IFS=, read -r -a extra <<< "$spec"; binary=${extra[0]}; extra=("${extra[@]:1}")
    /usr/bin/time -f "%U %e" -o "$out/$label.time" "$binary" run "$@" "${extra[@]}" -o "$out/$label" --quiet > /dev/null 2>&1
    python3 - "$label" "$out/$label.time" "$out/$label/summary.json" <<'PY'
import json, sys
label, tpath, spath = sys.argv[1:]
user, wall = (float(x) for x in open(tpath).read().split()[-2:])
s = json.load(open(spath)); ss = s["solver_summary"]; e = s["launch"].get("at_exit")
line = f"{label:8s} user {user:7.2f} s  wall {wall:7.2f} s  steps {ss['steps']:7d}  jacobians {ss['jacobian_evaluations']:4d}  "
if e:
    line += (f"pitch rate {e['pitch_rate_rad_s']:.6f}  yaw rate {e['yaw_rate_rad_s']:.6f}  "
             f"bounce vel z {e['bounce_velocity_z_m_s']:.6e}")
else:  # a run that ends in the bore (a short t_end) has no exit values
    line += f"no shot exit (t reached {s['t_reached_s']:.6g} s)"
print(line)
PY
  done
done
