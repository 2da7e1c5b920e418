#!/usr/bin/env bash
# Installs, builds and runs the tests (CTest: labels unit, validation, stability, ros, accuracy).
# Extra arguments go to ctest (e.g. -L unit); without any, the labels "long" and
# "validation_long" (validation runs of many minutes) and "limits" (what the engine does not meet
# today) are left out: run them with -L long, -L validation_long or -L limits.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh all tests
export PATH="/usr/bin:$PATH"
# OpenMP threads sleep instead of spinning when they wait: on a loaded 2-core machine spinning
# makes 2 threads 10-100x slower than 1 (measured by mps_bench).
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
cd build
if [ "$#" -eq 0 ]; then set -- -LE '^(long|validation_long|limits)$'; fi
ctest --output-on-failure -j1 "$@"
