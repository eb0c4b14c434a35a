#!/bin/bash
# Every test: install what is missing, build, then run every test (core, mscr tool, rostests, catkin_lint,
# roslaunch-check) with ctest; then build the core, the mscr tool, their tests and the fuzz targets again with
# AddressSanitizer and UndefinedBehaviorSanitizer (clang, in build-sanitize/) and run them with ctest, the fuzz
# targets for a few seconds each. Ends with a summary of both runs; exits non-zero when anything failed.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$MSCR_ROOT"
SANITIZE_BUILD=${MSCR_SANITIZE_BUILD_DIR:-$MSCR_ROOT/build-sanitize}
bash scripts/install_deps.sh || exit 1

summary=()
failed=0
# stage NAME LOG COMMAND...: run a stage, keep its time and outcome for the summary; the ctest stages add ctest's
# own summary line.
stage() {
  local name=$1 log=$2 start rc line
  shift 2
  start=$(date +%s)
  "$@" 2>&1 | tee "$log"
  rc=${PIPESTATUS[0]}
  line=$(grep -E '^[0-9]+% tests passed' "$log" | tail -n 1)
  [ "$rc" -eq 0 ] || failed=1
  summary+=("$(printf '%-26s %-6s %4d s  %s' "$name" "$([ "$rc" -eq 0 ] && echo ok || echo FAILED)" \
    "$(($(date +%s) - start))" "$line")")
  return "$rc"
}

run_ctest() { (cd "$1" && ctest --output-on-failure --timeout 300); }
configure_sanitize() {
  # A folder configured by hand with another compiler cannot be switched to clang in place: start it afresh.
  if [ -f "$SANITIZE_BUILD/CMakeCache.txt" ] && ! grep -q '^CMAKE_C_COMPILER:.*clang' "$SANITIZE_BUILD/CMakeCache.txt"; then
    rm -rf "$SANITIZE_BUILD"
  fi
  mkdir -p "$SANITIZE_BUILD"
  cmake -S "$MSCR_ROOT" -B "$SANITIZE_BUILD" -DMSCR_WITH_ROS=OFF -DMSCR_FUZZ=ON -DCMAKE_C_COMPILER=clang \
    -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo >"$SANITIZE_BUILD/configure.log" 2>&1 \
    || { cat "$SANITIZE_BUILD/configure.log" >&2; return 1; }
  cmake --build "$SANITIZE_BUILD" -j2 && cmake --build "$SANITIZE_BUILD" --target tests -j2
}

logs=$(mktemp -d "${TMPDIR:-/tmp}/mscr-test-XXXXXX")
trap 'rm -rf "$logs"' EXIT
all_start=$(date +%s)
if stage "build" "$logs/build" bash scripts/build.sh; then
  if [ -f "$MSCR_BUILD/devel/setup.bash" ]; then mscr_source_devel; fi
  # Each test has a time limit so that a hung node cannot hold the run.
  stage "ctest" "$logs/ctest" run_ctest "$MSCR_BUILD"
fi
if stage "build (ASan + UBSan)" "$logs/build-sanitize" configure_sanitize; then
  stage "ctest (ASan + UBSan, fuzz)" "$logs/ctest-sanitize" run_ctest "$SANITIZE_BUILD"
fi

echo
echo "== summary ($(($(date +%s) - all_start)) s) =="
printf '%s\n' "${summary[@]}"
if [ "$failed" -ne 0 ]; then
  echo "test.sh: FAILED"
  exit 1
fi
echo "test.sh: every stage passed: 100% tests passed in both builds"
