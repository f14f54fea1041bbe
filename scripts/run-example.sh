#!/usr/bin/env bash
# The main job on the bundled default example: set up, build, and synthesize cages for
# obj1 in the paper's parallel-jaw gripper (configs/default-example.toml).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh release
out="results/default-example"
mkdir -p "$out"
if [ -x build/release/bin/ebcs-synthesize ]; then
  build/release/bin/ebcs-synthesize --config configs/default-example.toml --out "$out" --render
  echo "Results: $out/summary.json, $out/cages.csv, the stage files and the pictures in $out/;"
  echo "open $out/report.html in a browser"
else
  build/release/bin/ebcs-sample --config configs/default-example.toml -o "$out/samples.h5"
  echo "Results: $out/samples.h5"
fi
