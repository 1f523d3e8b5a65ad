#!/usr/bin/env bash
# The README's demo command: set-up, release build, then `georeg demo`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)" --target georeg
./build/release/apps/georeg/georeg info
