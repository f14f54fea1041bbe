#!/usr/bin/env bash
# ebcs-verify benchmark: for obj1..obj7 in the parallel jaw, Barrett and Zymark grippers
# (gravity, direction 90), synthesize with SAMPLES samples (default 200000) and verify the best
# cage of each pair; prints per pair the time to verify it and u-, u+ and u+/u-. Targets: under
# 10 s per cage for the lattice planner; u+/u- at most 1.1 once the lower bound is tightened
# (issue 7). Measures, never asserts (a broken bound, exit 4, is printed as BROKEN).
# Usage: scripts/bench-verify.sh [samples=200000] [planner=lattice] [time_limit=10] [out=results/bench-verify]
set -euo pipefail
cd "$(dirname "$0")/.."
samples="${1:-200000}"
planner="${2:-lattice}"
limit="${3:-10}"
out="${4:-results/bench-verify}"
jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset release >/dev/null
cmake --build build/release -j"$jobs" --target ebcs-synthesize ebcs-verify
B=build/release/bin
mkdir -p "$out"
printf '%-6s %-18s %12s %12s %8s %9s %9s\n' part gripper "u-" "u+" "u+/u-" verify_s synth_s
for g in parallel_jaw_fig5 barrett_fig5 zymark_fig5; do
  for k in 1 2 3 4 5 6 7; do
    dir="$out/obj$k-$g-s$samples"
    t0=$(date +%s.%N)
    $B/ebcs-synthesize --part data/parts/obj$k.wkt --gripper data/grippers/$g.wkt --samples "$samples" \
      --out "$dir" --quiet >/dev/null
    t1=$(date +%s.%N)
    rc=0
    $B/ebcs-verify "$dir" --cages 1 --planner "$planner" --time-limit "$limit" --quiet >/dev/null || rc=$?
    python3 - "$dir/verify.json" "$k" "$g" "$rc" "$(echo "$t1 - $t0" | bc)" <<'PY'
import json, sys
path, k, g, rc, synth = sys.argv[1:]
j = json.load(open(path))
cages = [c for d in j["directions"][:1] for c in d["cages"][:1]]
if not cages:
    print(f"obj{k:<3} {g:<18} {'no cage':>12}")
    sys.exit()
c = cages[0]
lo, up = c["escape_energy"], c["escape_energy_upper"]
ratio = "-" if up == "none" or lo in ("inf", 0) else f"{up / lo:.4f}"
fmt = lambda v: v if isinstance(v, str) else f"{v:.5g}"
print(f"obj{k:<3} {g:<18} {fmt(lo):>12} {fmt(up):>12} {ratio:>8} {c['seconds']:9.2f} {float(synth):9.2f}"
      + ("  BROKEN" if rc == "4" else ""))
PY
  done
done
