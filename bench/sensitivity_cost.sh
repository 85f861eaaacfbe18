#!/bin/bash
# Cost of IDAS forward sensitivities against central differences (issue 15), side by side
# in one run: user CPU of a plain run, of 2n + 1 plain runs, and of one `shotdyn
# sensitivity` run with n parameters, for n = 1, 2, 4 (the last two add ρ, the stiffness-
# proportional damping and the nodal linear damping, all affine keys).
# Usage: bench/sensitivity_cost.sh [SHOTDYN] [ELEMENTS]   (defaults: build/release/apps/shotdyn, 12)
set -euo pipefail
B=${1:-build/release/apps/shotdyn}
EL=${2:-12}
CASE=cases/rifled_30mm.toml
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
KEYS=(part.projectile.material.E part.projectile.material.rho part.projectile.damping.stiffness_proportional
      part.projectile.damping.nodal_linear)
cpu() { /usr/bin/time -f %U "$@" 2>&1 >/dev/null | tail -1; }
plain=$(cpu "$B" run "$CASE" --set part.projectile.elements="$EL" --set part.projectile.damping.nodal_linear=1.0 -o "$OUT/plain" --quiet)
echo "elements $EL: plain run ${plain} s user"
for n in 1 2 4; do
  args=()
  for ((i = 0; i < n; ++i)); do args+=(--param "${KEYS[$i]}"); done
  s=$(cpu "$B" sensitivity "$CASE" --set part.projectile.elements="$EL" --set part.projectile.damping.nodal_linear=1.0 \
        "${args[@]}" -o "$OUT/sens$n")
  python3 -c "p=$plain; s=$s; n=$n; print(f'n={n}: sensitivity {s:.2f} s = {s/p:.1f} x plain; central differences {(2*n+1)*p:.2f} s = {2*n+1} x plain; target (1 + 0.6 n) = {1+0.6*n:.1f} x')"
done
