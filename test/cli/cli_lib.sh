# Shared by the test_*.sh scripts of the mscr tool: `source cli_lib.sh` after setting MSCR and SRC.
# Each check prints one line on failure and counts it; finish prints the summary and sets the exit status.

PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
PASSED=0
FAILED=0
WORK=$(mktemp -d "${TMPDIR:-/tmp}/mscr-cli-test-XXXXXX")
trap 'rm -rf "$WORK"' EXIT
# The paper's optimum design, the built-in default.
OPT=0.2,0,1,1,1,0,1,0,1,1
# No single command of these tests needs more than a few seconds; a hang fails instead of blocking ctest.
TIMEOUT=60

pass() { PASSED=$((PASSED + 1)); }
fail() { FAILED=$((FAILED + 1)); echo "FAIL: $*"; }

# run ARGS...: run mscr, leaving stdout in $WORK/out, stderr in $WORK/err and the exit status in RC.
run() {
  timeout "$TIMEOUT" "$MSCR" "$@" >"$WORK/out" 2>"$WORK/err" </dev/null
  RC=$?
}

# expect_rc CODE DESCRIPTION
expect_rc() {
  if [ "$RC" -eq "$1" ]; then pass; else fail "$2: exit $RC, expected $1; stderr: $(head -c 300 "$WORK/err")"; fi
}

# py EXPRESSION: evaluate a python expression with j = the JSON of $WORK/out (one object) and math imported;
# prints the value.
py() {
  "$PY" -c 'import json, math, sys
j = json.load(open(sys.argv[1]))
print(eval(sys.argv[2]))' "$WORK/out" "$1"
}

# check_py EXPRESSION DESCRIPTION: the python expression must be true on the JSON of $WORK/out.
check_py() {
  local v
  v=$(py "$1" 2>&1)
  if [ "$v" = "True" ]; then pass; else fail "$2: '$1' is '$v'"; fi
}

# lands_on X Y DESCRIPTION: mscr shape of the default design at the field and angle of the reach answer in $WORK/out
# puts the tip within 1e-6 m of (X, Y) m.
lands_on() {
  local b p
  b=$(py "repr(j['field_mT'])")
  p=$(py "repr(j['angle_deg'])")
  run shape --design "$OPT" --field-mT "$b" --angle-deg "$p" --json
  check_py "math.hypot(j['tip_x_m'] - ($1), j['tip_y_m'] - ($2)) <= 1e-6" "$3 (shape at $b mT, $p deg)"
}

# save NAME: keep the last answer (run's output) as NAME, for check.
save() { cp "$WORK/out" "$WORK/$1.json"; }

# check NAMES EXPRESSION DESCRIPTION: a python expression on the answers saved under NAMES (comma-separated), each
# bound to its name; dist is the distance of two points, tip(j) and target(j) an answer's points.
check() {
  local v
  v=$("$PY" -c 'import json, math, sys
def dist(p, q):
    return math.sqrt(sum((a - b) ** 2 for a, b in zip(p, q)))
def tip(j):
    return (j["tip_x_m"], j["tip_y_m"], j["tip_z_m"])
def target(j):
    return (j["target_x_m"], j["target_y_m"], j["target_z_m"])
env = {"dist": dist, "tip": tip, "target": target, "math": math}
for name in sys.argv[2].split(","):
    env[name] = json.load(open(sys.argv[1] + "/" + name + ".json"))
print(eval(sys.argv[3], env))' "$WORK" "$1" "$2" 2>&1)
  if [ "$v" = "True" ]; then pass; else fail "$3: '$2' is '$v'"; fi
}

# bad CMD NAMED ARGS...: `mscr CMD ARGS...` must be refused: exit 2, exactly one line on stderr that starts with
# `mscr CMD: ` and contains NAMED, nothing on stdout, and, when SINK names a directory, nothing written into it (which
# is emptied again for the next case). BAD_MS is how long the refusal took [ms].
bad() {
  local cmd=$1 named=$2
  shift 2
  local t0
  t0=$(date +%s%N)
  run "$cmd" "$@"
  BAD_MS=$((($(date +%s%N) - t0) / 1000000))
  local what="mscr $cmd $*" lines
  lines=$(wc -l <"$WORK/err")
  if [ "$RC" -ne 2 ]; then
    fail "$what: exit $RC, expected 2; stderr: $(head -c 300 "$WORK/err")"
  elif [ "$lines" -ne 1 ]; then
    fail "$what: $lines lines on stderr, expected 1: $(head -c 300 "$WORK/err")"
  elif ! head -c 7 "$WORK/err" | grep -q "^mscr " || ! grep -q "^mscr $cmd: " "$WORK/err"; then
    fail "$what: error line does not start with 'mscr $cmd: ': $(cat "$WORK/err")"
  elif ! grep -qF -- "$named" "$WORK/err"; then
    fail "$what: error line does not name '$named': $(cat "$WORK/err")"
  elif [ -s "$WORK/out" ]; then
    fail "$what: printed on stdout: $(head -c 200 "$WORK/out")"
  elif [ -n "${SINK:-}" ] && [ -n "$(ls -A "$SINK")" ]; then
    fail "$what: wrote $(ls -A "$SINK")"
  else
    pass
  fi
  if [ -n "${SINK:-}" ]; then rm -rf "$SINK" && mkdir "$SINK"; fi
}

# A source of a calibration in the multipole format: source_block NAME KIND(A_Coeff|B_Coeff) C PX PY PZ DX DY DZ.
source_block() {
  local other=B_Coeff
  [ "$2" = B_Coeff ] && other=A_Coeff
  printf '%s:\n  Source_List:\n    - Src_0\n  Src_0:\n    %s:\n      - %s\n    %s: ~\n' "$1" "$2" "$3" "$other"
  printf '    Source_Direction:\n      - %s\n      - %s\n      - %s\n' "$7" "$8" "$9"
  printf '    Source_Position:\n      - %s\n      - %s\n      - %s\n' "$4" "$5" "$6"
}

# The calibration of three interior order-1 sources Coil_x, Coil_y and Coil_z, each the uniform field -c along its
# axis per ampere, everywhere, without a gradient: with c = -1 mT/A the currents are the field in mT. Its workspace is
# [-5, 5] cm on each axis.
UNIFORM_WORKSPACE='Workspace_Dimensions: [[-0.05, 0.05], [-0.05, 0.05], [-0.05, 0.05]]'
uniform_system() {
  printf 'System_Name: Uniform\nCoil_List:\n  - Coil_x\n  - Coil_y\n  - Coil_z\n'
  source_block Coil_x A_Coeff -0.001 0 0 0 1 0 0
  source_block Coil_y A_Coeff -0.001 0 0 0 0 1 0
  source_block Coil_z A_Coeff -0.001 0 0 0 0 0 1
  echo "$UNIFORM_WORKSPACE"
}

finish() {
  echo "$PASSED passed, $FAILED failed"
  [ "$FAILED" -eq 0 ]
}
