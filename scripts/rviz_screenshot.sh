#!/usr/bin/env bash
# Takes a screenshot of RViz showing what the node publishes, headless (Xvfb, software OpenGL).
# Usage: scripts/rviz_screenshot.sh CONFIG.rviz OUT.png [SECONDS]
#   Starts RViz on CONFIG against the running ROS master (ROS_MASTER_URI), waits SECONDS (default
#   10) for the clouds to arrive, and writes the screen to OUT.png. Needs rviz, xvfb and
#   imagemagick (scripts/setup.sh --viz).
set -euo pipefail
config=$1
out=$2
wait_s=${3:-10}
export PATH="/usr/bin:$PATH"
display=":$((90 + RANDOM % 9))"
Xvfb "$display" -screen 0 1300x800x24 -nolisten tcp > /dev/null 2>&1 &
xvfb=$!
trap 'kill $rviz $xvfb 2>/dev/null || true' EXIT
sleep 1
DISPLAY=$display LIBGL_ALWAYS_SOFTWARE=1 rviz -d "$config" > "${out%.png}.rviz.log" 2>&1 &
rviz=$!
sleep "$wait_s"
DISPLAY=$display import -window root "$out"
echo "rviz_screenshot: $out"
