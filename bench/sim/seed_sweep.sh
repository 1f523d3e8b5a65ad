#!/usr/bin/env bash
# Every preset's true trajectory through its true world for several seeds
# (city, world, route, checks, model files, IMU/attitude/GNSS; --no-scans: no
# LiDAR): one line per run, OK or the simulator's error (which names the
# limit, time and place). The fast unit test CanyonRoute.* checks the canyon
# routes against the buildings only; this is the check against the full world.
#
#   bench/sim/seed_sweep.sh [GEOREG] [FIRST_SEED] [LAST_SEED]
#   PRESETS="canyon"  only these presets (default: all except the 1 h 'long')
#   OUT=/tmp/...      scratch folder (default /tmp/georeg_seed_sweep, deleted per run)
set -uo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
georeg="${1:-$here/build/release/apps/georeg/georeg}"
first="${2:-1}"
last="${3:-5}"
presets="${PRESETS:-campus canyon outliers vegetation no-magnetometer ci}"
out="${OUT:-/tmp/georeg_seed_sweep}"
mkdir -p "$out"
fail=0
for p in $presets; do
  for seed in $(seq "$first" "$last"); do
    dir="$out/$p-$seed"
    rm -rf "$dir"
    if msg=$("$georeg" --quiet simulate --scenario "$p" --seed "$seed" --no-scans --out "$dir" 2>&1); then
      echo "$p seed $seed: OK $(grep -o 'flight .*above ground' <<<"$msg" | head -1)"
    else
      fail=1
      echo "$p seed $seed: FAILED $(grep -m1 'error' <<<"$msg")"
    fi
    rm -rf "$dir"
  done
done
exit $fail
