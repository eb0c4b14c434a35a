# mscr certify: the exhaustive search equals `mscr score` run on every design (listed by an independent loop here),
# 1 and 2 threads and 1 and 2 MPI ranks give the same answer, a run killed after a checkpoint and resumed gives the
# uninterrupted answer, pruning below a floor keeps the top list, and bad input (phi sets, sizes, checkpoints, floors)
# is refused with one line and exit 2.
# Usage: bash test_certify.sh <path-to-mscr> <source-dir>
MSCR=$1
SRC=$2
source "$(dirname "$0")/cli_lib.sh"

# same A B DESCRIPTION: two JSON answers are equal, the number of ranks aside.
same() {
  if "$PY" -c 'import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for x in (a, b): x.pop("ranks", None)
sys.exit(0 if a == b else 1)' "$1" "$2"; then pass; else fail "$3: the answers differ"; fi
}

# one_error DESCRIPTION: exit 2 and exactly one line on stderr.
one_error() {
  if [ "$RC" -eq 2 ] && [ "$(wc -l <"$WORK/err")" -eq 1 ] && [ ! -s "$WORK/out" ]; then pass
  else fail "$1: exit $RC, stderr: $(head -c 300 "$WORK/err")"; fi
}

run certify --help
expect_rc 0 "certify --help"
run --help
if grep -q "^  certify " "$WORK/out"; then pass; else fail "mscr --help does not list certify"; fi

# ---------------------------------------------------------------------------------------------------------------
# Against brute force: every design of {0, 1}^5 scored one by one by mscr score.
# ---------------------------------------------------------------------------------------------------------------
"$PY" -c 'import itertools
for d in itertools.product(["0", "1"], repeat=5): print(",".join(d))' >"$WORK/all.txt"
run score --designs "$WORK/all.txt"
expect_rc 0 "score --designs of all 32"
cp "$WORK/out" "$WORK/brute.jsonl"
run certify --phi-set 0,1 --voxels 5 --top 32 --json
expect_rc 0 "certify {0,1}^5"
cp "$WORK/out" "$WORK/c32.json"
for k in best top designs_total designs_evaluated designs_feasible histogram; do
  check_py "'$k' in j" "certify: key $k"
done
check_py "sorted(j['best']) == ['b1_mT', 'design', 'force_N', 'index', 'score_deg']" "certify: best's keys"
check_py "j['designs_total'] == 32 and j['designs_evaluated'] == 32" "certify: 32 designs, all evaluated"
check_py "j['best'] == j['top'][0]" "certify: best is the head of the top list"
if "$PY" -c 'import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
c = json.load(open(sys.argv[2]))
feas = [r for r in rows if r["feasible"]]
# rank by score, ties by the lexicographic order of the design (the order the designs were listed in)
order = sorted(range(len(rows)), key=lambda i: (-rows[i]["score_deg"], i))
order = [i for i in order if rows[i]["feasible"]]
assert c["designs_feasible"] == len(feas), (c["designs_feasible"], len(feas))
assert len(c["top"]) == len(feas)
for t, i in zip(c["top"], order):
    r = rows[i]
    assert t["design"] == r["design"] and t["score_deg"] == r["score_deg"], (t, r)
    assert t["b1_mT"] == r["b1_mT"] and t["force_N"] == r["force_N"], (t, r)
hist = [0] * 360
for r in feas: hist[int(r["score_deg"] // 1)] += 1
assert c["histogram"]["counts"] == hist
' "$WORK/brute.jsonl" "$WORK/c32.json"; then pass; else fail "certify {0,1}^5 differs from mscr score on every design"; fi

# A voxel count that does not divide the default K = 100 runs with an --elements it divides, and is refused without.
run certify --phi-set 0,1 --voxels 6 --elements 60 --json
expect_rc 0 "certify {0,1}^6 with K = 60"
check_py "j['designs_total'] == 64 and j['designs_evaluated'] == 64 and j['elements'] == 60" "certify: 64 designs, K = 60"
run certify --phi-set 0,1 --voxels 6
expect_rc 2 "certify with 6 voxels and the default K = 100"
grep -q "multiple of the voxel count" "$WORK/err" && pass || fail "6 voxels, K = 100: $(cat "$WORK/err")"

# A band no design reaches (5 to 6 N is far above what 80 mT presses with): exit 1, best null, all counted.
run certify --phi-set 0,1 --voxels 5 --force-min-N 5 --force-max-N 6 --json
expect_rc 1 "certify with an unreachable force band"
check_py "j['best'] is None and j['top'] == [] and j['designs_feasible'] == 0 and j['designs_evaluated'] == 32" \
  "unreachable band: best null, nothing feasible, every design evaluated"

# ---------------------------------------------------------------------------------------------------------------
# Threads, ranks, and kill-and-resume on {0, 0.1, 0.4, 1}^5 (1024 designs).
# ---------------------------------------------------------------------------------------------------------------
SPACE="--phi-set 0,0.1,0.4,1 --voxels 5 --top 15 --json"
run certify $SPACE --threads 1
expect_rc 0 "certify 4^5, 1 thread"
cp "$WORK/out" "$WORK/t1.json"
check_py "j['designs_evaluated'] == 1024 and j['designs_total'] == 1024" "4^5: every design evaluated"
run certify $SPACE --threads 2 --block 5
expect_rc 0 "certify 4^5, 2 threads"
same "$WORK/t1.json" "$WORK/out" "1 vs 2 threads"

# Pruning: the floor of a GA run leaves the top 15 as it is, counts every design once, and does not depend on the
# thread count; an explicit floor keeps every design at or above it.
run certify $SPACE --threads 2 --prune
expect_rc 0 "certify 4^5 --prune"
cp "$WORK/out" "$WORK/p2.json"
if "$PY" -c 'import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert b["top"] == a["top"], "top lists differ"
assert b["designs_evaluated"] + b["designs_below_floor"] == 1024
assert 0 < b["designs_below_floor"] < 1024, b["designs_below_floor"]
assert b["floor_deg"] is not None and b["floor_deg"] <= a["top"][-1]["score_deg"]
assert b["top_certified"] == 15 and a["floor_deg"] is None and a["designs_below_floor"] == 0
' "$WORK/t1.json" "$WORK/p2.json"; then pass; else fail "--prune changed the top list or the counts"; fi
run certify $SPACE --threads 1 --prune
same "$WORK/p2.json" "$WORK/out" "--prune: 1 vs 2 threads"
FLOOR=$("$PY" -c 'import json, sys; print(repr(json.load(open(sys.argv[1]))["top"][4]["score_deg"]))' "$WORK/t1.json")
run certify $SPACE --threads 2 --floor-deg "$FLOOR"
expect_rc 0 "certify 4^5 --floor-deg (the 5th best)"
if "$PY" -c 'import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert b["top"][:5] == a["top"][:5], "the 5 designs at or above the floor differ"
assert b["top_certified"] >= 5
' "$WORK/t1.json" "$WORK/out"; then pass; else fail "--floor-deg lost a design at or above the floor"; fi
run certify $SPACE --threads 2 --prune --checkpoint "$WORK/pruned.ckpt"
same "$WORK/p2.json" "$WORK/out" "--prune with a checkpoint"
run certify $SPACE --resume "$WORK/pruned.ckpt"
one_error "a pruned run's checkpoint resumed without --prune"
grep -q "the floor" "$WORK/err" && pass || fail "floor mismatch not named: $(cat "$WORK/err")"
run certify $SPACE --prune --prune-seed 2 --resume "$WORK/pruned.ckpt"
one_error "a pruned run's checkpoint resumed with another GA seed (another floor)"
run certify $SPACE --prune --resume "$WORK/pruned.ckpt"
same "$WORK/p2.json" "$WORK/out" "a finished pruned checkpoint resumed with --prune"

# Kill after the first checkpoint: small blocks make rounds of 256 designs and a checkpoint after each.
CK="$WORK/run.ckpt"
# mscr itself is the background job (not under timeout), so that the kill reaches it.
"$MSCR" certify $SPACE --threads 1 --block 4 --checkpoint "$CK" --checkpoint-s 0.001 \
  >"$WORK/killed.out" 2>"$WORK/killed.err" </dev/null &
pid=$!
# The first checkpoint (written before any work, next = 0) does not count: wait for one with progress.
for _ in $(seq 1 3000); do
  n=$(sed -n 's/^next //p' "$CK" 2>/dev/null)
  [ -n "$n" ] && [ "$n" -gt 0 ] && break
  sleep 0.01
done
kill -KILL "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
if [ -s "$CK" ] && [ ! -s "$WORK/killed.out" ]; then pass
else fail "kill after the first checkpoint: no checkpoint, or the run finished first"; fi
ls "$WORK"/run.ckpt.tmp* >/dev/null 2>&1 && fail "a temporary checkpoint file was left behind" || pass
done_at=$(sed -n 's/^next //p' "$CK")
if [ -n "$done_at" ] && [ "$done_at" -gt 0 ] && [ "$done_at" -lt 1024 ]; then pass
else fail "the checkpoint is not partial (next = $done_at)"; fi
cp "$CK" "$WORK/partial.ckpt"
run certify $SPACE --threads 2 --resume "$CK"
expect_rc 0 "resume"
same "$WORK/t1.json" "$WORK/out" "killed and resumed vs uninterrupted"
if [ "$(sed -n 's/^next //p' "$CK")" = 1024 ]; then pass; else fail "the resumed run's final checkpoint is not complete"; fi
# A finished checkpoint gives the answer again without scoring.
run certify $SPACE --resume "$CK"
same "$WORK/t1.json" "$WORK/out" "resume of a finished checkpoint"

# Mismatched settings: one line, exit 2, nothing merged.
for other in "--phi-set 0,0.1,0.3,1 --voxels 5 --top 15" "--phi-set 0,0.1,0.4,1 --voxels 5 --top 15 --b2-mT 70" \
             "--phi-set 0,0.1,0.4,1 --voxels 5 --top 14" "--phi-set 0,0.1,0.4,1 --voxels 5 --top 15 --force-max-N 0.5" \
             "--phi-set 0,0.1,0.4,1 --voxels 5 --top 15 --elements 200"; do
  run certify $other --resume "$WORK/partial.ckpt"
  one_error "resume with other settings ($other)"
  grep -q "other settings" "$WORK/err" && pass || fail "mismatch not named: $(cat "$WORK/err")"
done
printf 'not a checkpoint\n' >"$WORK/garbage.ckpt"
run certify $SPACE --resume "$WORK/garbage.ckpt"
one_error "resume from a file that is not a checkpoint"
head -c 400 "$WORK/partial.ckpt" >"$WORK/truncated.ckpt"
run certify $SPACE --resume "$WORK/truncated.ckpt"
one_error "resume from a truncated checkpoint"
run certify $SPACE --resume "$WORK/missing.ckpt"
one_error "resume from a missing file"

# MPI: the same binary under mpirun, when there is one and the binary was built with MPI.
MPIRUN=$(command -v mpirun || true)
if [ -z "$MPIRUN" ]; then
  echo "skipped: the MPI checks (no mpirun)"
elif ! "$MSCR" certify --help | grep -q "built with MPI"; then
  echo "skipped: the MPI checks (mscr was built without MPI)"
else
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  mpi() { timeout "$TIMEOUT" "$MPIRUN" --oversubscribe -np "$1" "$MSCR" "${@:2}" >"$WORK/out" 2>"$WORK/err" </dev/null; RC=$?; }
  mpi 1 certify $SPACE --threads 1
  expect_rc 0 "mpirun -np 1"
  check_py "j['ranks'] == 1" "mpirun -np 1 runs 1 rank"
  same "$WORK/t1.json" "$WORK/out" "mpirun -np 1"
  mpi 2 certify $SPACE --threads 1
  expect_rc 0 "mpirun -np 2"
  check_py "j['ranks'] == 2" "mpirun -np 2 runs 2 ranks"
  same "$WORK/t1.json" "$WORK/out" "mpirun -np 2 (dynamic)"
  mpi 2 certify $SPACE --threads 1 --schedule static --block 3
  same "$WORK/t1.json" "$WORK/out" "mpirun -np 2 (static)"
  cp "$WORK/partial.ckpt" "$WORK/mpi.ckpt"
  mpi 2 certify $SPACE --threads 1 --resume "$WORK/mpi.ckpt"
  same "$WORK/t1.json" "$WORK/out" "mpirun -np 2 resuming a one-process checkpoint"
  mpi 2 certify $SPACE --threads 1 --prune
  same "$WORK/p2.json" "$WORK/out" "mpirun -np 2 --prune"
  mpi 2 certify $SPACE --resume "$WORK/garbage.ckpt"
  # mpirun adds its own note about the exit status; mscr's ranks print one line between them.
  if [ "$RC" -eq 2 ] && [ "$(grep -c '^mscr' "$WORK/err")" -eq 1 ] && [ ! -s "$WORK/out" ]; then pass
  else fail "mpirun -np 2 with a bad checkpoint: exit $RC, stderr: $(head -c 300 "$WORK/err")"; fi
fi

# ---------------------------------------------------------------------------------------------------------------
# Bad input
# ---------------------------------------------------------------------------------------------------------------
run certify --phi-set "" --voxels 3
one_error "empty phi set"
run certify --phi-set 0,0.5 --voxels 3
one_error "phi 0.5"
grep -q "value 2" "$WORK/err" && pass || fail "phi 0.5 is not named as value 2 of the set: $(cat "$WORK/err")"
run certify --phi-set 0,0.1,0 --voxels 3
one_error "repeated phi"
run certify --phi-set 0,abc --voxels 3
one_error "phi not a number"
run certify --phi-set 0,0.01,0.02,0.03,0.04,0.05,0.06,0.07,0.08,0.09,0.1,0.11,0.12,0.13,0.14,0.15,0.16,0.17 --voxels 20
one_error "18^20 designs"
grep -q "too large to index" "$WORK/err" && pass || fail "too large: $(cat "$WORK/err")"
run certify --phi-set 0,1 --voxels 3
one_error "3 voxels with K = 100"
run certify --phi-set 0,1 --voxels 5 --top 0
one_error "--top 0"
run certify --phi-set 0,1 --voxels 5 --b2-mT 90
one_error "B2 above the field limit"
run certify --phi-set 0,1 --voxels 5 --checkpoint-s 5
one_error "--checkpoint-s without a checkpoint"
run certify --phi-set 0,1 --voxels 5 --schedule round-robin
one_error "unknown schedule"
run certify --phi-set 0,1 --voxels 5 --prune --floor-deg 150
one_error "--prune with --floor-deg"
run certify --phi-set 0,1 --voxels 5 --prune-seed 3
one_error "--prune-seed without --prune"
run certify --phi-set 0,1 --voxels 5 --floor-deg nan
one_error "--floor-deg nan"
run certify --phi-set 0,1 --voxels 5 --floor-deg 1e9
one_error "--floor-deg out of range"
run certify --phi-set 0,1 --voxels 5 --checkpoint /nonexistent-dir/x.ckpt
one_error "unwritable checkpoint"
grep -q "cannot write '/nonexistent-dir/x.ckpt'" "$WORK/err" && pass || fail "unwritable checkpoint: $(cat "$WORK/err")"

finish
