#!/usr/bin/env bash
# The main job: install, build, and
#  1. run mps_sim_node headless on the vessel scene (config/scenes/vessel.yaml: a blood-filled
#     elastic vessel between a support and a jaw, the chapter's Fig. 10 at its size) in lock-step
#     mode, the jaw driven by the shipped recorded trajectory
#     data/trajectories/vessel_jaw_topic.bag, its outputs recorded (record.launch). Leaves in out/vessel/: outputs.bag, wrench.csv,
#     status.csv, events.csv, force.png (jaw and support force against time, with the jaw's
#     height), vessel_0.35.png (during the squeeze: side view of the wall coloured by von Mises
#     stress, cross-section with the blood's pressure), vessel_last.png and the ROS logs (logs/).
#     About 4-5 min on 2 cores (the 3D vessel runs at about 1/350 of real time, docs/performance.md).
#  2. run the 2D dam break with mps_run (about 30 s), leaving in out/dam_break_2d/ ParaView frames
#     (dam_break_2d.pvd + frames/*.vtu), probes.csv, events.csv, summary.yaml and probes.png.
# Extra arguments go to mps_run (part 2).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
# mps_sim_generate_messages_py: rostopic (below) reads the node's status messages.
scripts/build.sh mps_run mps_sim_node mps_sim_generate_messages_py
export PATH="/usr/bin:$PATH"
# OpenMP threads sleep instead of spinning when they wait: on a loaded 2-core machine spinning
# makes 2 threads 10-100x slower than 1 (measured by mps_bench).
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
# ---- 1. the ROS node: the vessel scene in lock-step with the shipped pose bag ---------------------
TP=out/vessel
BAG=data/trajectories/vessel_jaw_topic.bag
rm -rf "$TP"
mkdir -p "$TP"
set +u  # catkin's setup scripts read unset variables
# shellcheck disable=SC1091
source build/devel/setup.bash
set -u
# Job control: each background job gets its own process group, and takes SIGINT (without it, bash
# starts background jobs with SIGINT ignored, and roslaunch and rosbag inherit that).
set -m
# A roscore of our own on a free port, logs with the outputs.
PORT=$(python3 -c 'import socket; s = socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://localhost:$PORT" ROS_LOG_DIR="$PWD/$TP/logs"
jobs_started=()
stop_jobs() {  # SIGINT to each process group, newest first, and wait for it
  local k
  for ((k = ${#jobs_started[@]} - 1; k >= 0; k--)); do
    kill -INT -- "-${jobs_started[k]}" 2>/dev/null || true
    wait "${jobs_started[k]}" 2>/dev/null || true
  done
  jobs_started=()
}
trap stop_jobs EXIT
wait_until() {  # wait_until SECONDS COMMAND...: polls COMMAND every 0.5 s
  local end=$((SECONDS + $1))
  shift
  until "$@" >/dev/null 2>&1; do
    [ "$SECONDS" -lt "$end" ] || return 1
    sleep 0.5
  done
}
sim_time() { timeout 5 rostopic echo -n 1 /status/sim_time 2>/dev/null | head -1; }
sim_time_reached() { python3 -c "import sys; sys.exit(0 if float('$(sim_time)' or -1) >= $1 - 1e-6 else 1)"; }

roscore -p "$PORT" > "$TP/roscore.log" 2>&1 &
jobs_started+=($!)
wait_until 30 rosnode list || { cat "$TP/roscore.log"; echo "main job: roscore did not start"; exit 1; }
# use_sim_time false: lock-step follows the pose stamps, not the clock; the node runs slower than
# the bag, and rostopic (below) would block on a /clock that stops when the bag ends.
# cloud_rate 0.2 Hz (wall clock): one set of clouds per ~12 steps keeps the bag near 40 MB.
roslaunch mps_sim vessel.launch mode:=lockstep rviz:=false play:=false use_sim_time:=false cloud_rate:=0.2 \
  > "$TP/node.log" 2>&1 &
jobs_started+=($!)
roslaunch mps_sim record.launch output:="$PWD/$TP/outputs.bag" > "$TP/record.log" 2>&1 &
jobs_started+=($!)
wait_until 120 sim_time_reached 0 || { cat "$TP/node.log"; echo "main job: no status from mps_sim_node"; exit 1; }
wait_until 30 bash -c 'rostopic info /clouds/elastic | grep -q record_outputs' \
  || { cat "$TP/record.log"; echo "main job: rosbag record did not subscribe"; exit 1; }
END=$(python3 -c "import rosbag; b = rosbag.Bag('$BAG'); print(round(b.get_end_time() - b.get_start_time(), 6))")
echo "main job: playing $BAG (${END} s of poses) into mps_sim_node (lock-step)"
rosbag play -q -d 1 "$BAG"
# The node is slower than real time: let it work off the poses it has queued.
if ! wait_until 900 sim_time_reached "$END"; then
  echo "main job: warning: mps_sim_node stopped at sim time $(sim_time) s (bag: $END s); see $TP/node.log"
fi
sleep 1  # the last wrench and clouds reach the recorder
stop_jobs
trap - EXIT
set +m
scripts/bag_to_csv.py "$TP/outputs.bag"
scripts/plot_vessel_run.py "$TP/outputs.bag" --poses "$BAG" --at 0.35
echo "main job: mps_sim_node outputs in $TP/ (outputs.bag, wrench.csv, force.png, vessel_*.png)"

# ---- 2. the engine alone: the 2D dam break with mps_run -----------------------------------------
OUT=out/dam_break_2d
./build/devel/lib/mps_sim/mps_run config/scenes/dam_break_2d.yaml --out "$OUT" "$@"
scripts/plot_probes.py "$OUT"
echo "main job: open $OUT/dam_break_2d.pvd in ParaView, or look at $OUT/probes.png"

