#!/usr/bin/env bash
# Soak run of mps_sim_node: lock-step mode on config/scenes/tool_press_2d.yaml, the probe press
# looping for MINUTES of wall time (default 20), driven by scripts/soak.py, which records the
# node's memory and step latency. Needs the built tree (scripts/build.sh).
# Usage: scripts/soak.sh [MINUTES]
# Leaves out/soak/: soak.csv (a row every 10 s), soak.png, summary.txt, node.log.
set -euo pipefail
cd "$(dirname "$0")/.."
minutes="${1:-20}"
export PATH="/usr/bin:$PATH"
set +u  # catkin's setup scripts read unset variables
source build/devel/setup.bash
set -u
export ROS_MASTER_URI="http://localhost:11411" OMP_WAIT_POLICY=passive
mkdir -p out/soak
roscore -p 11411 > out/soak/roscore.log 2>&1 &
core=$!
trap 'kill $node $core 2>/dev/null || true; wait 2>/dev/null || true' EXIT
sleep 3
rosparam set /use_sim_time false
build/devel/lib/mps_sim/mps_sim_node __name:=mps_sim _scene:="$PWD/config/scenes/tool_press_2d.yaml" \
  _mode:=lockstep _pose_source:=topic _cloud_rate:=2 > out/soak/node.log 2>&1 &
node=$!
sleep 3
scripts/soak.py --minutes "$minutes" --out out/soak --node-pid "$node"
