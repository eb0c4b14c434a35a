# mscr shape in a navigation system's field (--system): the 3-D rod in the field the coils make along it, beside the
# uniform answer for the field at the clamp. Against truth: a system whose field is exactly uniform (interior order-1
# sources) gives the uniform answer, at any pose of the clamp; the three-coil example's threefold symmetry about z
# gives the same answer for the clamp turned by 120 degrees and the currents turned with it; the field at the clamp is
# mscr field's turned into the clamp's frame; --uniform is mscr shape of that field; and every refusal.
# Usage: bash test_shape_system.sh <path-to-mscr> <source-dir>
MSCR=$1
SRC=$2
source "$(dirname "$0")/cli_lib.sh"

THREE="$SRC/config/systems/three_coils.yaml"
THREE_LIMITS="$SRC/config/systems/three_coils_limits.yaml"
EIGHT="$SRC/config/systems/eight_coils.yaml"
EIGHT_LIMITS="$SRC/config/systems/eight_coils_limits.yaml"
D=(--design "$OPT")

# The rod's length and its first element's, from the straight rod.
run shape "${D[@]}" --field-mT 0 --angle-deg 0 --json
expect_rc 0 "the straight rod"
LENGTH=$(py "repr(j['tip_x_m'])")
ELEMENT=$(py "repr(j['centerline'][1][0])")

WORKSPACE="$UNIFORM_WORKSPACE"

# The uniform system (cli_lib.sh): with c = -1 mT/A along x, y and z the currents are the field in mT.
UNIFORM="$WORK/uniform.yaml"
uniform_system >"$UNIFORM"

# ---------------------------------------------------------------------------------------------------------------------
# A uniform field: the 3-D rod is the planar one rotated, to 1e-9 of the length.

run shape "${D[@]}" --system "$UNIFORM" --currents-A 12,-9,6 --json
expect_rc 0 "uniform system, currents (12, -9, 6) A"
check_py "j['model'] == 'rod3' and j['system'] == 'Uniform' and j['currents_A'] == [12, -9, 6] and j['in_workspace']" \
  "uniform system: the model, the system and the currents"
check_py "all(abs(a - b) <= 1e-12 for a, b in zip(j['field_vector_mT'], [12, -9, 6])) and max(abs(g) for g in j['gradient_mT_per_m']) <= 1e-12" \
  "uniform system: the field at the clamp is the currents' (1 mT/A), without a gradient"
check_py "abs(j['field_mT'] - math.sqrt(144 + 81 + 36)) <= 1e-12" "uniform system: field_mT is |B|"
check_py "j['uniform_error_m'] <= 1e-9 * $LENGTH" "uniform system: the 3-D tip is the uniform one (to 1e-9 L)"
check_py "abs(j['uniform_error_m'] - math.dist(j['uniform_tip_m'], [j['tip_x_m'], j['tip_y_m'], j['tip_z_m']])) <= 1e-18" \
  "uniform_error_m is the distance of uniform_tip_m and the tip"
check_py "len(j['centerline']) == j['elements'] + 1 and j['centerline'][0] == [0, 0, 0] and j['centerline'][-1] == [j['tip_x_m'], j['tip_y_m'], j['tip_z_m']]" \
  "uniform system: the centreline runs from the clamp to the tip"
check_py "abs(math.sqrt(sum(t * t for t in j['tip_tangent'])) - 1) <= 1e-12 and j['uniform_stable']" \
  "uniform system: the tip's tangent is a unit vector; the uniform answer is stable"
save u3

# Every rod of the planar solvers: a soft or rigid shaft (its points in the centreline), the paper's scheme.
for rod in "--advance-m 0.01" "--advance-m 0.01 --shaft-rigid" "--scheme paper --elements 20"; do
  # shellcheck disable=SC2086
  run shape "${D[@]}" $rod --system "$UNIFORM" --currents-A 12,-9,6 --json
  save rod3
  # shellcheck disable=SC2086
  run shape "${D[@]}" $rod --system "$UNIFORM" --currents-A 12,-9,6 --uniform --json
  save rod3_uniform
  check rod3,rod3_uniform "rod3['uniform_error_m'] <= 1e-9 * $LENGTH and len(rod3['centerline']) == len(rod3_uniform['centerline']) and all(abs(a - b) <= 1e-9 * $LENGTH for a, b in zip(sum(rod3['centerline'], []), sum(rod3_uniform['centerline'], [])))" \
    "uniform system, $rod: the 3-D centreline is the uniform one"
done

# The same field by the field's flags: the uniform answer is mscr shape's of those flags, bit for bit.
run shape "${D[@]}" --field-mT 20 --angle-deg 60 --azimuth-deg 30 --json
save plain
run shape "${D[@]}" --system "$UNIFORM" --field-mT 20 --angle-deg 60 --azimuth-deg 30 --json
expect_rc 0 "uniform system, the field's flags"
save flags
check plain,flags "flags['uniform_tip_m'] == [plain['tip_x_m'], plain['tip_y_m'], plain['tip_z_m']]" \
  "the uniform tip is mscr shape's for the field at the clamp"
check flags "flags['uniform_error_m'] <= 1e-9 * $LENGTH" "uniform system, the field's flags: 3-D tip = uniform tip"
check plain,flags "all(abs(a - b) <= 1e-12 for a, b in zip(flags['field_vector_mT'], plain['field_vector_mT'])) and all(abs(a - b) <= 1e-9 * $LENGTH for a, b in zip(sum(flags['centerline'], []), sum(plain['centerline'], [])))" \
  "uniform system: the field and the whole centreline are mscr shape's"
# The backward model's currents make that field (1 mT/A): the currents are the field vector in mT.
check plain,flags "all(abs(a - b) <= 1e-12 for a, b in zip(flags['currents_A'], plain['field_vector_mT']))" \
  "uniform system: the currents of the field's flags are the backward model's"
run shape "${D[@]}" --system "$UNIFORM" --field-mT 20 --angle-deg 60 --azimuth-deg 30 --uniform --json
expect_rc 0 "--uniform"
save forced
check plain,forced "all(forced[k] == v for k, v in plain.items()) and forced['model'] == 'uniform'" \
  "--uniform with the field's flags: every member of mscr shape's answer, bit for bit"

# The clamp turned: the field given in the clamp's frame is the same field there, so the same answer in that frame.
run shape "${D[@]}" --system "$UNIFORM" --field-mT 20 --angle-deg 60 --azimuth-deg 30 --clamp-rpy-deg 30,-20,45 --json
expect_rc 0 "uniform system, the clamp turned"
save turned
check flags,turned "dist(tip(flags), tip(turned)) <= 1e-9 * $LENGTH and turned['uniform_tip_m'] == flags['uniform_tip_m'] and turned['clamp_rpy_deg'] == [30, -20, 45]" \
  "uniform system, the clamp turned: the same tip in the clamp's frame"
# Its currents are the clamp's field turned into the system's frame: R b with R = Rz(yaw) Ry(pitch) Rx(roll).
cat >"$WORK/rpy.py" <<'EOF'
import math


def rotation(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll), angles in degrees, as rows."""
    r, p, y = (math.radians(a) for a in (roll, pitch, yaw))
    rx = [[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]]
    ry = [[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]]
    rz = [[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]]
    mul = lambda a, b: [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    return mul(rz, mul(ry, rx))


def apply(m, v):
    return [sum(m[i][k] * v[k] for k in range(3)) for i in range(3)]


def transpose(m):
    return [[m[j][i] for j in range(3)] for i in range(3)]


def full(g):
    """The 3 x 3 gradient of the five rows dBx/dx, dBx/dy, dBx/dz, dBy/dy, dBy/dz (symmetric, zero trace)."""
    return [[g[0], g[1], g[2]], [g[1], g[3], g[4]], [g[2], g[4], -g[0] - g[3]]]
EOF
export PYTHONPATH="$WORK"
check flags,turned "(lambda m: all(abs(a - b) <= 1e-12 for a, b in zip(turned['currents_A'], m.apply(m.rotation(30, -20, 45), flags['field_vector_mT']))))(__import__('rpy'))" \
  "the clamp turned: the currents make R b in the system's frame"

# ---------------------------------------------------------------------------------------------------------------------
# The examples: a field that changes along the catheter.

for sys in three_coils eight_coils; do
  run shape "${D[@]}" --system "$SRC/config/systems/$sys.yaml" --limits "$SRC/config/systems/${sys}_limits.yaml" \
    --field-mT 20 --angle-deg 90 --json
  expect_rc 0 "$sys: 20 mT along y at the centre"
  check_py "abs(j['uniform_error_m'] - math.dist(j['uniform_tip_m'], [j['tip_x_m'], j['tip_y_m'], j['tip_z_m']])) <= 1e-18" \
    "$sys: uniform_error_m is the distance of the tips"
  # The coils' field is not uniform over the catheter: the gradient at the clamp is some 100 mT/m and the tips part.
  check_py "max(abs(g) for g in j['gradient_mT_per_m']) >= 10 and j['uniform_error_m'] >= 1e-4" \
    "$sys: a gradient at the clamp, and the 3-D tip away from the uniform one"
  save "$sys"
  # --uniform: mscr shape of the field at the clamp.
  run shape "${D[@]}" --system "$SRC/config/systems/$sys.yaml" --limits "$SRC/config/systems/${sys}_limits.yaml" \
    --field-mT 20 --angle-deg 90 --uniform --json
  save "${sys}_uniform"
  check "$sys,${sys}_uniform" "${sys}_uniform['model'] == 'uniform' and [${sys}_uniform[k] for k in ('tip_x_m', 'tip_y_m', 'tip_z_m')] == $sys['uniform_tip_m']" \
    "$sys: --uniform is the uniform answer beside the 3-D one"
done

# Currents given: the field at the clamp is mscr field's there, and --uniform is mscr shape of that field.
run field --system "$THREE" --currents-A 10,-20,5 --at-m 0.01,-0.005,0.002 --json
save three_field
run shape "${D[@]}" --system "$THREE" --limits "$THREE_LIMITS" --currents-A 10,-20,5 --clamp-at-m 0.01,-0.005,0.002 --json
expect_rc 0 "three coils, currents given"
save three_currents
check three_field,three_currents "all(abs(a - b) <= 1e-12 for a, b in zip(three_currents['field_vector_mT'] + three_currents['gradient_mT_per_m'], three_field['field_vector_mT'] + three_field['gradient_mT_per_m']))" \
  "currents given: the field and gradient at the clamp are mscr field's"
check three_currents "three_currents['clamp_at_m'] == [0.01, -0.005, 0.002] and three_currents['currents_A'] == [10, -20, 5]" \
  "currents given: the clamp and the currents"
run shape "${D[@]}" --field-mT "$(py "repr(j['field_mT'])")" --angle-deg "$(py "repr(j['angle_deg'])")" \
  --azimuth-deg "$(py "repr(j['azimuth_deg'])")" --json
save three_plain
check three_plain,three_currents "dist(tip(three_plain), three_currents['uniform_tip_m']) <= 1e-12" \
  "currents given: the uniform tip is mscr shape's for the field at the clamp"

# The clamp turned: the field reported in the clamp's frame is mscr field's turned, R^T b and R^T G R.
run shape "${D[@]}" --system "$THREE" --limits "$THREE_LIMITS" --currents-A 10,-20,5 --clamp-at-m 0.01,-0.005,0.002 \
  --clamp-rpy-deg 15,40,-70 --json
expect_rc 0 "three coils, the clamp turned"
save three_turned
check three_field,three_turned "(lambda m: (lambda r: all(abs(a - b) <= 1e-12 for a, b in zip(three_turned['field_vector_mT'], m.apply(m.transpose(r), three_field['field_vector_mT']))))(m.rotation(15, 40, -70)))(__import__('rpy'))" \
  "the clamp turned: its field is R^T b"
check three_field,three_turned "(lambda m: (lambda r, g: (lambda h: all(abs(a - b) <= 1e-9 for a, b in zip(three_turned['gradient_mT_per_m'], [h[0][0], h[0][1], h[0][2], h[1][1], h[1][2]])))([[sum(r[k][i] * g[k][l] * r[l][j] for k in range(3) for l in range(3)) for j in range(3)] for i in range(3)]))(m.rotation(15, 40, -70), m.full(three_field['gradient_mT_per_m'])))(__import__('rpy'))" \
  "the clamp turned: its gradient is R^T G R"
check three_currents,three_turned "three_turned['uniform_error_m'] > 0 and dist(tip(three_currents), tip(three_turned)) > 1e-4" \
  "the clamp turned: another answer in its frame"

# The three-coil example is symmetric under a turn of 120 degrees about z that takes coil 2 to coil 3, 3 to 1 and 1
# to 2: with the clamp at the centre turned by that yaw and the currents (I3, I1, I2), the catheter feels the field it
# feels unturned with (I1, I2, I3), and lands on the same tip in the clamp's frame.
run shape "${D[@]}" --system "$THREE" --currents-A 10,-20,5 --json
expect_rc 0 "three coils at the centre"
save sym0
run shape "${D[@]}" --system "$THREE" --currents-A 5,10,-20 --clamp-rpy-deg 0,0,120 --json
expect_rc 0 "three coils at the centre, turned by 120 degrees"
save sym120
# The file writes the coils' positions and axes to 12 digits: the symmetry holds to about 1e-11 relative.
check sym0,sym120 "all(abs(a - b) <= 1e-9 for a, b in zip(sym0['field_vector_mT'], sym120['field_vector_mT'])) and all(abs(a - b) <= 1e-8 for a, b in zip(sym0['gradient_mT_per_m'], sym120['gradient_mT_per_m']))" \
  "symmetry: the same field and gradient at the clamp"
check sym0,sym120 "dist(tip(sym0), tip(sym120)) <= 1e-9 and abs(sym0['uniform_error_m'] - sym120['uniform_error_m']) <= 1e-9 and sym0['uniform_error_m'] >= 1e-4" \
  "symmetry: the same 3-D tip in the clamp's frame (and its distance from the uniform one)"

# Text output.
run shape "${D[@]}" --system "$THREE" --limits "$THREE_LIMITS" --field-mT 20 --angle-deg 90
expect_rc 0 "text"
if grep -q "^  tip        x = " "$WORK/out" && grep -q "^  uniform    x = " "$WORK/out" &&
  grep -q "^  error      .* mm between the tips" "$WORK/out" && grep -q "^  currents   coil_1 " "$WORK/out"; then
  pass
else
  fail "text: $(cat "$WORK/out")"
fi

# A clamp outside the workspace: a warning in the answer and on stderr, not an error.
run shape "${D[@]}" --system "$THREE" --currents-A 10,-20,5 --clamp-at-m 0.07,0,0 --json
expect_rc 0 "a clamp outside the workspace"
check_py "not j['in_workspace'] and 'outside the workspace' in j['system_warning']" "outside: system_warning in the answer"
if grep -q "^mscr shape: warning: .*outside the workspace" "$WORK/err"; then pass; else fail "outside: no warning on stderr: $(cat "$WORK/err")"; fi

# ---------------------------------------------------------------------------------------------------------------------
# Refusals.

# Currents beyond the limits: the coils cannot carry them, exit 1 with one line naming the coil and its limit.
beyond() {
  local named=$1
  shift
  run shape "$@"
  if [ "$RC" -eq 1 ] && [ "$(wc -l <"$WORK/err")" -eq 1 ] && grep -qF -- "$named" "$WORK/err" && [ ! -s "$WORK/out" ]; then
    pass
  else
    fail "beyond the limits (exit $RC, expected 1; one line naming '$named'): $(cat "$WORK/err")"
  fi
}
beyond "the current -36 A of coil_2 is beyond its limit 35 A" "${D[@]}" --system "$THREE" --limits "$THREE_LIMITS" --currents-A 10,-36,5
beyond "coil_8 is beyond its limit 16 A" "${D[@]}" --system "$EIGHT" --limits "$EIGHT_LIMITS" --currents-A 0,0,0,0,0,0,0,16.5
printf 'max_currents: [35, 35, 35]\ncoil_resistances: [5, 5, 5]\nmax_power: 2000\n' >"$WORK/power.yaml"
beyond "the currents take 2160 W, beyond the power limit 2000 W" "${D[@]}" --system "$THREE" --limits "$WORK/power.yaml" --currents-A 12,12,-12
# The field's flags beyond the coils: 30 mT along z at the centre of the three coils (at most 20.6 mT).
beyond "beyond the current limits" "${D[@]}" --system "$THREE" --limits "$THREE_LIMITS" --field-mT 30 --angle-deg 90 --azimuth-deg 90
# Just within: the same currents are answered.
run shape "${D[@]}" --system "$THREE" --limits "$THREE_LIMITS" --currents-A 10,-35,5 --json
expect_rc 0 "currents on the limit"

bad shape "--clamp-rpy-deg needs --system" "${D[@]}" --field-mT 20 --angle-deg 90 --clamp-rpy-deg 0,0,10
bad shape "--currents-A needs --system" "${D[@]}" --field-mT 20 --angle-deg 90 --currents-A 1,2,3
bad shape "--uniform needs --system" "${D[@]}" --field-mT 20 --angle-deg 90 --uniform
bad shape "--clamp-at-m needs --system" "${D[@]}" --field-mT 20 --angle-deg 90 --clamp-at-m 0,0,0
bad shape "--limits needs --system" "${D[@]}" --field-mT 20 --angle-deg 90 --limits "$THREE_LIMITS"
bad shape "not both" "${D[@]}" --system "$THREE" --currents-A 1,2,3 --field-mT 20 --angle-deg 90
bad shape "not both" "${D[@]}" --system "$THREE" --currents-A 1,2,3 --azimuth-deg 10
bad shape "--currents-A I1,I2,..." "${D[@]}" --system "$THREE"
bad shape "--angle-deg is required" "${D[@]}" --system "$THREE" --field-mT 20
bad shape "--field-mT is required" "${D[@]}" --system "$THREE" --azimuth-deg 20
bad shape "--field-mT is required" "${D[@]}" --angle-deg 20
bad shape "has 2 values but 'three_coils_example' has 3 coils" "${D[@]}" --system "$THREE" --currents-A 1,2
bad shape "--currents-A must be 3 finite decimal numbers" "${D[@]}" --system "$THREE" --currents-A 1,nan,3
bad shape "--clamp-rpy-deg must be three finite decimal numbers R,P,Y" "${D[@]}" --system "$THREE" --currents-A 1,2,3 --clamp-rpy-deg 1,2
bad shape "--clamp-rpy-deg 0,400,0 is out of range" "${D[@]}" --system "$THREE" --currents-A 1,2,3 --clamp-rpy-deg 0,400,0
bad shape "is above the maximum field 5 mT" "${D[@]}" --system "$THREE" --currents-A 10,-20,5 --max-field-mT 5
bad shape "cannot open" "${D[@]}" --system "$WORK/none.yaml" --currents-A 1,2,3

# A source on the catheter: the field is undefined at the first element's midpoint, where the solver evaluates it first
# (the straight rod): one line, exit 2.
ONROD="$WORK/onrod.yaml"
{
  printf 'System_Name: On the rod\nCoil_List:\n  - Coil_x\n  - Coil_y\n  - Coil_z\n  - Coil_d\n'
  source_block Coil_x A_Coeff -0.001 0 0 0 1 0 0
  source_block Coil_y A_Coeff -0.001 0 0 0 0 1 0
  source_block Coil_z A_Coeff -0.001 0 0 0 0 0 1
  source_block Coil_d B_Coeff 1e-9 "$("$PY" -c "print(repr($ELEMENT * 0.5))")" 0 0 0 0 1
  echo "$WORKSPACE"
} >"$ONROD"
bad shape "the 3-D rod in the field of 'On the rod'" "${D[@]}" --system "$ONROD" --currents-A 10,10,0,0
# At the clamp itself: refused before any solve.
{
  printf 'System_Name: At the clamp\nCoil_List:\n  - Coil_d\n  - Coil_x\n  - Coil_y\n'
  source_block Coil_d B_Coeff 1e-9 0 0 0 0 0 1
  source_block Coil_x A_Coeff -0.001 0 0 0 1 0 0
  source_block Coil_y A_Coeff -0.001 0 0 0 0 1 0
  echo "$WORKSPACE"
} >"$WORK/atclamp.yaml"
bad shape "is undefined at the clamp" "${D[@]}" --system "$WORK/atclamp.yaml" --currents-A 0,10,0

# --svg: the 3-D centreline and the uniform one, written whole.
run shape "${D[@]}" --system "$THREE" --currents-A 10,-20,5 --svg "$WORK/s3.svg"
expect_rc 0 "--svg with the 3-D rod"
if grep -q "</svg>" "$WORK/s3.svg" && grep -q "uniform model" "$WORK/s3.svg" && grep -q "^wrote      " "$WORK/out"; then
  pass
else
  fail "--svg with the 3-D rod: $(head -c 200 "$WORK/s3.svg")"
fi

# --uniform draws as mscr shape does.
run shape "${D[@]}" --system "$UNIFORM" --currents-A 12,-9,6 --uniform --svg "$WORK/u.svg"
expect_rc 0 "--uniform --svg"
if [ -s "$WORK/u.svg" ] && grep -q "^wrote      " "$WORK/out"; then pass; else fail "--uniform --svg: nothing drawn"; fi

finish
