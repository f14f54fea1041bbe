#!/usr/bin/env bash
# Sampling benchmark: builds bench_sampling in build/release (Release) and runs it. Prints
# kept samples per second at N = 200,000 for obj1..obj7 in the parallel-jaw gripper with 1
# and 2 threads, the speed-up and 2-thread efficiency, and obj1's ratios to the targets
# (<= 2 s on 2 threads, efficiency >= 90%) and to the paper's 74 s. Measures, never asserts.
# Usage: scripts/bench-sampling.sh [samples=200000] [repeats=1] [radius_bound=support]
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset release >/dev/null
cmake --build build/release -j"$jobs" --target bench_sampling
exec build/release/bin/bench_sampling "$@"
