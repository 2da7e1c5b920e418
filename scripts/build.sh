#!/usr/bin/env bash
# Configures and builds mps_sim (Release) in ./build with plain CMake; catkin is found by CMake.
# Usage: scripts/build.sh [extra make targets, e.g. tests]
set -euo pipefail
cd "$(dirname "$0")/.."
# The pyenv python3 on PATH cannot see Debian's Python modules (catkin_pkg, empy): use /usr/bin.
export PATH="/usr/bin:$PATH"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DPython3_EXECUTABLE=/usr/bin/python3 > build.log 2>&1 \
  || { cat build.log; exit 1; }
make -C build -j"$(nproc)" "$@" 2>&1 | grep -E 'error|warning:|Built target' || true
test "${PIPESTATUS[0]}" -eq 0
