#!/usr/bin/env bash
# The main job: install, build and run the 2D dam break with mps_run, leaving in out/dam_break_2d/
# ParaView frames (dam_break_2d.pvd + frames/*.vtu), probes.csv, events.csv, summary.yaml and a
# PNG plot of the probes (probes.png).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh mps_run
export PATH="/usr/bin:$PATH"
# OpenMP threads sleep instead of spinning when they wait: on a loaded 2-core machine spinning
# makes 2 threads 10-100x slower than 1 (measured by mps_bench).
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
OUT=out/dam_break_2d
./build/devel/lib/mps_sim/mps_run config/scenes/dam_break_2d.yaml --out "$OUT" "$@"
/usr/bin/python3 scripts/plot_probes.py "$OUT"
echo "main job: open $OUT/dam_break_2d.pvd in ParaView, or look at $OUT/probes.png"
