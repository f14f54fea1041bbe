#!/usr/bin/env bash
# Per-direction benchmark: what one more push direction costs on a complex already built,
# stage by stage on one thread (values, escape carving, union-find, cages), best of a few runs;
# the certified walls (with the finite candidates) and the centroid tests are shared by the
# directions as a run shares them. Builds bench_directions and ebcs-synthesize in
# build/release (Release), makes the complex with one push run (obj1 in the parallel jaw by
# default), and prints. Measures, never asserts; compare builds by running their
# bench_directions on the same complex file.
# Usage: scripts/bench-directions.sh [samples=200000] [directions=5] [repeats=3] [part=obj1]
set -euo pipefail
cd "$(dirname "$0")/.."
samples=${1:-200000}
directions=${2:-5}
repeats=${3:-3}
part=${4:-obj1}
jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset release >/dev/null
cmake --build build/release -j"$jobs" --target bench_directions ebcs-synthesize >/dev/null
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
build/release/bin/ebcs-synthesize --quiet --part "data/parts/$part.wkt" \
  --gripper data/grippers/parallel_jaw_fig5.wkt --samples "$samples" --mode push \
  --directions 1 --out "$out" --force >/dev/null
build/release/bin/bench_directions "$out/complex.h5" "$directions" "$repeats"
