#!/usr/bin/env bash
# ROS1 bag input (issue 9): a simulated flight written as a bag by
# `georeg simulate --bag`, then
#   1. the bag reading rate: `georeg import-bag` RUNS times, median MB/s;
#   2. `georeg run --bag` against `georeg run --data` on the same flight, both
#      evaluated by `georeg eval` (Table I side by side, per-pose differences).
# Usage: bench/bag/bag_round_trip.sh WORK_DIR [SCENARIO=ci] [RUNS=5]
set -euo pipefail
work=${1:?usage: $0 WORK_DIR [SCENARIO] [RUNS]}
s=${2:-ci}
runs=${3:-5}
root=$(cd "$(dirname "$0")/../.." && pwd)
georeg=${GEOREG:-$root/build/release/apps/georeg/georeg}
mkdir -p "$work"
data=$work/$s bag=$work/$s.bag model=$work/$s.model
if [ ! -f "$bag" ]; then
  rm -rf "$data"
  "$georeg" -q simulate --scenario "$s" --out "$data" --bag "$bag" > "$work/$s.simulate.log"
fi
if [ ! -f "$model/model.georeg" ]; then
  "$georeg" -q model build --citygml "$data"/truth/model/*.gml --dem "$data"/truth/model/*.tif --out "$model" \
    > "$work/$s.model.log"
fi
"$georeg" bag-info "$bag"

rates=()
for i in $(seq "$runs"); do
  rm -rf "$work/$s.imported"
  "$georeg" -q import-bag "$bag" --info "$data/dataset.yaml" --out "$work/$s.imported" > "$work/$s.import.log"
  rates+=("$(sed -n 's/.*(\([0-9.]*\) MB\/s).*/\1/p' "$work/$s.import.log")")
done
echo "== import-bag $(grep MB/s "$work/$s.import.log" | sed 's/^ *//'); MB/s of $runs runs: ${rates[*]}"
printf '%s\n' "${rates[@]}" | sort -g | awk '{a[NR]=$1} END {print "== median reading rate " a[int((NR+1)/2)] " MB/s"}'

"$georeg" -q run --data "$data" --model "$model" --out "$work/$s.run_dir" > "$work/$s.run_dir.log"
"$georeg" -q run --bag "$bag" --info "$data/dataset.yaml" --model "$model" --out "$work/$s.run_bag" \
  > "$work/$s.run_bag.log"
for r in dir bag; do
  "$georeg" eval --result "$work/$s.run_$r" --truth "$data" --name "$s-$r" --markdown "$work/$s.$r.md" > /dev/null
  head -3 "$work/$s.$r.md" | tail -1
done
# Largest per-pose difference between the two runs' trajectories.
for f in odometry.tum trajectory.tum trajectory_raw_gnss.tum; do
  paste <(grep -v '^#' "$work/$s.run_dir/$f") <(grep -v '^#' "$work/$s.run_bag/$f") | awk -v f="$f" '
    { d = sqrt(($2-$10)^2 + ($3-$11)^2 + ($4-$12)^2); if (d > m) m = d; n++ }
    END { printf "== %s: %d poses, largest position difference %.6f mm\n", f, n, 1000 * m }'
done
