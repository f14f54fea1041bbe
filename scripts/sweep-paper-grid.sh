#!/usr/bin/env bash
# A small sweep: obj1..obj7 x the paper's parallel-jaw, Barrett and Zymark grippers (and the
# four-finger disc gripper), in one mode, at a given sample count. One ebcs-synthesize run per
# cell, results under results/sweep-<mode>-<samples>/<part>-<gripper>/; prints one line per
# cell with the best direction and escape energy.
# Usage: scripts/sweep-paper-grid.sh [gravity|push] [samples=20000]
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-gravity}"
samples="${2:-20000}"
bin=build/release/bin/ebcs-synthesize
[ -x "$bin" ] || bash scripts/setup.sh release
data=data
out="results/sweep-$mode-$samples"
mkdir -p "$out"
for g in parallel_jaw_fig5 barrett_fig5 zymark_fig5 four_finger_disc_fig5_row2; do
  for p in obj1 obj2 obj3 obj4 obj5 obj6 obj7; do
    dir="$out/$p-$g"
    "$bin" --part "$data/parts/$p.wkt" --gripper "$data/grippers/$g.wkt" --mode "$mode" \
      --samples "$samples" --seed 1 --quiet --out "$dir" 2>/dev/null
    python3 - "$dir/summary.json" "$p" "$g" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
b = s.get("best")
n = sum(len(d["cages"]) for d in s["directions"])
reach = sum(1 for d in s["directions"] for c in d["cages"] if c["reachable"])
print(f"{sys.argv[2]:5s} {sys.argv[3]:28s} cages {n:4d} reachable {reach:4d} best " +
      (f"{b['escape_energy']} at {b['angle_deg']} deg" if b else "none"))
PY
  done
done
