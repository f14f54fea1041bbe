#!/usr/bin/env bash
# Depth-scaling benchmark (issue 14): builds bench_depth_scaling in build/release and runs it.
# Prints the sampling rate (kept samples/s) for a 100-, 1,000- and 20,000-vertex circle part
# in the parallel-jaw gripper side by side, and each rate over the 100-vertex one (target:
# the 20,000-vertex part within 3x). Measures, never asserts.
# Usage: scripts/bench-depth-scaling.sh [samples=20000] [threads=2]
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset release >/dev/null
cmake --build build/release -j"$jobs" --target bench_depth_scaling
exec build/release/bin/bench_depth_scaling "$@"
