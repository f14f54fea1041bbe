#!/usr/bin/env bash
# One direction of a sweep run (the Snakefile's rule `direction`): its filtration, and its cages
# for each mode the run's direction sets ask of it, by ebcs-synthesize itself (the code of a
# direct run) in one process per mode, reading the run's complex once per mode instead of
# once per stage. ebcs-synthesize runs in a scratch folder beside its outputs with the run's
# samples and complex linked in; it must reuse both (recomputing them would be a bug in how the
# workflow parameterises a stage, never something to paper over).
#
#   direction.sh BIN OUT_DIR SAMPLES COMPLEX ANGLE "MODES" THREADS -- SYNTHESIZE_ARGS...
# writes OUT_DIR/cages-<mode>.h5 for each mode, and OUT_DIR/filtration.h5 unless
# SYNTHESIZE_ARGS has --no-filtration-files.
set -euo pipefail
bin=$1 out=$2 samples=$3 complex=$4 angle=$5 modes=$6 threads=$7
shift 7
[ "${1:-}" = -- ] && shift
scratch="$out/.synthesize"
rm -rf "$out"
mkdir -p "$scratch"
ln -s "$(realpath "$samples")" "$scratch/samples.h5"
ln -s "$(realpath "$complex")" "$scratch/complex.h5"
for mode in $modes; do
  case "$mode" in
    gravity) directions=(--mode gravity --direction "$angle") ;;
    push) directions=(--mode push --angles "$angle") ;;
    *) echo "direction.sh: unknown mode '$mode'" >&2; exit 2 ;;
  esac
  "$bin/ebcs-synthesize" "$@" "${directions[@]}" --refine 0 --threads "$threads" --quiet \
    --out "$scratch"
  for stage in samples complex; do
    if ! grep -q "\"$stage\": true" "$scratch/summary.json"; then
      echo "direction.sh: ebcs-synthesize recomputed the $stage for $out: the workflow's stage" \
        "files do not match the cell's options (a bug in the sweep workflow)" >&2
      exit 1
    fi
  done
  mv "$scratch/cages-0.h5" "$out/cages-$mode.h5"
done
# Absent when the sweep keeps no intermediates (--no-filtration-files): no job reads it.
if [ -e "$scratch/filtration-0.h5" ]; then mv "$scratch/filtration-0.h5" "$out/filtration.h5"; fi
rm -rf "$scratch"
