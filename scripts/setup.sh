#!/usr/bin/env bash
# Installs the Debian 12 packages georeg needs, only those that are missing.
# As root it runs apt-get itself; otherwise it prints the exact command and stops.
set -euo pipefail

PACKAGES=(
  cmake ninja-build g++ pkg-config
  libeigen3-dev libceres-dev libtbb-dev
  libcitygml-dev libxerces-c-dev libgl-dev libglu1-mesa-dev
  nlohmann-json3-dev libgdal-dev libproj-dev proj-data
  libcgal-dev libembree-dev libpng-dev
  libcli11-dev libyaml-cpp-dev libspdlog-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  librosbag-storage-dev libsensor-msgs-dev libgeometry-msgs-dev
  chromium  # the report test opens georeg report's HTML in headless Chromium (issue 8)
)
# Extra packages for optional stages can be appended with GEOREG_EXTRA_PACKAGES="a b".
if [[ -n "${GEOREG_EXTRA_PACKAGES:-}" ]]; then
  read -r -a extra <<<"${GEOREG_EXTRA_PACKAGES}"
  PACKAGES+=("${extra[@]}")
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#PACKAGES[@]} Debian packages present"
  exit 0
fi

cmd="apt-get install -y --no-install-recommends ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  echo "setup: missing Debian packages: ${missing[*]}"
  echo "setup: run as root:  apt-get update && $cmd"
  exit 1
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
$cmd
