#!/usr/bin/env bash
# Tightness benchmark (issue 10; prints, never asserts): for every row of
# data/reference-energies.csv, ebcs-synthesize's best escape energy as a ratio of the reference
# value, uniform (--refine 0) and refined (--refine R; default: ebcs-synthesize's own default,
# which depends on the sample count, or one round where that default samples uniformly, from
# 150,000 samples; the rounds are printed), at each sample count, with the wall
# time of each run side by side; and refined without escape carving (--carve-cages 0), to show
# what carving adds and costs. With --verify (the default), ebcs-verify then proves an upper
# bound u+ on the refined run's best cage (lattice planner, 10 s): its true energy lies in
# [u-, u+], so u-/u+ is how tight that cage's bound is whatever the reference's error (the
# references are grid estimates, good to a few percent, and on some rows above u+). Usage:
#   scripts/bench-tightness.sh [--samples "50000 200000 400000"] [--refine default|R] [--rows REGEX] [--seed 1] [--verify 1|0]
# Environment: EBCS_BIN (default build/release/bin).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${EBCS_BIN:-build/release/bin}
samples="50000 200000 400000"
refine=default
rows="."
seed=1
verify=1
while [ $# -gt 0 ]; do
  case "$1" in
    --samples) samples=$2; shift 2 ;;
    --refine) refine=$2; shift 2 ;;
    --rows) rows=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --verify) verify=$2; shift 2 ;;
    *) echo "bench-tightness: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -x "$bin/ebcs-synthesize" ] || { echo "bench-tightness: build first ($bin/ebcs-synthesize)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
best() {  # summary.json -> best escape energy (0 when none)
  /usr/bin/python3 -c 'import json,sys; b=json.load(open(sys.argv[1]))["best"]; print(b["escape_energy"] if b else 0)' "$1"
}
upper() {  # run folder -> the certified upper bound u+ of its best cage ("-" when none)
  [ "$verify" = 1 ] || { echo -; return; }
  "$bin/ebcs-verify" "$1" --cages 1 --time-limit 10 --quiet >/dev/null 2>&1 || { echo -; return; }
  /usr/bin/python3 -c 'import json,sys
c=[c for d in json.load(open(sys.argv[1]))["directions"] for c in d["cages"] if c["cage_rank"] == 1]
print(c[0]["escape_energy_upper"] if c else "-")' "$1/verify.json"
}
rounds_of() {  # summary.json -> the refinement rounds the run used
  /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["parameters"]["refine"])' "$1"
}
run() {  # part gripper direction samples refine [more options] -> "energy seconds rounds"
  local out="$work/run"
  rm -rf "$out"
  local t0 t1
  t0=$(date +%s.%N)
  local rounds=(--refine "$5")
  [ "$5" = default ] && rounds=()
  "$bin/ebcs-synthesize" --part "$1" --gripper "$2" --direction "$3" --samples "$4" \
    "${rounds[@]}" --seed "$seed" --min-energy 0 --out "$out" --quiet "${@:6}" >/dev/null
  t1=$(date +%s.%N)
  echo "$(best "$out/summary.json") $(awk -v a="$t0" -v b="$t1" 'BEGIN{print b - a}') $(rounds_of "$out/summary.json")"
}
printf '%-44s %8s %9s | %-22s | %-25s | %6s | %-22s | %-15s\n' pair samples reference "uniform ratio (s)" \
  "refined ratio (s) rounds" "t r/u" "refined, no carving" "refined: u+ u-/u+"
grep -v '^#' data/reference-energies.csv | tail -n +2 | grep -E -- "$rows" |
while IFS=, read -r part gripper dir ref source; do
  name="$(basename "$(dirname "$part")")/$(basename "$part" .wkt) in $(basename "$gripper" .wkt)"
  [ "$source" = analytic ] || name="$(basename "$part" .wkt) in $(basename "$gripper" .wkt)"
  for n in $samples; do
    # The default's rounds; where the default samples uniformly (from 150,000 samples) that
    # run is the uniform one, and the refined column takes one round.
    eu=
    read -r er tr rr < <(run "$part" "$gripper" "$dir" "$n" "$refine")
    if [ "$refine" = default ] && [ "$rr" = 0 ]; then
      eu=$er tu=$tr
      read -r er tr rr < <(run "$part" "$gripper" "$dir" "$n" 1)
    fi
    rm -rf "$work/refined" && mv "$work/run" "$work/refined"
    [ -n "$eu" ] || read -r eu tu ru < <(run "$part" "$gripper" "$dir" "$n" 0)
    up=$(upper "$work/refined")
    read -r en tn rn < <(run "$part" "$gripper" "$dir" "$n" "$rr" --carve-cages 0)
    awk -v name="$name" -v n="$n" -v ref="$ref" -v eu="$eu" -v tu="$tu" -v er="$er" -v tr="$tr" \
      -v rr="$rr" -v en="$en" -v tn="$tn" -v up="$up" \
      'BEGIN{printf "%-44s %8s %9s | %8.3f %5.3f (%5.1f) | %8.3f %5.3f (%5.1f) %2s | %6.2f | %8.3f %5.3f (%5.1f) | ",
             name, n, ref, eu, eu / ref, tu, er, er / ref, tr, rr, tr / tu, en, en / ref, tn;
             if (up == "-" || up + 0 <= 0) printf "%15s\n", "-"; else printf "%8.3f %6.3f\n", up, er / up}'
  done
done
