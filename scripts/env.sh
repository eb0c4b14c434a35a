# Sourced by the scripts in this folder: the repository root, the build folder and a ROS environment that works on a
# plain Debian machine (the distribution's python3 first, ROS state inside the build folder, loopback only).
MSCR_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
MSCR_BUILD=${MSCR_BUILD_DIR:-$MSCR_ROOT/build}
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
export ROS_HOME=$MSCR_BUILD/ros_home
export ROS_LOG_DIR=$MSCR_BUILD/ros_log
export ROS_HOSTNAME=localhost
unset ROS_IP

# Source the package's devel space (after a configure); its setup script is not written for `set -u`.
mscr_source_devel() {
  local restore_u=0
  case $- in *u*) restore_u=1; set +u ;; esac
  # shellcheck disable=SC1091
  source "$MSCR_BUILD/devel/setup.bash"
  [ "$restore_u" = 1 ] && set -u
  return 0
}
