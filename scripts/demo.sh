#!/usr/bin/env bash
# The README's demo command: set-up, release build, then the most complete
# real stages georeg has so far (the end-to-end `georeg demo` replaces this
# once the pipeline issue lands): simulate the small `ci` flight through the
# embedded synthetic city, build the georeferenced model from the files the
# simulator wrote, and describe it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)" --target georeg
georeg=./build/release/apps/georeg/georeg
out=${1:-build/demo}
rm -rf "$out" && mkdir -p "$out"
has() { "$georeg" "$1" --help >/dev/null 2>&1; }
if ! has simulate; then
  echo "demo: this build has no 'simulate' stage yet; the most complete real stage is:"
  "$georeg" info
  exit 0
fi
echo "demo: stages available so far: simulate -> model build -> model info"
echo "demo: (odometry, grid search, pose graph and the evaluation are not wired into a CLI yet)"
"$georeg" simulate --scenario ci --out "$out/flight"
if ! has model; then
  echo "demo: dataset written to $out/flight (no 'model' stage in this build yet)"
  exit 0
fi
args=()
for f in "$out"/flight/truth/model/*; do
  case "$f" in
    *.gml) args+=(--citygml "$f") ;;
    *.tif) args+=(--dem "$f") ;;
  esac
done
"$georeg" model build "${args[@]}" --out "$out/model"
"$georeg" model info "$out/model"
echo "demo: dataset in $out/flight, model in $out/model (height_map.tif opens in QGIS)"
