#!/usr/bin/env bash
# Sweep benchmarks, side by side in one run (prints, never asserts):
#   (a) 1,000 small cells (10 parts x 10 jaw openings x 10 direction sets, 2,000 samples)
#       through ebcs-sweep against a plain loop of ebcs-synthesize --refine 0 over the same
#       cells (target <= 1.15x); (b) the same at 20,000 samples (target <= 1.1x)
#       (scripts/bench_sweep_cells.py; EBCS_BENCH_PARTS and EBCS_BENCH_OPENINGS shrink the grid);
#   (c) the paper's Fig. 5 grid at 200k (below; target <= 1.1x);
#   (d) the plan time and peak memory of a 10,000-cell config (targets 30 s, 1 GB).
# EBCS_BENCH_ONLY=a,b,c,d picks the parts (default all).
#
# (c): the paper's Fig. 5 grid (obj1..obj7 x the parallel jaw, Barrett and Zymark
# grippers, push M = 5 over 90 +- 45; and obj1..obj3 in the four-finger disc gripper under
# gravity) through the workflow (ebcs-sweep, local, all cores) against the sum of one
# ebcs-synthesize run per cell (each on all cores), measured side by side in one run; and the
# bytes each cell keeps. Targets: workflow / sum of synthesize at most 1.15x, at most 10 MB
# kept per cell (200k samples). Prints, never asserts.
# The workflow's jobs run on one thread each, as many at once as there are cores (the way a
# throughput sweep is run: jobs, not threads, fill the cores); each ebcs-synthesize run uses
# every core, as a user running the cells one after the other would. The synthesize runs are
# uniform (--refine 0), like the sweep's cells.
# This machine is shared and its speed drifts by 10% within minutes, so the two sides run in
# ABBA order (workflow, synthesize, synthesize, workflow; EBCS_BENCH_ROUNDS=1 for one each) and
# the ratio is of the sums. EBCS_BENCH_KEEP=1 keeps the work folder.
# Usage: scripts/bench-sweep.sh [samples=200000] [parts=obj1,...,obj7] [grippers=parallel_jaw_fig5,barrett_fig5,zymark_fig5]
set -euo pipefail
cd "$(dirname "$0")/.."
samples="${1:-200000}"
parts="${2:-obj1,obj2,obj3,obj4,obj5,obj6,obj7}"
grippers="${3:-parallel_jaw_fig5,barrett_fig5,zymark_fig5}"
jobs=$(nproc 2>/dev/null || echo 2)
[ -x build/release/bin/ebcs-sweep ] || bash scripts/setup.sh release
bin=$PWD/build/release/bin
work=$(mktemp -d "${TMPDIR:-/tmp}/ebcs-bench-sweep-XXXXXX")
[ -n "${EBCS_BENCH_KEEP:-}" ] || trap 'rm -rf "$work"' EXIT

only="${EBCS_BENCH_ONLY:-a,b,c,d}"
want() { [[ ",$only," == *",$1,"* ]]; }
want d && /usr/bin/python3 scripts/bench_sweep_cells.py plan 10000
want a && /usr/bin/python3 scripts/bench_sweep_cells.py cells 2000
want b && /usr/bin/python3 scripts/bench_sweep_cells.py cells 20000
want c || exit 0
echo "(c) the Fig. 5 grid"

/usr/bin/python3 - "$work" "$PWD/data" "$samples" "$parts" "$grippers" <<'PY'
import sys, yaml
work, data, samples, parts, grippers = sys.argv[1:]
parts = parts.split(",")
# One sweep of two grids, as configs/sweeps/paper-fig5.yaml: the push cells and the
# four-finger gravity cells share one Snakemake run (one start, one schedule).
cfg = {"name": "fig5",
       "grids": [{"parts": [f"{data}/parts/{p}.wkt" for p in parts],
                  "grippers": [f"{data}/grippers/{g}.wkt" for g in grippers.split(",")],
                  "direction_sets": [{"name": "push5", "mode": "push", "directions": 5,
                                      "angle_limit": 45, "center": 90}]},
                 {"parts": [f"{data}/parts/{p}.wkt" for p in parts[:3]],
                  "grippers": [f"{data}/grippers/four_finger_disc_fig5_row1.wkt"],
                  "direction_sets": [{"name": "down", "mode": "gravity", "direction": 90}]}],
       "samples": [int(samples)], "seeds": [1], "threads": [1], "options": {"min-energy": 0.5},
       "render": False}  # the same work as the ebcs-synthesize runs, which draw nothing
yaml.safe_dump(cfg, open(f"{work}/fig5.yaml", "w"), sort_keys=False)
PY

now() { date +%s.%N; }
[ -n "${EBCS_BENCH_KEEP:-}" ] && echo "work folder kept: $work"
rounds="${EBCS_BENCH_ROUNDS:-2}"
echo "bench-sweep: $samples samples, parts $parts, grippers $grippers (+ four-finger gravity), $jobs cores, $rounds round(s)"
IFS=, read -ra P <<<"$parts"
IFS=, read -ra G <<<"$grippers"

# The workflow over the grid, into sweep-<round>; prints its wall time.
run_sweep() {
  local round=$1 t0
  t0=$(now)
  "$bin/ebcs-sweep" "$work/fig5.yaml" --out "$work/sweep-$round" --jobs "$jobs" --quiet \
    >"$work/sweep-$round.log" 2>&1 ||
    { echo "ebcs-sweep failed, log:" >&2; tail -30 "$work/sweep-$round.log" >&2; exit 1; }
  echo "$(now) - $t0" | bc
}

# One ebcs-synthesize run per cell, into synth-<round>/; prints its wall time.
run_synth() {
  local round=$1 t0 g p
  t0=$(now)
  for g in "${G[@]}"; do
    for p in "${P[@]}"; do
      "$bin/ebcs-synthesize" --part data/parts/$p.wkt --gripper data/grippers/$g.wkt --samples "$samples" \
        --mode push --directions 5 --angle-limit 45 --center 90 --min-energy 0.5 --refine 0 --quiet \
        --out "$work/synth-$round/$p-$g" >/dev/null 2>&1
    done
  done
  for p in "${P[@]:0:3}"; do
    "$bin/ebcs-synthesize" --part data/parts/$p.wkt --gripper data/grippers/four_finger_disc_fig5_row1.wkt \
      --samples "$samples" --mode gravity --direction 90 --min-energy 0.5 --refine 0 --quiet \
      --out "$work/synth-$round/$p-four" >/dev/null 2>&1
  done
  rm -rf "$work/synth-$round"
  echo "$(now) - $t0" | bc
}

P3=("${P[@]:0:3}")
cells=$(( ${#G[@]} * ${#P[@]} + ${#P3[@]} ))
t_sweep=0
t_synth=0
times=""
for ((r = 1; r <= rounds; r++)); do
  if (( r % 2 == 1 )); then order="sweep synth"; else order="synth sweep"; fi
  for side in $order; do
    t=$(run_$side "$r")
    times="$times $side$r=$t"
    if [ "$side" = sweep ]; then t_sweep=$(echo "$t_sweep + $t" | bc); else t_synth=$(echo "$t_synth + $t" | bc); fi
  done
done
echo "wall times (s):$times"

/usr/bin/python3 - "$work" "$t_sweep" "$t_synth" "$cells" <<'PY'
import csv, sys
work, t_sweep, t_synth, cells = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
rows = list(csv.DictReader(open(f"{work}/sweep-1/aggregate.csv")))
kept = [int(r["bytes_kept"]) for r in rows]
print(f"cells                     {cells} (workflow: {len(rows)})")
print(f"workflow wall time        {t_sweep:8.1f} s   (all rounds)")
print(f"sum of ebcs-synthesize    {t_synth:8.1f} s   (all rounds)")
print(f"ratio workflow/synthesize {t_sweep / t_synth:8.3f}   (target <= 1.1)")
print(f"bytes kept per cell       max {max(kept) / 2**20:.3f} MB, mean {sum(kept) / len(kept) / 2**20:.3f} MB   (target <= 10 MB)")
PY
