#!/bin/bash
# Scaling of mscr certify on one machine: 1 -> 2 OpenMP threads and 1 -> 2 MPI ranks (dynamic and static block
# schedules), on a fixed space, with every answer checked equal to the one-thread answer. With --busy, the MPI runs
# are repeated while a competing busy loop holds one core, as on a machine shared with other work: the case that
# decides between the static and the dynamic schedule.
#
# usage: bash bench/bench_certify_scaling.sh MSCR [PHI_SET [VOXELS]] [--busy]
#        (default space 0,0.1,0.2,0.3,0.4,1 over 5 voxels: 7776 designs; K = 100 needs a voxel count dividing 100)
set -u
MSCR=$1
shift
PHI=0,0.1,0.2,0.3,0.4,1
VOXELS=5
BUSY=0
args=()
for a in "$@"; do
  if [ "$a" = --busy ]; then BUSY=1; else args+=("$a"); fi
done
[ ${#args[@]} -ge 1 ] && PHI=${args[0]}
[ ${#args[@]} -ge 2 ] && VOXELS=${args[1]}
PY=/usr/bin/python3
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"; [ -n "${HOG:-}" ] && kill "$HOG" 2>/dev/null' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
SPACE="certify --phi-set $PHI --voxels $VOXELS --top 10 --json"

# timed NAME COMMAND...: run, record the wall time, and compare the answer with the first run's.
REF=
timed() {
  local name=$1
  shift
  local t0 t1
  t0=$(date +%s.%N)
  "$@" >"$WORK/$name.json" 2>"$WORK/$name.err" </dev/null
  local rc=$?
  t1=$(date +%s.%N)
  local dt
  dt=$("$PY" -c "print('%.2f' % ($t1 - $t0))")
  [ -z "$REF" ] && REF=$name && REF_T=$dt
  local same
  same=$("$PY" -c 'import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for x in (a, b): x.pop("ranks", None)
print("same" if a == b else "DIFFERENT")' "$WORK/$REF.json" "$WORK/$name.json" 2>/dev/null || echo "failed (exit $rc)")
  local n
  n=$("$PY" -c "import json; print(json.load(open('$WORK/$name.json'))['designs_evaluated'])" 2>/dev/null || echo 0)
  printf '%-34s %7s s  %8.1f designs/s  speed-up %5.2f  answer %s\n' "$name" "$dt" \
    "$("$PY" -c "print($n / $dt)")" "$("$PY" -c "print($REF_T / $dt)")" "$same"
}

echo "space: $PHI over $VOXELS voxels; $(nproc) cores; load $(cut -d' ' -f1-3 /proc/loadavg)"
timed "1 process, 1 thread" "$MSCR" $SPACE --threads 1
timed "1 process, 2 threads" "$MSCR" $SPACE --threads 2
if command -v mpirun >/dev/null; then
  MPI="mpirun --oversubscribe"
  timed "mpirun -np 1, 1 thread" $MPI -np 1 "$MSCR" $SPACE --threads 1
  timed "mpirun -np 2, 1 thread, dynamic" $MPI -np 2 "$MSCR" $SPACE --threads 1 --schedule dynamic
  timed "mpirun -np 2, 1 thread, static" $MPI -np 2 "$MSCR" $SPACE --threads 1 --schedule static
  if [ "$BUSY" = 1 ]; then
    # A competing process on core 0 only; rank 0 shares that core, rank 1 has core 1 to itself.
    taskset -c 0 sh -c 'while :; do :; done' &
    HOG=$!
    timed "busy core 0: -np 2 dynamic" $MPI -np 2 --bind-to core "$MSCR" $SPACE --threads 1 --schedule dynamic
    timed "busy core 0: -np 2 static" $MPI -np 2 --bind-to core "$MSCR" $SPACE --threads 1 --schedule static
    kill "$HOG"
    HOG=
  fi
else
  echo "no mpirun: MPI scaling skipped"
fi
