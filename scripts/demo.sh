#!/usr/bin/env bash
# The README's demo command: set-up, release build of the CLI, then
# `georeg demo`: a `campus` flight simulated through the embedded synthetic
# city, its model built from the simulator's CityGML + DEM, the whole pipeline
# (odometry, grid search, pose graph, georeferenced map) and Table I of [P].
# Arguments go to `georeg demo` (e.g. --out DIR, --scenario ci for the 40 s flight).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)" --target georeg
exec ./build/release/apps/georeg/georeg demo "$@"
