#!/usr/bin/env bash
# Per-preset figures of the simulator (issue 4's closing table, docs/simulator.md):
# simulates every preset through its synthetic city, and campus and canyon also
# through the real NRW tile, and prints one Markdown table: flight length, path
# length, raw GNSS RMSE against truth, max offset, outlier share, simulation time.
#
#   bench/sim/preset_table.sh [GEOREG] [OUT_DIR] [SEED]
#     GEOREG   the georeg binary            (default build/release/apps/georeg/georeg)
#     OUT_DIR  where the datasets go         (default /tmp/georeg_presets)
#     SEED     master seed of every run      (default 1)
#   PRESETS="campus ci"  only these synthetic presets (default: all of them, incl. the 1 h 'long'; "" = none)
#   NRW=0                skip the two runs on the NRW tile
#   KEEP=1               keep the datasets (default: only OUT_DIR/<run>.json, .log and .time stay; they are GBs)
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
georeg="${1:-$here/build/release/apps/georeg/georeg}"
out="${2:-/tmp/georeg_presets}"
seed="${3:-1}"
presets="${PRESETS-campus canyon outliers vegetation no-magnetometer ci long}"
tile="${GEOREG_NRW_TILE:-$here/../shared/data/citygml/LoD2_32_356_5655_1_NW.gml}"
mkdir -p "$out"

rows=()
run() {  # run NAME ARGS...
  local name="$1"; shift
  local dir="$out/$name"
  rm -rf "$dir"
  # CPU time (user + sys, all threads), wall time and peak RSS of the run: OUT_DIR/<run>.time
  if /usr/bin/time -o "$out/$name.time" -f "wall %e s, user %U s, sys %S s, peak RSS %M KB" \
      "$georeg" --quiet simulate "$@" --seed "$seed" --out "$dir" --markdown-row >"$out/$name.log" 2>&1; then
    rows+=("$(tail -n 1 "$out/$name.log") $(awk '{gsub(",", ""); printf "%.1f", $5 + $8}' "$out/$name.time") |")
    cp "$dir/simulation_summary.json" "$out/$name.json"
  else
    rows+=("| $name | $seed | FAILED: $(grep -m1 error "$out/$name.log" | tr '|' '/') |")
  fi
  [ "${KEEP:-0}" = 1 ] || rm -rf "$dir"
}

for p in $presets; do run "$p" --scenario "$p"; done
if [ "${NRW:-1}" != 0 ]; then
  for p in campus canyon; do run "$p-nrw" --scenario "$p" --city "$tile"; done
fi

"$georeg" simulate --markdown-header | sed '1s/$/ CPU user+sys [s] |/; 2s/$/---|/'
printf '%s\n' "${rows[@]}"
