#!/usr/bin/env bash
# The three vessel variants of the chapter's Fig. 10 with the same tool motion (the jaw pushes the
# vessel 6 mm down onto the support, holds, releases; config/scenes/vessel.yaml):
#   blood    filled with blood (the scene as written)
#   elastic  filled with elastic particles (bodies[1] made of the elastic "filling" material)
#   empty    nothing inside (bodies[1] dropped)
# Writes out/vessel_variants/<variant>/ (probes.csv, summary.yaml, and ParaView frames for the
# blood variant), then table.csv, table.md and variants.png (deflection and jaw force against
# time) in out/vessel_variants/. A first argument --docs also copies the table and the plot to
# docs/vessel_variants.{csv,png} and refreshes the table in docs/elasticity.md. Further arguments
# go to every mps_run (e.g. --duration 0.35, or --set spacing=0.0015 for a quick coarse run).
# About 4 min per variant on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="/usr/bin:$PATH"  # Debian's python3 (numpy, matplotlib) for the table script
OUT=${VESSEL_OUT:-out/vessel_variants}
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
RUN=./build/devel/lib/mps_sim/mps_run
[ -x "$RUN" ] || scripts/build.sh mps_run
mkdir -p "$OUT"
docs=()
if [ "${1:-}" = "--docs" ]; then
  docs=(--docs)
  shift
fi
declare -A SETS=(
  [blood]=""
  [elastic]="--set bodies[1].material=filling"
  [empty]="--set bodies[1].active=false"
)
for variant in blood elastic empty; do
  frames="--no-frames"
  [ "$variant" = blood ] && frames=""
  echo "vessel_variants: $variant"
  # shellcheck disable=SC2086  # SETS values are word lists
  "$RUN" config/scenes/vessel.yaml --out "$OUT/$variant" --quiet $frames ${SETS[$variant]} "$@"
done
scripts/figures/vessel_table.py "$OUT" "${docs[@]}"
