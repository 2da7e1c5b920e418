#!/usr/bin/env bash
# Regenerates the benchmark files of docs/performance.md with mps_bench, then its tables
# (scripts/docs_tables.py). Run it on a quiet machine: every number is a wall-clock time.
#   scripts/bench_docs.sh            docs/bench.csv: mps_bench's default cases (the 2D dam break
#                                    and the 3D tank at three sizes each), the 2D vessel section
#                                    at l0 = 1 mm, and the 3D vessel at three sizes before the jaw
#                                    touches (10 timed steps each); a few minutes on 2 cores
#   scripts/bench_docs.sh flatness   docs/bench_flatness.csv and docs/bench_flatness_amg.csv: the
#                                    3D dam break from 1.4e4 to 7.3e5 particles with the Jacobi and
#                                    the multigrid preconditioner (3 timed steps each, about 3 GB
#                                    of memory at the largest), and docs/bench_flatness.png
# Further arguments go to every mps_bench run (e.g. --threads 1).
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="/usr/bin:$PATH" OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
BENCH=./build/devel/lib/mps_sim/mps_bench
[ -x "$BENCH" ] || scripts/build.sh mps_bench
what="main"
if [ "${1:-}" = "flatness" ] || [ "${1:-}" = "main" ]; then
  what=$1
  shift
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [ "$what" = main ]; then
  "$BENCH" --csv "$tmp/default.csv" "$@"
  "$BENCH" --scene config/scenes/vessel_section_2d.yaml --sizes 0.001 --csv "$tmp/section.csv" "$@"
  "$BENCH" --scene config/scenes/vessel.yaml --sizes 0.0015,0.00125,0.001 --steps 10 \
    --csv "$tmp/vessel.csv" "$@"
  # One table: the first file's header, every file's rows (mps_bench writes the same columns).
  { cat "$tmp/default.csv"; tail -n +2 "$tmp/section.csv"; tail -n +2 "$tmp/vessel.csv"; } \
    > docs/bench.csv
else
  sizes=0.025,0.0125,0.006,0.0039
  "$BENCH" --scene config/scenes/dam_break_3d.yaml --sizes "$sizes" --steps 3 \
    --set pressure.preconditioner=jacobi --csv docs/bench_flatness.csv "$@"
  "$BENCH" --scene config/scenes/dam_break_3d.yaml --sizes "$sizes" --steps 3 \
    --set pressure.preconditioner=amg --csv docs/bench_flatness_amg.csv "$@"
  /usr/bin/python3 scripts/figures/plot_flatness.py jacobi=docs/bench_flatness.csv \
    amg=docs/bench_flatness_amg.csv --out docs/bench_flatness.png
fi
/usr/bin/python3 scripts/docs_tables.py
