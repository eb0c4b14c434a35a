#!/bin/bash
# Configure and build the package (core, mscr tool, ROS node, messages) and its tests into ./build.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$MSCR_ROOT"
mkdir -p "$ROS_HOME" "$ROS_LOG_DIR"

configure() { cmake -S "$MSCR_ROOT" -B "$MSCR_BUILD" -DPYTHON_EXECUTABLE=/usr/bin/python3 "$@" >"$MSCR_BUILD/configure.log" 2>&1 \
  || { cat "$MSCR_BUILD/configure.log" >&2; echo "build: cmake configure failed" >&2; exit 1; }; }
mkdir -p "$MSCR_BUILD"
# catkin records the environment at configure time: configure with the devel space sourced (configuring once first
# to create it), so that the rostests find the package and its generated python modules.
[ -f "$MSCR_BUILD/devel/setup.bash" ] || configure
if [ -f "$MSCR_BUILD/devel/setup.bash" ]; then mscr_source_devel; fi
configure
cmake --build "$MSCR_BUILD" -j2
cmake --build "$MSCR_BUILD" --target tests -j2
echo "build: done in $MSCR_BUILD"
