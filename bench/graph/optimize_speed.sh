#!/usr/bin/env bash
# Speed of `georeg optimize` ([P] III-E; issue 7: the 166 s campus flight in <= 0.5 s):
# solves the two modes one after the other (2 threads each) N times on a finished
# `georeg run` folder and prints each run's per-mode wall seconds and LM iterations,
# then the medians. The run folder is only read: each run works on a copy of its
# odometry and refined files.
#
#   bench/graph/optimize_speed.sh RUN_DIR DATA_DIR MODEL_DIR [N=5] [--set key=value ...]
#   e.g. bench/graph/optimize_speed.sh /tmp/georeg_table_one/campus/result \
#            /tmp/georeg_table_one/campus/flight /tmp/georeg_table_one/campus/model 5
# GEOREG=path/to/georeg overrides the binary (default build/release/apps/georeg/georeg).
set -euo pipefail
cd "$(dirname "$0")/../.."
georeg=${GEOREG:-build/release/apps/georeg/georeg}
[ $# -ge 3 ] || { sed -n '2,11p' "$0" >&2; exit 2; }
run=$1 data=$2 model=$3
shift 3
n=5
if [ $# -gt 0 ] && [[ $1 =~ ^[0-9]+$ ]]; then n=$1; shift; fi
files=(odometry.tum odometry_scans.csv keyframes.csv local_maps.csv refined_gnss.csv odometry_summary.json)
for f in "${files[@]}"; do
  [ -f "$run/$f" ] || { echo "optimize_speed: $run/$f: expected the outputs of \`georeg run\`" >&2; exit 1; }
done
tmp=$(mktemp -d /tmp/georeg_optimize_speed.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
raw=() refined=()
for i in $(seq "$n"); do
  out="$tmp/$i"
  mkdir -p "$out"
  for f in "${files[@]}"; do cp "$run/$f" "$out/"; done
  "$georeg" -q optimize --data "$data" --model "$model" --out "$out" --set optimize.parallel_modes=false "$@" > /dev/null
  # "seconds" and "iterations" of each mode's block in optimize_summary.json
  line=$(python3 - "$out/optimize_summary.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print(" ".join("%s %.3f %d" % (m, j[m]["seconds"], j[m]["solver"]["iterations"]) for m in ("raw_gnss", "refined") if m in j))
PY
)
  echo "run $i: $line" | sed -E 's/(raw_gnss|refined) ([0-9.]+) ([0-9]+)/\1 \2 s (\3 iterations)/g'
  read -r _ r_s _ _ f_s _ <<< "$line"
  raw+=("$r_s") refined+=("${f_s:-nan}")
  rm -rf "$out"
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
echo "median of $n: raw-GNSS mode $(median "${raw[@]}") s, refined mode $(median "${refined[@]}") s"
