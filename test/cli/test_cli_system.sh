# The navigation system through the command line: `mscr currents` and `mscr field` against closed forms (dipoles on
# the axes, whose actuation matrix is diagonal at the centre; one dipole off its axis, against the dipole's field and
# gradient written out here; an offset coil), round trips (the field of the currents is the field asked for, with
# zero gradient when asked), the limits (the largest feasible field of a current box and of a power limit, written
# out), and every refusal: a missing or bad file, a wrong current count, NaN, a field beyond the coils.
# Usage: bash test_cli_system.sh <path-to-mscr> <source-dir>
MSCR=$1
SRC=$2
source "$(dirname "$0")/cli_lib.sh"

# The dipole of an exterior order-1 source of coefficient c [T m^3 / A] at s with unit axis z, at p: its field
# c / r^3 (3 (z.r^) r^ - z) [T/A] and its gradient dB_i/dp_j [T/(m A)], with r = p - s. Written out here, apart from
# the core's general multipole sum.
cat >"$WORK/dipole.py" <<'EOF'
import math


def unit(v):
    n = math.sqrt(sum(x * x for x in v))
    return [x / n for x in v]


def field(c, s, z, p):
    z = unit(z)
    r = [p[i] - s[i] for i in range(3)]
    d = math.sqrt(sum(x * x for x in r))
    u = sum(z[i] * r[i] for i in range(3)) / d
    return [c / d ** 3 * (3 * u * r[i] / d - z[i]) for i in range(3)]


def gradient(c, s, z, p):
    """The full 3 x 3 gradient G[i][j] = dB_i/dp_j of B = c (3 (z.r) r / d^5 - z / d^3)."""
    z = unit(z)
    r = [p[i] - s[i] for i in range(3)]
    d = math.sqrt(sum(x * x for x in r))
    zr = sum(z[i] * r[i] for i in range(3))
    return [[c * (3 * (z[j] * r[i] + zr * (i == j)) / d ** 5 - 15 * zr * r[i] * r[j] / d ** 7 +
                  3 * z[i] * r[j] / d ** 5) for j in range(3)] for i in range(3)]


def rows(g):
    """The five rows of the format: dBx/dx, dBx/dy, dBx/dz, dBy/dy, dBy/dz."""
    return [g[0][0], g[0][1], g[0][2], g[1][1], g[1][2]]
EOF
export PYTHONPATH="$WORK"

# A coil block of one exterior order-1 source: coil NAME C SX SY SZ ZX ZY ZZ.
coil() {
  cat <<EOF
$1:
  Source_List:
    - Src_0
  Src_0:
    A_Coeff: ~
    B_Coeff:
      - $2
    Source_Direction:
      - $6
      - $7
      - $8
    Source_Position:
      - $3
      - $4
      - $5
EOF
}
workspace() {
  cat <<EOF
Workspace_Dimensions:
  -
    - -0.05
    - 0.05
  -
    - -0.05
    - 0.05
  -
    - -0.05
    - 0.05
EOF
}

# Three dipoles of 1e-6 T m^3/A 0.1 m from the centre on -x, -y and -z, each pointing at it (the x axis given
# unnormalised: the reader normalises it). At the centre each makes 2 c / r^3 = 2 mT/A along its axis and nothing
# else: the actuation matrix is 2 mT/A times the identity, and B = (20, -10, 5) mT takes (10, -5, 2.5) A.
AXES="$WORK/axes.yaml"
{
  printf 'System_Name: Axes\nCoil_List:\n  - Coil_x\n  - Coil_y\n  - Coil_z\n'
  coil Coil_x 1.0e-6 -0.1 0 0 2 0 0
  coil Coil_y 1.0e-6 0 -0.1 0 0 1 0
  coil Coil_z 1.0e-6 0 0 -0.1 0 0 1
  workspace
} >"$AXES"
printf 'max_currents:\n  - 35\n  - 35\n  - 35\n' >"$WORK/axes_limits.yaml"
# The same currents under a power limit of 2000 W over 5 ohm per coil: one coil alone carries at most 20 A.
printf 'max_currents:\n  - 35\n  - 35\n  - 35\ncoil_resistances:\n  - 5\n  - 5\n  - 5\nmax_power: 2000\n' \
  >"$WORK/axes_power.yaml"
O=(--at-m 0,0,0)

run currents --system "$AXES" --limits "$WORK/axes_limits.yaml" "${O[@]}" --field-mT 20,-10,5 --json
expect_rc 0 "currents of (20, -10, 5) mT at the centre of the axes"
check_py "j['feasible'] and all(abs(a - b) <= 1e-12 for a, b in zip(j['currents_A'], [10, -5, 2.5]))" \
  "axes: the currents are B / (2 mT/A), (10, -5, 2.5) A"
check_py "all(abs(a - b) <= 1e-9 for a, b in zip(j['field_vector_mT'], [20, -10, 5]))" \
  "axes: field_vector_mT is the forward model of the currents, the field asked for"
check_py "j['coil_names'] == ['Coil_x', 'Coil_y', 'Coil_z'] and j['system'] == 'Axes' and j['max_currents_A'] == [35, 35, 35]" \
  "axes: the coils, the system's name and the limits"
check_py "j['in_workspace'] and 'warning' not in j and not j['zero_gradient'] and j['at_m'] == [0, 0, 0]" \
  "axes: inside the workspace, no warning"
# The largest field along (20, -10, 5): the first coil to reach 35 A is Coil_x, at t = 70 mT * |B| / 20 mT.
check_py "abs(j['max_field_mT'] - 70 * math.sqrt(525) / 20) <= 1e-9" "axes: the largest feasible field along B, 3.5 |B|"
# The gradient of the three dipoles at the centre, written out.
check_py "(lambda d: all(abs(a - b * 1000) <= 1e-9 for a, b in zip(j['gradient_mT_per_m'], d.rows([[sum(c * g[k][l] for c, g in zip(j['currents_A'], [d.gradient(1e-6, s, z, [0, 0, 0]) for s, z in [([-0.1, 0, 0], [1, 0, 0]), ([0, -0.1, 0], [0, 1, 0]), ([0, 0, -0.1], [0, 0, 1])]])) for l in range(3)] for k in range(3)]))))(__import__('dipole'))" \
  "axes: the gradient rows are the dipoles' gradient"
save axes

# mscr field of those currents gives the field back, and agrees with the currents' gradient.
run field --system "$AXES" --currents-A "$(py "','.join(repr(x) for x in j['currents_A'])")" "${O[@]}" --json
expect_rc 0 "field of the currents of (20, -10, 5) mT"
save axes_field
check axes,axes_field "all(abs(a - b) <= 1e-12 for a, b in zip(axes['field_vector_mT'] + axes['gradient_mT_per_m'], axes_field['field_vector_mT'] + axes_field['gradient_mT_per_m']))" \
  "field of the currents: the field and gradient of currents"

# Closed forms of the limits. Along x the box gives 35 A * 2 mT/A = 70 mT; along (1, 1, 0) both coils reach 35 A at
# 70 sqrt(2) mT.
run currents --system "$AXES" --limits "$WORK/axes_limits.yaml" "${O[@]}" --field-mT 70,0,0 --json
expect_rc 0 "70 mT along x: at the limit"
check_py "j['feasible'] and abs(j['currents_A'][0] - 35) <= 1e-9 and abs(j['max_field_mT'] - 70) <= 1e-9" \
  "70 mT along x: 35 A, the largest field 70 mT"
run currents --system "$AXES" --limits "$WORK/axes_limits.yaml" "${O[@]}" --field-mT 30,30,0 --json
check_py "abs(j['max_field_mT'] - 70 * math.sqrt(2)) <= 1e-9" "along (1, 1, 0): the largest field 70 sqrt(2) mT"
# With the power limit, along x: 5 ohm * I^2 <= 2000 W, I <= 20 A, 40 mT.
run currents --system "$AXES" --limits "$WORK/axes_power.yaml" "${O[@]}" --field-mT 30,0,0 --json
expect_rc 0 "30 mT along x under the power limit"
check_py "j['feasible'] and abs(j['currents_A'][0] - 15) <= 1e-9 and abs(j['max_field_mT'] - 40) <= 1e-6" \
  "power limit along x: 15 A, the largest field 40 mT"
# Along (1, 1, 1): 3 * 5 I^2 <= 2000, I <= sqrt(2000 / 15) A per coil, a field of 2 sqrt(3) I mT.
run currents --system "$AXES" --limits "$WORK/axes_power.yaml" "${O[@]}" --field-mT 1,1,1 --json
check_py "abs(j['max_field_mT'] - 2 * math.sqrt(3) * math.sqrt(2000 / 15)) <= 1e-6" \
  "power limit along (1, 1, 1): 2 sqrt(3) sqrt(2000/15) mT"

# Beyond the coils: exit 1, one line on stderr with the largest feasible field, and the answer on stdout.
beyond() {
  local what=$1 max=$2
  shift 2
  run "$@"
  local lines
  lines=$(wc -l <"$WORK/err")
  if [ "$RC" -ne 1 ]; then
    fail "$what: exit $RC, expected 1; stderr: $(head -c 300 "$WORK/err")"
  elif [ "$lines" -ne 1 ] || ! grep -q "^mscr currents: .*beyond.* $max mT" "$WORK/err"; then
    fail "$what: stderr is not one line naming the largest field $max mT: $(head -c 300 "$WORK/err")"
  else
    pass
  fi
}
beyond "80 mT along x" 70 currents --system "$AXES" --limits "$WORK/axes_limits.yaml" "${O[@]}" --field-mT 80,0,0 --json
check_py "not j['feasible'] and j['currents_A'] is None and abs(j['max_field_mT'] - 70) <= 1e-9 and '70 mT' in j['message']" \
  "80 mT along x: not feasible, no currents, the largest field 70 mT in the answer"
beyond "50 mT along x under the power limit" 40 currents --system "$AXES" --limits "$WORK/axes_power.yaml" "${O[@]}" \
  --field-mT 50,0,0
if grep -q "beyond the coils: the largest feasible field along it is 40 mT" "$WORK/out"; then pass; else
  fail "50 mT under the power limit, text: $(cat "$WORK/out")"
fi
# Without a limits file nothing is beyond: 500 mT along x takes 250 A.
run currents --system "$AXES" "${O[@]}" --field-mT 500,0,0 --json
expect_rc 0 "500 mT without limits"
check_py "abs(j['currents_A'][0] - 250) <= 1e-9 and j['max_field_mT'] is None and j['max_currents_A'] == [None] * 3" \
  "without limits: 250 A, no largest field (null), no limits"

# One dipole off its axis against the closed form: a coil of 3e-7 T m^3/A at (0.02, -0.08, 0.05) with its axis along
# (0.3, 0.5, -0.8), 7 A, at (0.01, 0.015, -0.02) m; a second coil carries 0 A.
ONE="$WORK/one.yaml"
{
  printf 'System_Name: One dipole\nCoil_List:\n  - Coil_A\n  - Coil_B\n'
  coil Coil_A 3.0e-7 0.02 -0.08 0.05 0.3 0.5 -0.8
  coil Coil_B 5.0e-7 0.1 0.1 0.1 0 0 1
  workspace
} >"$ONE"
run field --system "$ONE" --currents-A 7,0 --at-m 0.01,0.015,-0.02 --json
expect_rc 0 "field of one dipole"
D1="__import__('dipole')"
check_py "all(abs(a - 7000 * b) <= 1e-12 * 7000 * 0.01 for a, b in zip(j['field_vector_mT'], $D1.field(3e-7, [0.02, -0.08, 0.05], [0.3, 0.5, -0.8], [0.01, 0.015, -0.02])))" \
  "one dipole: c I / r^3 (3 (z.r^) r^ - z)"
check_py "all(abs(a - 7000 * b) <= 1e-12 * 7000 * 1 for a, b in zip(j['gradient_mT_per_m'], $D1.rows($D1.gradient(3e-7, [0.02, -0.08, 0.05], [0.3, 0.5, -0.8], [0.01, 0.015, -0.02]))))" \
  "one dipole: its gradient rows"
check_py "j['in_workspace'] and j['coil_names'] == ['Coil_A', 'Coil_B'] and j['system'] == 'One dipole' and j['currents_A'] == [7, 0]" \
  "one dipole: the answer's members"
# Superposition: the second coil alone and both together.
run field --system "$ONE" --currents-A 0,-3 --at-m 0.01,0.015,-0.02 --json
save b_alone
run field --system "$ONE" --currents-A 7,0 --at-m 0.01,0.015,-0.02 --json
save a_alone
run field --system "$ONE" --currents-A 7,-3 --at-m 0.01,0.015,-0.02 --json
save both
check a_alone,b_alone,both "all(abs(x + y - z) <= 1e-12 for x, y, z in zip(a_alone['field_vector_mT'] + a_alone['gradient_mT_per_m'], b_alone['field_vector_mT'] + b_alone['gradient_mT_per_m'], both['field_vector_mT'] + both['gradient_mT_per_m']))" \
  "superposition of two coils"
# Outside the workspace: the answer, with a warning.
run field --system "$ONE" --currents-A 7,0 --at-m 0.01,0.015,-0.07 --json
expect_rc 0 "field outside the workspace"
check_py "not j['in_workspace'] and 'outside the workspace' in j['warning']" "outside the workspace: a warning"
run currents --system "$AXES" --at-m 0.06,0,0 --field-mT 10,0,0 --json
expect_rc 0 "currents outside the workspace"
check_py "not j['in_workspace'] and 'outside the workspace' in j['warning']" "currents outside the workspace: a warning"
run currents --system "$AXES" --at-m 0.06,0,0 --field-mT 10,0,0
if grep -q "^  warning: .*outside the workspace" "$WORK/out"; then pass; else fail "text warning: $(cat "$WORK/out")"; fi

# An offset coil: an interior order-1 term of coefficient c is the uniform field -c z [T], added to every answer.
OFF="$WORK/offset.yaml"
{
  printf 'System_Name: Axes with offset\nCoil_List:\n  - Coil_x\n  - Coil_y\n  - Field_Offset\n  - Coil_z\n'
  coil Coil_x 1.0e-6 -0.1 0 0 1 0 0
  coil Coil_y 1.0e-6 0 -0.1 0 0 1 0
  coil Coil_z 1.0e-6 0 0 -0.1 0 0 1
  printf 'Field_Offset:\n  Source_List:\n    - Src_0\n  Src_0:\n    A_Coeff:\n      - 0.004\n    B_Coeff: ~\n'
  printf '    Source_Direction:\n      - 0\n      - 1\n      - 0\n    Source_Position:\n      - 0\n      - 0\n      - 0\n'
  workspace
} >"$OFF"
run field --system "$OFF" --currents-A 0,0,0 "${O[@]}" --json
expect_rc 0 "field of no currents with an offset"
check_py "j['coil_names'] == ['Coil_x', 'Coil_y', 'Coil_z'] and all(abs(a - b) <= 1e-12 for a, b in zip(j['field_vector_mT'], [0, -4, 0]))" \
  "offset: not a coil, its field -c z = (0, -4, 0) mT"
run currents --system "$OFF" "${O[@]}" --field-mT 10,0,0 --json
check_py "all(abs(a - b) <= 1e-12 for a, b in zip(j['currents_A'], [5, 2, 0]))" "offset: the currents cancel it, (5, 2, 0) A"

# Eight dipoles around the workspace (positions and axes of no symmetry, so that the eight field-and-gradient rows
# are independent): the currents of a field give it back, with zero gradient when asked.
EIGHT="$WORK/eight.yaml"
"$PY" - "$EIGHT" <<'EOF'
import math, sys
coils = [((0.12, 0.01, -0.02), (-1, 0.1, 0.2)), ((-0.11, 0.03, 0.02), (1, -0.2, 0.1)),
         ((0.02, 0.13, 0.01), (0.1, -1, 0.3)), ((-0.03, -0.12, 0.04), (-0.2, 1, 0.1)),
         ((0.01, -0.02, 0.14), (0.3, 0.1, -1)), ((0.04, 0.02, -0.12), (0.1, 0.2, 1)),
         ((0.08, 0.08, 0.07), (-1, -1, -0.8)), ((-0.07, 0.09, -0.08), (1, -1.2, 1))]
with open(sys.argv[1], 'w') as f:
    f.write('System_Name: Eight\nCoil_List:\n' + ''.join('  - Coil_%d\n' % k for k in range(8)))
    for k, (s, z) in enumerate(coils):
        f.write('Coil_%d:\n  Source_List:\n    - Src_0\n  Src_0:\n    A_Coeff: ~\n    B_Coeff:\n      - 1.5e-6\n' % k)
        f.write('    Source_Direction:\n' + ''.join('      - %r\n' % x for x in z))
        f.write('    Source_Position:\n' + ''.join('      - %r\n' % x for x in s))
    f.write('Workspace_Dimensions:\n' + '  -\n    - -0.05\n    - 0.05\n' * 3)
EOF
round_trip() {
  local what=$1 system=$2 at=$3 b=$4
  shift 4
  run currents --system "$system" --at-m "$at" --field-mT "$b" "$@" --json
  expect_rc 0 "$what: currents"
  save rt_currents
  run field --system "$system" --currents-A "$("$PY" -c 'import json, sys; print(",".join(repr(x) for x in json.load(open(sys.argv[1]))["currents_A"]))' "$WORK/rt_currents.json")" --at-m "$at" --json
  expect_rc 0 "$what: field of the currents"
  save rt_field
  check rt_currents,rt_field "all(abs(a - b) <= 1e-9 for a, b in zip(rt_field['field_vector_mT'], [$b])) and rt_field['field_vector_mT'] == rt_currents['field_vector_mT']" \
    "$what: the field of the currents is the field asked for (to 1e-12 T)"
}
round_trip "eight, 20 mT at the centre" "$EIGHT" 0,0,0 20,0,0
round_trip "eight, (3, -12, 7) mT off the centre" "$EIGHT" 0.01,-0.02,0.015 3,-12,7
round_trip "eight, zero gradient" "$EIGHT" 0.01,-0.02,0.015 3,-12,7 --zero-gradient
check rt_field "all(abs(g) <= 1e-9 for g in rt_field['gradient_mT_per_m'])" "eight, zero gradient: the gradient of the currents is zero"
check rt_currents "rt_currents['zero_gradient']" "eight, zero gradient: said in the answer"
# Minimum norm: among the currents that make the field, those of the answer have the least norm, so any other has
# more; the currents of zero gradient make the same field and so have at least as much.
run currents --system "$EIGHT" --at-m 0.01,-0.02,0.015 --field-mT 3,-12,7 --json
save mn
check mn,rt_currents "sum(x * x for x in mn['currents_A']) <= sum(x * x for x in rt_currents['currents_A']) * (1 + 1e-12)" \
  "eight: the minimum-norm currents have no more norm than the zero-gradient ones"
round_trip "three axes, off the centre" "$AXES" 0.02,0.01,-0.03 5,5,-5

# The examples shipped in config/systems/, when they are there: the round trip at the centre of their workspace.
for example in "$SRC"/config/systems/*.yaml; do
  [ -f "$example" ] || continue
  case $example in *limits*) continue ;; esac
  limits="${example%.yaml}_limits.yaml"
  lim=()
  [ -f "$limits" ] && lim=(--limits "$limits")
  round_trip "$(basename "$example")" "$example" 0,0,0 10,-5,8 "${lim[@]}"
done

# Text output.
run currents --system "$AXES" --limits "$WORK/axes_limits.yaml" "${O[@]}" --field-mT 20,-10,5
expect_rc 0 "currents, text"
if grep -q "^  Coil_x *10 A  (limit 35 A)" "$WORK/out" && grep -q "^  field      (20, -10, 5) mT" "$WORK/out"; then pass; else
  fail "currents, text: $(cat "$WORK/out")"
fi
run field --system "$AXES" --currents-A 10,-5,2.5 "${O[@]}"
expect_rc 0 "field, text"
if grep -q "^  field      (20, -10, 5) mT" "$WORK/out" && grep -q "^  gradient   dBx/dx" "$WORK/out"; then pass; else
  fail "field, text: $(cat "$WORK/out")"
fi
run --help
if grep -q "^  currents " "$WORK/out" && grep -q "^  field " "$WORK/out"; then pass; else fail "mscr --help lists currents and field"; fi
run currents --help
expect_rc 0 "currents --help"

# Refusals: exit 2, one line naming the fault.
missing="$WORK/missing.yaml"
bad currents "$missing" --system "$missing" "${O[@]}" --field-mT 1,0,0
bad field "$missing" --system "$missing" "${O[@]}" --currents-A 1,2,3
bad currents "$missing" --system "$AXES" --limits "$missing" "${O[@]}" --field-mT 1,0,0
bad_system() {
  printf "$2" >"$WORK/$1"
  bad field "$3" --system "$WORK/$1" "${O[@]}" --currents-A 1
}
HEAD1='System_Name: Bad\nCoil_List:\n  - Coil_0\n'
SRC1='Coil_0:\n  Source_List:\n    - Src_0\n  Src_0:\n'
POS='    Source_Position:\n      - -0.1\n      - 0\n      - 0\n'
DIR='    Source_Direction:\n      - 1\n      - 0\n      - 0\n'
WS='Workspace_Dimensions:\n  -\n    - -0.05\n    - 0.05\n  -\n    - -0.05\n    - 0.05\n  -\n    - -0.05\n    - 0.05\n'
bad_system both.yaml "${HEAD1}${SRC1}    A_Coeff:\n      - 1.0e-6\n    B_Coeff:\n      - 1.0e-6\n${DIR}${POS}${WS}" both.yaml
bad_system neither.yaml "${HEAD1}${SRC1}    A_Coeff: ~\n    B_Coeff: ~\n${DIR}${POS}${WS}" neither.yaml
bad_system zero_direction.yaml "${HEAD1}${SRC1}    A_Coeff: ~\n    B_Coeff:\n      - 1.0e-6\n    Source_Direction:\n      - 0\n      - 0\n      - 0\n${POS}${WS}" zero_direction.yaml
bad_system nan.yaml "${HEAD1}${SRC1}    A_Coeff: ~\n    B_Coeff:\n      - .nan\n${DIR}${POS}${WS}" nan.yaml
bad_system no_block.yaml "${HEAD1}${WS}" no_block.yaml
bad_system no_sources.yaml "${HEAD1}Coil_0:\n  Source_List: []\n${WS}" no_sources.yaml
bad_system no_workspace.yaml "${HEAD1}${SRC1}    A_Coeff: ~\n    B_Coeff:\n      - 1.0e-6\n${DIR}${POS}" no_workspace.yaml
bad_system not_yaml.yaml 'System_Name: [\n' not_yaml.yaml
bad field "$WORK" --system "$WORK" "${O[@]}" --currents-A 1,2,3
printf 'max_currents:\n  - 35\n  - 35\n' >"$WORK/two_limits.yaml"
bad currents two_limits.yaml --system "$AXES" --limits "$WORK/two_limits.yaml" "${O[@]}" --field-mT 1,0,0
printf 'max_currents:\n  - 35\n  - -35\n  - 35\n' >"$WORK/negative_limits.yaml"
bad currents negative_limits.yaml --system "$AXES" --limits "$WORK/negative_limits.yaml" "${O[@]}" --field-mT 1,0,0
# Counts and numbers.
bad field "3 coils" --system "$AXES" "${O[@]}" --currents-A 1,2
bad field "3 coils" --system "$AXES" "${O[@]}" --currents-A 1,2,3,4
bad field nan --system "$AXES" "${O[@]}" --currents-A 1,nan,3
bad field "1,,3" --system "$AXES" "${O[@]}" --currents-A 1,,3
bad field "Coil_y" --system "$AXES" "${O[@]}" --currents-A 1,1e9,3
bad field --at-m --system "$AXES" --at-m 0,nan,0 --currents-A 1,2,3
bad field --at-m --system "$AXES" --at-m 0,0 --currents-A 1,2,3
bad field --at-m --system "$AXES" --at-m 0,0,100 --currents-A 1,2,3
bad currents --field-mT --system "$AXES" "${O[@]}" --field-mT nan,0,0
bad currents --field-mT --system "$AXES" "${O[@]}" --field-mT 1,0
bad currents --field-mT --system "$AXES" "${O[@]}" --field-mT 1e9,0,0
bad currents --field-mT --system "$AXES" "${O[@]}" --field-mT inf,0,0
bad currents --system "${O[@]}" --field-mT 1,0,0
bad currents --at-m --system "$AXES" --field-mT 1,0,0
bad currents --field-mT --system "$AXES" "${O[@]}"
bad field --currents-A --system "$AXES" "${O[@]}"
bad currents --bogus --system "$AXES" "${O[@]}" --field-mT 1,0,0 --bogus
bad currents --zero-gradient --system "$AXES" "${O[@]}" --field-mT 1,0,0 --zero-gradient=1
# Zero gradient needs eight coils; at a source the field is undefined.
bad currents "8" --system "$AXES" "${O[@]}" --field-mT 1,0,0 --zero-gradient
bad field "undefined" --system "$AXES" --at-m -0.1,0,0 --currents-A 1,2,3
bad currents "-0.1" --system "$AXES" --at-m -0.1,0,0 --field-mT 1,0,0

finish
