#!/bin/bash
# Fuzz the input readers with libFuzzer (clang's), each target for a while, and print its executions and findings.
#
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]     every target (or the ones named) for SECONDS each (default 60),
#                                                  built in build-sanitize/ (clang, ASan + UBSan, -DMSCR_FUZZ=ON);
#                                                  the corpus grows in build-sanitize/fuzz/<target>/corpus and each
#                                                  finding is kept in build-sanitize/fuzz/<target>/findings.
#   bash scripts/fuzz.sh --target BIN SEEDS SECONDS   one bounded run of a built target on the seed corpus SEEDS,
#                                                  with nothing kept (the ctest tests fuzz.<target> run this).
# Exits non-zero when any target crashed, leaked, broke one of its properties or took more than 10 s on one input.
# A finding becomes a regression input: copy it into test/fuzz/<target>/ once it is fixed.
set -uo pipefail

# run_target NAME BIN SEEDS SECONDS CORPUS FINDINGS: prints one summary line; returns non-zero on a finding.
run_target() {
  local name=$1 bin=$2 seeds=$3 seconds=$4 corpus=$5 findings=$6 log stamp scratch rc execs
  mkdir -p "$corpus" "$findings"
  local before
  before=$(find "$findings" -type f | wc -l)
  log=$(mktemp "${TMPDIR:-/tmp}/mscr-fuzz-log-XXXXXX")
  stamp=$(mktemp "${TMPDIR:-/tmp}/mscr-fuzz-start-XXXXXX") # older than every finding of this run
  # -timeout: one input taking longer is a hang; -rss_limit_mb: using more is a finding too. The first corpus
  # directory receives new inputs; the seeds (and every regression input among them) are read and run first.
  # The targets that read files write each input to a file under TMPDIR: a folder of this run's own.
  scratch=$(mktemp -d "${TMPDIR:-/tmp}/mscr-fuzz-files-XXXXXX")
  TMPDIR=$scratch ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} \
    UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1} \
    "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
    -artifact_prefix="$findings/" "$corpus" "$seeds" >"$log" 2>&1
  rc=$?
  rm -rf "$scratch"
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  [ -n "$execs" ] || execs=$(grep -o '^#[0-9]*' "$log" | tail -n 1 | tr -d '#')
  local found
  found=$(($(find "$findings" -type f | wc -l) - before))
  if [ "$rc" -ne 0 ] || [ "$found" -ne 0 ]; then
    echo "fuzz $name: FAILED (exit $rc) after ${execs:-?} executions; $found finding(s) in $findings"
    grep -E 'ERROR|property failed|SUMMARY|Test unit written|timeout|leak' "$log" | head -n 20 | sed 's/^/  /'
    find "$findings" -type f -newer "$stamp" | while read -r f; do
      echo "  input $(basename "$f") (hex):"; od -An -tx1 -v "$f" | head -n 8 | sed 's/^/   /'
    done
    rm -f "$log" "$stamp"
    return 1
  fi
  echo "fuzz $name: ${execs:-?} executions in ${seconds} s, corpus $(ls "$corpus" | wc -l) inputs, 0 findings"
  rm -f "$log" "$stamp"
  return 0
}

if [ "${1:-}" = "--target" ]; then
  [ $# -eq 4 ] || { echo "usage: fuzz.sh --target BIN SEEDS SECONDS" >&2; exit 2; }
  work=$(mktemp -d "${TMPDIR:-/tmp}/mscr-fuzz-XXXXXX")
  trap 'rm -rf "$work"' EXIT
  name=$(basename "$2"); name=${name#fuzz_}
  run_target "$name" "$2" "$3" "$4" "$work/corpus" "$work/findings"
  exit $?
fi

source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
seconds=${1:-60}
shift || true
case $seconds in ''|*[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number (got '$seconds')" >&2; exit 2 ;; esac
build=${MSCR_SANITIZE_BUILD_DIR:-$MSCR_ROOT/build-sanitize}
cmake -S "$MSCR_ROOT" -B "$build" -DMSCR_WITH_ROS=OFF -DMSCR_FUZZ=ON -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null || { echo "fuzz.sh: configure failed" >&2; exit 1; }
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for d in "$MSCR_ROOT"/test/fuzz/*/; do targets+=("$(basename "$d")"); done
fi
cmake --build "$build" -j2 --target "${targets[@]/#/fuzz_}" >/dev/null || { echo "fuzz.sh: build failed" >&2; exit 1; }
failed=0
for t in "${targets[@]}"; do
  run_target "$t" "$build/fuzz_$t" "$MSCR_ROOT/test/fuzz/$t" "$seconds" "$build/fuzz/$t/corpus" \
    "$build/fuzz/$t/findings" || failed=1
done
exit $failed
