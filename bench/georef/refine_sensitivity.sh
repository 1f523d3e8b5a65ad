#!/usr/bin/env bash
# Sensitivity of the refined GNSS to the grid search and the plausibility
# weight (issue 6): one `georeg refine` per value of R, s and w (the others at
# their defaults), on flights whose odometry.tum is given, evaluated against
# the simulated truth by georeg_refine_eval. gamma / tau need no new search:
# `georeg_refine_eval --data D --refined OUT/refined_gnss.csv --sweep`.
#
#   bench/georef/refine_sensitivity.sh WORK NAME:DATASET:MODEL:ODOMETRY_TUM [...]
# REFINE_EVAL=path/to/georeg_refine_eval (default build/release/bench/georef/georeg_refine_eval).
# Rows go to WORK/sensitivity.md (docs/georef_sensitivity.md).
set -euo pipefail
cd "$(dirname "$0")/../.."
refine_eval=${REFINE_EVAL:-build/release/bench/georef/georeg_refine_eval}
work=$1
shift
mkdir -p "$work"
variants=(
  "defaults (R 8, s 2, w 0.5)|"
  "R = 4 m|refine.grid.radius_m=4"
  "R = 16 m|refine.grid.radius_m=16"
  "s = 1 m|refine.grid.step_m=1"
  "s = 4 m ([P]'s timing)|refine.grid.step_m=4"
  "w = 0.25|refine.plausibility.w=0.25"
  "w = 0.75|refine.plausibility.w=0.75"
)
echo "| flight | setting | local maps | accepted (%) | accepted RMSE 3D / 2D [m] | worst [m] | false accepts | rejected within 0.5 m | median search [ms] |" > "$work/sensitivity.md"
echo "|---|---|---|---|---|---|---|---|---|" >> "$work/sensitivity.md"
for flight in "$@"; do
  IFS=: read -r name data model odom <<< "$flight"
  i=0
  for v in "${variants[@]}"; do
    label=${v%%|*} set=${v#*|}
    out="$work/$name.$i"
    i=$((i + 1))
    rm -rf "$out" && mkdir -p "$out" && cp "$odom" "$out/odometry.tum"
    args=(--data "$data" --model "$model" --out "$out" --name "$name")
    [ -n "$set" ] && args+=(--set "$set")
    row=$("$refine_eval" "${args[@]}" 2> "$out.log" | tail -1)
    echo "| $name | $label |${row#| $name |}" | tee -a "$work/sensitivity.md"
  done
done
echo "wrote $work/sensitivity.md"
