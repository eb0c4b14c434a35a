#!/bin/bash
# Every test: install what is missing, build, then run every test (core, mscr tool, rostests, catkin_lint,
# roslaunch-check) with ctest. Exits non-zero when anything fails.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$MSCR_ROOT"
bash scripts/install_deps.sh
bash scripts/build.sh
if [ -f "$MSCR_BUILD/devel/setup.bash" ]; then mscr_source_devel; fi
cd "$MSCR_BUILD"
# Each test has a time limit so that a hung node cannot hold the run.
ctest --output-on-failure --timeout 300
