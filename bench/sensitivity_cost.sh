#!/bin/bash
# Cost of IDAS forward sensitivities against central differences (issue 15), side by side
# in one run: user CPU of a plain run, of one `shotdyn sensitivity` run with n parameters
# per variant, and of the 2n + 1 plain runs of central differences (the base and p (1 ± 1 %)
# for each key, actually run), for n = 1, 2, 4.
# Usage: bench/sensitivity_cost.sh [SHOTDYN] [ELEMENTS] [-- EXTRA SENSITIVITY ARGS...]
#   (defaults: build/release/apps/shotdyn, 12). Environment: CASE (cases/rifled_30mm.toml),
#   ELEMENTS_KEYS (the element counts to set, "KEY=N,KEY=N", default
#   part.projectile.elements=ELEMENTS), KEYS (four keys, space-separated), VARIANTS (several
#   sets of extra sensitivity arguments separated by '|', each measured in the same run, e.g.
#   VARIANTS="|--no-sensitivity-error-test|--sensitivity-tolerance-factor 30"; an empty set
#   is the default; the EXTRA arguments are added to every one).
set -euo pipefail
B=${1:-build/release/apps/shotdyn}
EL=${2:-12}
shift $(( $# >= 2 ? 2 : $# ))
[ "${1:-}" = "--" ] && shift
EXTRA=("$@")
CASE=${CASE:-cases/rifled_30mm.toml}
IFS=',' read -r -a MESH <<< "${ELEMENTS_KEYS:-part.projectile.elements=$EL}"
read -r -a KEYS <<< "${KEYS:-part.projectile.material.E band.driving.stiffness pressure.peak band.bourrelet.stiffness}"
IFS='|' read -r -a VARS <<< "${VARIANTS:-}"
[ ${#VARS[@]} -eq 0 ] && VARS=("")
SETS=()
for m in "${MESH[@]}"; do SETS+=(--set "$m"); done
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
cpu() { /usr/bin/time -f %U "$@" 2>&1 >/dev/null | tail -1; }
json() { python3 -c "import json; d=json.load(open('$1')); print($2)"; }
plain=$(cpu "$B" run "$CASE" "${SETS[@]}" -o "$OUT/plain" --quiet)
steps=$(json "$OUT/plain/summary.json" "d['solver_summary']['steps']")
echo "$CASE (${MESH[*]}), extra sensitivity arguments: ${EXTRA[*]:-none}"
echo "plain run: ${plain} s user, $steps steps"
echo "| n | variant | sensitivity run [s] | steps | sensitivity corrector iterations | model residuals for the sensitivities | x plain | 2n + 1 central-difference runs [s] | x plain | target (1 + 0.6 n) x |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for n in 1 2 4; do
  args=()
  for ((i = 0; i < n; ++i)); do args+=(--param "${KEYS[$i]}"); done
  rows=()
  first=""
  for var in "${VARS[@]}"; do
    read -r -a vargs <<< "$var"
    dir="$OUT/sens${n}_${#rows[@]}"
    [ -z "$first" ] && first="$dir"
    s=$(cpu "$B" sensitivity "$CASE" "${SETS[@]}" "${args[@]}" "${vargs[@]}" "${EXTRA[@]}" -o "$dir" --quiet)
    sens_steps=$(json "$dir/summary.json" "d['solver_summary']['steps']")
    iters=$(json "$dir/summary.json" "d['sensitivity']['solver']['newton_iterations']")
    resid=$(json "$dir/summary.json" "d['sensitivity']['residual_evaluations']")
    rows+=("$n|${var:-default}|$s|$sens_steps|$iters|$resid")
  done
  # The 2n + 1 runs of central differences at a step of 1 % of each key's value.
  fd=$(cpu "$B" run "$CASE" "${SETS[@]}" -o "$OUT/fd_base" --quiet)
  for ((i = 0; i < n; ++i)); do
    value=$(json "$first/summary.json" "repr(d['sensitivity']['parameters'][$i]['value'])")
    for f in 1.01 0.99; do
      v=$(python3 -c "print(repr($value * $f))")
      c=$(cpu "$B" run "$CASE" "${SETS[@]}" --set "${KEYS[$i]}=$v" -o "$OUT/fd_${i}_$f" --quiet)
      fd=$(python3 -c "print($fd + $c)")
    done
  done
  for row in "${rows[@]}"; do
    IFS='|' read -r rn rvar rs rsteps riters rresid <<< "$row"
    python3 -c "p=$plain; s=$rs; f=$fd; n=$rn; print(f'| {n} | $rvar | {s:.2f} | $rsteps | $riters | $rresid | {s/p:.2f} | {f:.2f} | {f/p:.2f} | {1+0.6*n:.1f} |')"
  done
done
