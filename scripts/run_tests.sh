#!/usr/bin/env bash
# Installs, builds and runs the tests (CTest: labels unit, validation, stability), then the quick
# accuracy report. Extra arguments go to ctest (e.g. -L unit). The label validation_long (long
# convergence runs) is left out: cd build && ctest -L validation_long runs it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh all tests
export PATH="/usr/bin:$PATH"
# OpenMP threads sleep instead of spinning when they wait: on a loaded 2-core machine spinning
# makes 2 threads 10-100x slower than 1 (measured by mps_bench).
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
cd build
ctest --output-on-failure -j1 -LE validation_long "$@"
