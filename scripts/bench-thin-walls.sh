#!/usr/bin/env bash
# Thin-wall benchmark (issue 31; prints, never asserts): the bar in the cup of plates t thick
# (data/scenes/thin-cup-<t>, truth 3.5 for every t) and the wire ring among four pins
# (data/scenes/wire-ring-<t>, a complete cage: truth inf), with ebcs-synthesize's default and
# with uniform sampling (--refine 0) of the same count, side by side: the best escape energy
# as a ratio of the truth ("none": no cage) and the wall time of each run. Issue 31's targets:
# at 400,000 samples 0.9 of the truth for every t >= 0.02, a cage at t = 0.01 by 1,000,000,
# each within 2x the uniform run's time.
# Usage: scripts/bench-thin-walls.sh [--samples "400000 1000000"] [--scenes "thin-cup-0.1 ..."]
#        [--threads 2]
# Environment: EBCS_BIN (default build/release/bin).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${EBCS_BIN:-build/release/bin}
samples="400000 1000000"
scenes="thin-cup-0.1 thin-cup-0.05 thin-cup-0.02 thin-cup-0.01 wire-ring-0.05 wire-ring-0.02"
threads=2
while [ $# -gt 0 ]; do
  case "$1" in
    --samples) samples=$2; shift 2 ;;
    --scenes) scenes=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    *) echo "bench-thin-walls: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -x "$bin/ebcs-synthesize" ] || { echo "bench-thin-walls: build first ($bin/ebcs-synthesize)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() {  # scene samples [options] -> "best seconds"
  local out="$work/run" t0 t1
  rm -rf "$out"
  t0=$(date +%s.%N)
  "$bin/ebcs-synthesize" --part "data/scenes/$1/part.wkt" --gripper "data/scenes/$1/gripper.wkt" \
    --samples "$2" --min-energy 0 --threads "$threads" --out "$out" --quiet "${@:3}" >/dev/null
  t1=$(date +%s.%N)
  echo "$(/usr/bin/python3 -c 'import json,sys; b=json.load(open(sys.argv[1]))["best"]; print(b["escape_energy"] if b else "none")' "$out/summary.json") $(awk -v a="$t0" -v b="$t1" 'BEGIN{print b - a}')"
}
ratio() {  # energy truth -> ratio text
  awk -v e="$1" -v t="$2" 'BEGIN{ if (e == "none") print "none"; else if (t == "inf") print (e == "inf" ? "1 (inf)" : e " (finite)"); else printf "%.3f", e / t }'
}
printf '%-16s %8s | %-14s %8s | %-14s %8s | %6s\n' scene samples "default ratio" "s" "uniform ratio" "s" "t d/u"
for scene in $scenes; do
  truth=$(sed -n 's/^expected_escape_energy = "\(.*\)".*/\1/p' "data/scenes/$scene/scene.toml")
  for n in $samples; do
    read -r ed td < <(run "$scene" "$n")
    read -r eu tu < <(run "$scene" "$n" --refine 0)
    printf '%-16s %8s | %-14s %8.2f | %-14s %8.2f | %6.2f\n' "$scene" "$n" "$(ratio "$ed" "$truth")" \
      "$td" "$(ratio "$eu" "$truth")" "$tu" "$(awk -v a="$td" -v b="$tu" 'BEGIN{print a / b}')"
  done
done
