#!/usr/bin/env bash
# The whole test suite: set up, build Release and run every test, then build the unit tests
# with ASan+UBSan and run them again. Safe to run twice.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
bash scripts/setup.sh release
ctest --preset release -j"$jobs"
bash scripts/setup.sh sanitize
ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1 ctest --preset sanitize -j"$jobs"
