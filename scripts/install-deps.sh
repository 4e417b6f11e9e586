#!/usr/bin/env bash
# Installs the Debian packages setik needs to build, test and run its demo.
# Only missing packages are installed; uses sudo when not root.
# Arguments: the CMake flags of the build (`make deps CMAKE_FLAGS=...` passes them): optional
# parts that need more packages add them only when switched on —
#   -DSETIK_BENCH_PCL=ON  libpcl-dev (PCL peer of the perception benchmark and its test; about
#                         250 packages, 110 MB of archives, 700 MB installed).
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config make
  libeigen3-dev liburdfdom-dev liburdfdom-headers-dev libtinyxml2-dev libyaml-cpp-dev libcli11-dev
  libopencv-dev libopencv-contrib-dev nlohmann-json3-dev libspdlog-dev libfmt-dev libembree-dev libassimp-dev
  liborocos-kdl-dev libkdl-parser-dev libfcl-dev libgtest-dev libgmock-dev libbenchmark-dev
  libglpk-dev   # GLPK: the linear programmes that test the solver's saturation (test oracle)
  clang libclang-rt-14-dev
  python3 python3-matplotlib python3-numpy
  python3-yaml  # PyYAML: scripts/generate_fields.py writes the field lists from schema/ at configure time
  libjs-three   # three.js, inlined in the replay page (setik run's replay.html)
  chromium      # headless browser for the replay page's test (ctest label browser)
  python3-dev pybind11-dev python3-pytest
  slurm-wlm munge   # a one-node Slurm cluster for the sweep scripts' test (SETIK_TEST_SLURM)
  # ROS 1 (Debian's ros_comm, no catkin) for ros/: setik_ros, setik_ros_sim, `setik replay`, the ROS tests
  libroscpp-dev librosbag-storage-dev libtf2-ros-dev libtf2-msgs-dev libstd-msgs-dev libsensor-msgs-dev
  libgeometry-msgs-dev libtrajectory-msgs-dev libvisualization-msgs-dev libdiagnostic-msgs-dev libstd-srvs-dev
  python3-gencpp python3-genmsg python3-genpy ros-std-msgs
  python3-roslaunch python3-rosmaster rosout python3-rosbag python3-rostopic python3-rosnode python3-rospy
  python3-std-msgs python3-sensor-msgs python3-std-srvs
)

for flag in "$@"; do
  case "$flag" in
    -DSETIK_BENCH_PCL=ON|-DSETIK_BENCH_PCL:BOOL=ON) packages+=(libpcl-dev) ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setik: all ${#packages[@]} Debian packages present"
  exit 0
fi

echo "setik: installing missing Debian packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
