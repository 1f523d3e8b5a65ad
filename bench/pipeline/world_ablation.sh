#!/usr/bin/env bash
# Where the refined-GNSS error comes from: the campus flight simulated with one
# world-vs-model deviation switched off at a time (sim::WorldConfig), refined
# with the TRUE scan poses as odometry (so odometry plays no part), accepted
# refined poses compared with truth/trajectory.tum. One row per variant in
# WORK/world_ablation.md (docs/results.md, "Where the refined error comes from").
#
#   bench/pipeline/world_ablation.sh [WORK=/tmp/georeg_world_ablation] [SCENARIO=campus]
# GEOREG=path/to/georeg overrides the binary (default build/release/apps/georeg/georeg);
# REFINE_EVAL=path/to/georeg_refine_eval likewise (default build/release/bench/georef/...).
set -euo pipefail
cd "$(dirname "$0")/../.."
georeg=${GEOREG:-build/release/apps/georeg/georeg}
refine_eval=${REFINE_EVAL:-build/release/bench/georef/georeg_refine_eval}
work=${1:-/tmp/georeg_world_ablation}
scenario=${2:-campus}
mkdir -p "$work"
variants=(
  "all deviations (default world)|"
  "facade offsets off|--set world.wall_offset_min_m=0 --set world.wall_offset_max_m=0"
  "roof overhangs off|--set world.overhang_min_m=0 --set world.overhang_max_m=0"
  "balconies, parapets, dormers off|--set world.balcony_probability=0 --set world.parapet_probability=0 --set world.dormer_probability=0"
  "windows and interiors off|--set world.window_probability=0 --set world.interiors=false"
)
{
  echo "| world (scenario $scenario, seed 1) | local maps | accepted (%) | accepted RMSE 3D / 2D [m] | worst [m] | false accepts | rejected within 0.5 m | median search [ms] |"
  echo "|---|---|---|---|---|---|---|---|"
} > "$work/world_ablation.md"
i=0
for v in "${variants[@]}"; do
  name=${v%%|*} args=${v#*|}
  d="$work/v$i" out="$work/v$i.out"
  i=$((i + 1))
  rm -rf "$d" "$d.model" "$out"
  # shellcheck disable=SC2086
  "$georeg" -q simulate --scenario "$scenario" --out "$d" $args > "$d.simulate.log"
  "$georeg" -q model build --citygml "$d/truth/model/city.gml" --dem "$d/truth/model/dem.tif" --out "$d.model" > "$d.model.log"
  # True scan poses as odometry: truth/scans.tum minus the dataset's map origin.
  mkdir -p "$out"
  origin=$(sed -n 's/^origin: *\[\(.*\)\].*/\1/p' "$d/dataset.yaml" | tr -d ' ')
  awk -v o="$origin" 'BEGIN { split(o, c, ",") }
       /^#/ { print; next }
       { printf "%s %.9f %.9f %.9f %s %s %s %s\n", $1, $2 - c[1], $3 - c[2], $4 - c[3], $5, $6, $7, $8 }' \
      "$d/truth/scans.tum" > "$out/odometry.tum"
  row=$("$refine_eval" --data "$d" --model "$d.model" --out "$out" --name "$name" 2> "$out.log" | tail -1)
  echo "$row" | tee -a "$work/world_ablation.md"
  rm -rf "$d/scans"  # 3.6 GB per campus flight
done
echo "wrote $work/world_ablation.md"
