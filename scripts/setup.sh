#!/usr/bin/env bash
# Installs what a fresh Debian 12 machine lacks (apt, as root; idempotent) and builds ebcs in
# Release into build/release. Safe to run any number of times.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake pkg-config libcgal-dev libgmp-dev libmpfr-dev libboost-dev
          libtbb-dev libccd-dev libeigen3-dev libphat-dev libhdf5-dev libcli11-dev libtomlplusplus-dev libssl-dev
          libgtest-dev libbenchmark-dev libompl-dev nlohmann-json3-dev python3
          snakemake python3-yaml python3-jsonschema python3-h5py
          pybind11-dev python3-dev python3-numpy python3-matplotlib python3-pytest
          python3-shapely python3-pandas python3-tqdm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi

jobs=$(nproc 2>/dev/null || echo 2)
preset="${1:-release}"
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j"$jobs"
