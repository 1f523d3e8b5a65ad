#!/usr/bin/env bash
# Table I of [P] for simulated scenarios, end to end: simulate (once, reused),
# build the model from the simulator's truth/model files, `georeg run`, then
# `georeg eval`. Rows are collected in WORK/table_one.md (docs/results.md).
#
#   bench/pipeline/table_one.sh [WORK=/tmp/georeg_table_one] [SCENARIO ...]
#   (default scenarios: ci campus canyon outliers no-magnetometer vegetation;
#   a SCENARIO may be a scenario YAML file, e.g. bench/pipeline/nrw-campus.yaml:
#   its row is named after the file)
# GEOREG=path/to/georeg overrides the binary (default build/release/apps/georeg/georeg).
# SIM_ARGS="--set key=value ..." is passed to `georeg simulate` (e.g. the floor experiment of docs/results.md:
# SIM_ARGS="--set world.wall_offset_min_m=0 --set world.wall_offset_max_m=0", every facade on its LoD2 plane).
set -euo pipefail
cd "$(dirname "$0")/../.."
georeg=${GEOREG:-build/release/apps/georeg/georeg}
work=${1:-/tmp/georeg_table_one}
shift || true
scenarios=("$@")
[ ${#scenarios[@]} -gt 0 ] || scenarios=(ci campus canyon outliers no-magnetometer vegetation)
mkdir -p "$work"
rows=()
for scenario in "${scenarios[@]}"; do
  s=$(basename "$scenario" .yaml)
  data="$work/$s/flight" model="$work/$s/model" result="$work/$s/result"
  if [ ! -f "$data/simulation_summary.json" ]; then
    # shellcheck disable=SC2086  # SIM_ARGS is a list of words
    "$georeg" -q simulate --scenario "$scenario" --out "$data" ${SIM_ARGS:-} > "$work/$s.simulate.log"
  fi
  if [ ! -f "$model/model.georeg" ]; then
    # CityGML + DEM; the ALS file only when there is no CityGML (the vegetation
    # scenario's model is the ALS roof fallback, [P] III-A).
    args=() als=()
    for f in "$data"/truth/model/*; do
      case "$f" in
        *.gml) args+=(--citygml "$f") ;;
        *.tif) args+=(--dem "$f") ;;
        *.las) als+=(--als "$f") ;;
      esac
    done
    printf '%s\n' "${args[@]}" | grep -q -- --citygml || args+=("${als[@]}")
    "$georeg" -q model build "${args[@]}" --out "$model" > "$work/$s.model.log"
  fi
  /usr/bin/time -v "$georeg" -q run --data "$data" --model "$model" --out "$result" > "$work/$s.run.log" 2> "$work/$s.run.time"
  "$georeg" eval --result "$result" --truth "$data" --name "$s" --markdown "$work/$s.md" > /dev/null
  echo "== $s: $(grep -E 'Elapsed|Maximum resident' "$work/$s.run.time" | tr -s ' ' | tr '\n' ' ')"
  cat "$work/$s.md"
done
