#!/usr/bin/env bash
# Pipeline benchmark: builds the bench target in build/release (Release) and runs
# bench_pipeline. Prints, measured side by side in one run: (a) the triangulation stage vs bare
# CGAL regular triangulation of the same lifted points (obj1, parallel jaw; target <= 2x) and
# peak RSS (target <= 1 GB); (b) one direction end to end for obj1..obj7 with per-stage times
# (paper ~170 s single-threaded; target <= 5 s on 2 cores); (c) union-find vs PHAT twist on the
# same filtration (target >= 10x); (d) push with M = 5 vs one direction, best of 3 each (target <= 1.4x);
# (e) ebcs-synthesize as a cold process (one direction, every file written) vs the bare
# triangulation of the same samples (target <= 2.5x). Measures, never asserts.
# Usage: scripts/bench-pipeline.sh [samples=200000] [parts=obj1,...,obj7] [sections=abcde]
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset release >/dev/null
cmake --build build/release -j"$jobs" --target bench ebcs-synthesize
exec build/release/bin/bench_pipeline "$@"
