#!/usr/bin/env bash
# Installs every Debian package mps_sim needs (build, tests, plots). Safe to run again: it only
# calls apt-get when something is missing. Run as root (or with sudo available).
# Usage: scripts/setup.sh [--fuzz]   (--fuzz adds clang and libFuzzer for scripts/fuzz.sh)
set -euo pipefail

PACKAGES=(
  build-essential cmake catkin            # compiler, CMake, catkin (Debian's ROS 1 build system)
  libeigen3-dev libsuitesparse-dev        # linear algebra, CHOLMOD
  libhypre-dev                            # algebraic multigrid for the PPE (pulls in OpenMPI)
  libyaml-cpp-dev liburdfdom-dev          # scene files, tool geometry from URDF
  libgtest-dev libbenchmark-dev           # tests, benchmarks
  libopenvdb-dev libboost-iostreams-dev   # level sets and iso-surfaces (FindOpenVDB needs iostreams)
  libassimp-dev libnifti2-dev             # triangle meshes (STL/OBJ/PLY), NIfTI images
  python3-nibabel                         # scripts/data/make_synthetic_aorta.py writes NIfTI
  python3-matplotlib python3-numpy        # plots (run with /usr/bin/python3)
  # Debian's own ROS 1: the node, its messages, tf2, diagnostics, nodelet, bags and rostest
  ros-base-dev ros-message-generation ros-std-msgs libstd-srvs-dev python3-std-srvs
  ros-sensor-msgs ros-geometry-msgs python3-geometry-msgs python3-sensor-msgs
  libvisualization-msgs-dev python3-visualization-msgs   # the display surface (Marker)
  libtf2-ros-dev libtf2-eigen-dev libdiagnostic-updater-dev libnodeletlib-dev pluginlib-dev
  librosbag-dev python3-rosbag python3-tf2-msgs librostest-dev python3-rostest rosbash
)
if [ "${1:-}" = "--fuzz" ]; then
  PACKAGES+=(clang libclang-rt-14-dev libomp-14-dev)  # libFuzzer, sanitizers, OpenMP for clang
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#PACKAGES[@]} packages present"
fi
