#!/bin/bash
# Install the Debian packages the build, the tests and the demo need (clang, its sanitizer and libFuzzer runtimes and
# libomp for the sanitizer build); installs only what is missing.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH

packages=(
  cmake g++ make pkg-config
  catkin libroscpp-dev ros-message-generation ros-message-runtime
  ros-std-msgs ros-geometry-msgs ros-nav-msgs libstd-msgs-dev libgeometry-msgs-dev libnav-msgs-dev
  python3-std-msgs python3-geometry-msgs python3-nav-msgs
  ros-visualization-msgs libvisualization-msgs-dev python3-visualization-msgs
  libtf2-ros-dev libtf2-geometry-msgs-dev libtf2-msgs-dev ros-tf2-msgs python3-tf2-ros python3-tf2-msgs
  librostest-dev python3-rostest python3-roslaunch python3-rosservice python3-rostopic python3-rosnode
  python3-rosparam python3-rospy python3-roslib
  libactionlib-dev python3-actionlib libactionlib-msgs-dev ros-actionlib-msgs python3-actionlib-msgs
  libdiagnostic-msgs-dev ros-diagnostic-msgs python3-diagnostic-msgs
  rosout rosbash rospack-tools libgsl-dev libgtest-dev catkin-lint libopenmpi-dev openmpi-bin
  clang libclang-rt-14-dev libomp-dev
  libyaml-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install_deps: missing packages and not root; run as root or install them: ${missing[*]}" >&2
  exit 1
fi
apt-get update -qq
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install_deps: done"
