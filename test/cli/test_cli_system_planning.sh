#!/usr/bin/env bash
# Planning within a navigation system through the tool (--system, --limits, --clamp-at-m on reach and force, with
# --uniform: the uniform model of the field at the clamp, whose limits these check; path with the 3-D follow), against
# truth: the "axes" system of three dipoles 0.1 m from the centre on -x, -y, -z, each pointing at it, whose actuation
# at the centre is 2 mT/A times the identity: the currents of a field B are B / (2 mT/A), and with current limits
# I_k the largest field along a unit direction d is min_k 2 mT/A I_k / |d_k| (held 1e-9 below it by the planner).
# Limits that never bind leave the answers the ideal ones; limits that bind give exit 1 with CURRENT_LIMIT's message
# and a field at the limit; the currents reproduce the field through `mscr field`, also with the clamp moved off
# the centre; and the flags' refusals.
# Usage: bash test_cli_system_planning.sh <path-to-mscr> <source-dir>
MSCR=$1
SRC=$2
source "$(dirname "$0")/cli_lib.sh"

# A coil block of one exterior order-1 source: coil NAME C SX SY SZ ZX ZY ZZ.
coil() {
  printf '%s:\n  Source_List: [s]\n  s:\n    A_Coeff: ~\n    B_Coeff: [%s]\n    Source_Direction: [%s, %s, %s]\n' \
    "$1" "$2" "$6" "$7" "$8"
  printf '    Source_Position: [%s, %s, %s]\n' "$3" "$4" "$5"
}
AXES="$WORK/axes.yaml"
{
  printf 'System_Name: Axes\nCoil_List: [Coil_x, Coil_y, Coil_z]\n'
  coil Coil_x 1.0e-6 -0.1 0 0 1 0 0
  coil Coil_y 1.0e-6 0 -0.1 0 0 1 0
  coil Coil_z 1.0e-6 0 0 -0.1 0 0 1
  printf 'Workspace_Dimensions: [[-0.05, 0.05], [-0.05, 0.05], [-0.05, 0.05]]\n'
} >"$AXES"
# 45 A each: at least 90 mT in every direction, above the 80 mT maximum: never binds.
printf 'max_currents: [45, 45, 45]\n' >"$WORK/wide.yaml"
# 10 A on x and y: 20 mT along the axes, 28.3 mT at 45 degrees.
printf 'max_currents: [10, 10, 45]\n' >"$WORK/small.yaml"
D=(--design "$OPT")
# The target: the tip at 40 mT and 120 degrees.
run shape "${D[@]}" --field-mT 40 --angle-deg 120 --json
T="$(py "repr(j['tip_x_m'])"),$(py "repr(j['tip_y_m'])")"

run reach "${D[@]}" --target-m "$T" --json
expect_rc 0 "reach without a system"
save ideal
run reach "${D[@]}" --target-m "$T" --system "$AXES" --uniform --limits "$WORK/wide.yaml" --json
expect_rc 0 "reach with limits that never bind"
save wide
check ideal,wide "all(wide[k] == ideal[k] for k in ideal)" "limits that never bind: the ideal answer, every member"
check wide "wide['coil_names'] == ['Coil_x', 'Coil_y', 'Coil_z'] and wide['system'] == 'Axes' and wide['clamp_at_m'] == [0, 0, 0]" \
  "the coils' members"
check wide "all(abs(i - b / 2) <= 1e-9 for i, b in zip(wide['currents_A'], [wide['field_mT'] * math.cos(math.radians(wide['angle_deg'])), wide['field_mT'] * math.sin(math.radians(wide['angle_deg'])), 0]))" \
  "the currents are B / (2 mT/A)"
check wide "abs(wide['max_feasible_field_mT'] - 80) <= 1e-12" "the largest field along the answer: the maximum field"

# The small limits: about 40 mT at 120 degrees needs 10 A on x and 17 A on y; at most 2 * 10 / sin(120 deg) mT there.
run reach "${D[@]}" --target-m "$T" --system "$AXES" --uniform --limits "$WORK/small.yaml" --json
expect_rc 1 "reach beyond the coils"
save small
check small "not small['reachable'] and 'current limits' in small['message']" "reached only beyond the coils"
check small "abs(small['max_feasible_field_mT'] - (1 - 1e-9) * min(20 / abs(math.cos(math.radians(small['angle_deg']))), 20 / abs(math.sin(math.radians(small['angle_deg']))))) <= 1e-9" \
  "max_feasible_field_mT: the box's closed form along the answer's direction"
check small "small['field_mT'] <= small['max_feasible_field_mT'] and all(abs(i) <= 10 for i in small['currents_A'][:2])" \
  "the nearest feasible tip's field within the limits"
# Its tip is the shape of its field.
cp "$WORK/small.json" "$WORK/out"
B=$(py "repr(j['field_mT'])")
P=$(py "repr(j['angle_deg'])")
run shape "${D[@]}" --field-mT "$B" --angle-deg "$P" --json
save small_shape
check small,small_shape "abs(small_shape['tip_x_m'] - small['tip_x_m']) <= 1e-12 and abs(small_shape['tip_y_m'] - small['tip_y_m']) <= 1e-12" \
  "the nearest feasible tip is the shape of its field"
run reach "${D[@]}" --target-m "$T" --system "$AXES" --uniform --limits "$WORK/small.yaml"
expect_rc 1 "reach beyond the coils, text"
if grep -q "currents   Coil_x" "$WORK/out" && grep -q "feasible   at most" "$WORK/out"; then pass; else
  fail "the text answer names the currents and the largest field: $(cat "$WORK/out")"; fi

# In space, with the clamp moved: the currents reproduce the field vector through the forward model at the clamp.
run reach "${D[@]}" --target-m "$T,0.002" --system "$AXES" --uniform --limits "$WORK/wide.yaml" --clamp-at-m 0.02,0.01,0 --json
expect_rc 0 "reach in space with the clamp off the centre"
save moved
I=$(py "','.join(repr(x) for x in j['currents_A'])")
run field --system "$AXES" --currents-A "$I" --at-m 0.02,0.01,0 --json
save moved_field
check moved,moved_field "all(abs(a - b) <= 1e-9 for a, b in zip(moved['field_vector_mT'], moved_field['field_vector_mT']))" \
  "the currents make the answer's field at the clamp (forward model)"
check moved "moved['clamp_at_m'] == [0.02, 0.01, 0]" "clamp_at_m"

# Force: from 10 mT at 45 degrees, B2 capped at 2 * 10 / cos(45 deg) = 28.28 mT by the small limits.
F=(force "${D[@]}" --b1-mT 10 --angle-deg 45)
run "${F[@]}" --force-N 1 --json
expect_rc 1 "force of 1 N: unattainable"
save f_ideal
run "${F[@]}" --force-N 1 --json --system "$AXES" --uniform --limits "$WORK/small.yaml"
expect_rc 1 "force of 1 N with the small limits"
save f_small
check f_small "abs(f_small['b2_mT'] - (1 - 1e-9) * 20 * math.sqrt(2)) <= 1e-9 and f_small['max_feasible_field_mT'] == f_small['b2_mT']" \
  "B2 stops at the limit along the field"
check f_small "all(abs(i - b / 2) <= 1e-9 for i, b in zip(f_small['currents_A'], f_small['field_vector_mT'])) and max(abs(i) for i in f_small['currents_A']) <= 10" \
  "B2's currents are B2 / (2 mT/A), within the limits"
# A force between the largest within the limit and the largest up to 80 mT: beyond the coils.
R=$(python3 -c "import json; a = json.load(open('$WORK/f_small.json')); b = json.load(open('$WORK/f_ideal.json')); print(repr(0.5 * (a['force_N'] + b['force_N'])))")
run "${F[@]}" --force-N "$R" --json --system "$AXES" --uniform --limits "$WORK/small.yaml"
expect_rc 1 "a force only beyond the coils"
check_py "not j['attainable'] and 'current limits' in j['message']" "CURRENT_LIMIT's message"
run "${F[@]}" --force-N 0.02 --json
save f2_ideal
run "${F[@]}" --force-N 0.02 --json --system "$AXES" --uniform --limits "$WORK/wide.yaml"
expect_rc 0 "a force within the coils"
save f2_wide
check f2_ideal,f2_wide "all(f2_wide[k] == f2_ideal[k] for k in f2_ideal)" "limits that never bind: the ideal force answer"

# Paths: from 10 mT at -30 degrees to 10 mT at 30 degrees with Coil_x at 4.5 A (9 mT along x): the great circle
# passes 10 mT along x, beyond the coils; the direct line keeps Bx = 8.66 mT.
printf 'max_currents: [4.5, 45, 45]\n' >"$WORK/box.yaml"
PATH_ARGS=(path "${D[@]}" --from-field-mT 10 --from-angle-deg -30 --to-field-mT 10 --to-angle-deg 30 --system "$AXES"
  --limits "$WORK/box.yaml")
run "${PATH_ARGS[@]}" --route great-circle --json
expect_rc 1 "the great circle beyond the coils"
check_py "not j['safe'] and 'beyond the coils of Axes' in j['message'] and 'at most' in j['message']" \
  "refused with its first field beyond the coils and the largest field along it"
run "${PATH_ARGS[@]}" --json
expect_rc 0 "auto routes within the coils"
check_py "j['safe'] and j['route'] != 'great-circle' and 'great-circle' not in [r['route'] for r in j['routes_3d']]" \
  "a route within the coils, the great circle (beyond them) not followed in 3-D"
check_py "all(all(abs(i - b / 2) <= 1e-9 for i, b in zip(w['currents_A'], w['field_vector_mT'])) and abs(w['currents_A'][0]) <= 4.5 for w in j['waypoints'])" \
  "every waypoint's currents are its field / (2 mT/A), within the limits"
run "${PATH_ARGS[@]}" --json --max-current-rate-A-s 1
expect_rc 0 "a path under a current slew limit"
check_py "all(max(abs(a - b) for a, b in zip(w['currents_A'], v['currents_A'])) <= 1 * (w['t_s'] - v['t_s']) + 1e-9 for v, w in zip(j['waypoints'], j['waypoints'][1:]))" \
  "each step's currents change at most 1 A/s"
check_py "j['duration_s'] >= max(abs(a - b) for a, b in zip(j['waypoints'][0]['currents_A'], j['waypoints'][-1]['currents_A'])) - 1e-9" \
  "the path takes at least its largest current change at 1 A/s"
bad path "--max-current-rate-A-s needs --system" "${D[@]}" --from-field-mT 10 --from-angle-deg 0 --to-field-mT 10 \
  --to-angle-deg 30 --max-current-rate-A-s 1

# Workspace maps: the ideal map cut at the coils' limit (the core's test checks it sample by sample).
printf 'max_currents: [10, 5, 45]\n' >"$WORK/ws.yaml"
WS=(workspace "${D[@]}" --field-step-mT 4 --angle-step-deg 4 --json)
run "${WS[@]}"
save ws_ideal
run "${WS[@]}" --system "$AXES" --limits "$WORK/ws.yaml"
expect_rc 0 "a workspace map within the coils"
save ws_cut
check ws_ideal,ws_cut "0 < ws_cut['reachable_area_mm2'] < ws_ideal['reachable_area_mm2'] and ws_cut['samples_beyond_limits'] > 0 and ws_ideal.get('samples_beyond_limits') is None" \
  "the reachable set shrinks to the coils' limit, the samples beyond it counted"
check ws_cut "ws_cut['reachable_volume_mm3'] is None and ws_cut['system'] == 'Axes'" \
  "no solids of revolution with the coils (their limit is not symmetric about x)"
bad workspace "planar map only" "${D[@]}" --advance-range-m 0,0.01 --system "$AXES"

# Refusals.
bad reach "--limits needs --system" "${D[@]}" --target-m "$T" --limits "$WORK/wide.yaml"
bad reach "--clamp-at-m needs --system" "${D[@]}" --target-m "$T" --clamp-at-m 0,0,0
bad reach "--clamp-at-m" "${D[@]}" --target-m "$T" --system "$AXES" --clamp-at-m 0,0
bad force "unknown key" "${F[@]:1}" --force-N 0.02 --system "$AXES" --limits "$WORK/axes.yaml"
bad reach "nothing.yaml" "${D[@]}" --target-m "$T" --system "$WORK/nothing.yaml"

finish
