#!/usr/bin/env bash
# Installs, builds and runs the tests (CTest: labels unit, validation, stability), then the quick
# accuracy report. Extra arguments go to ctest (e.g. -L unit).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh all tests
export PATH="/usr/bin:$PATH"
cd build
ctest --output-on-failure -j1 "$@"
