#!/usr/bin/env bash
# mscr reach, force and path with a navigation system (--system): the 3-D rod in the field the coils make along it,
# and --uniform for the uniform model of the field at the clamp. Against truth:
#  - a system whose field is exactly uniform (interior order-1 sources, 1 mT/A along x, y and z): the 3-D reach, reach
#    to press, force and path answer as --uniform does, to the tolerance, also with the clamp turned (the currents
#    then the clamp's field turned into the system's frame);
#  - the three-coil example (a field that changes along the catheter): the reach answer's currents put the tip of
#    mscr shape --system (an independent ramp from the straight rod) on the target within the reach tolerance, and
#    uniform_miss_m is the distance from the target to the tip of mscr shape --system with the uniform answer's
#    currents; with eight coils the currents are the least-norm ones of the clamp field (mscr currents) and hit
#    too; the reach to press's rise is the one mscr force finds from the same currents; the force answer's
#    currents are c times step 1's, its force the one asked for, its step-1 tip mscr shape's;
#  - paths (mscr_rod3_plan_compute: the planar planner's routes each followed in 3-D, chosen by the 3-D verdicts): in
#    the exactly uniform system every route's 3-D verdict is the uniform one and the 3-D tips are the planner's; the
#    turn through the axis (the field antiparallel to the clamp's tangent) is planned safe while the direct route
#    forced snaps in 3-D where its field crosses the axis; with three or eight coils the chosen route is safe in 3-D
#    and its last waypoint's 3-D tip is where mscr shape --system puts the rod in its currents; in the eight coils'
#    field a route safe in the uniform model snaps in 3-D and another one is chosen;
#  - every refusal: one line, the tool's exit codes.
# Usage: bash test_rod3_planning.sh <path-to-mscr> <source-dir>
MSCR=$1
SRC=$2
source "$(dirname "$0")/cli_lib.sh"

THREE="$SRC/config/systems/three_coils.yaml"
THREE_LIMITS="$SRC/config/systems/three_coils_limits.yaml"
D=(--design "$OPT")
TOL=1e-6 # the reach tolerance [m] (mscr_reach_spec_default)

run shape "${D[@]}" --field-mT 0 --angle-deg 0 --json
LENGTH=$(py "repr(j['tip_x_m'])")

# The uniform system (cli_lib.sh), 60 A each: 60 mT along each axis.
UNIFORM="$WORK/uniform.yaml"
uniform_system >"$UNIFORM"
printf 'max_currents: [60, 60, 60]\n' >"$WORK/uniform_limits.yaml"
U=(--system "$UNIFORM" --limits "$WORK/uniform_limits.yaml")

# ---------------------------------------------------------------------------------------------------------------------
# (a) Reach in a uniform system: the 3-D answer is the uniform one.

run shape "${D[@]}" --field-mT 20 --angle-deg 60 --azimuth-deg 30 --json
T="$(py "repr(j['tip_x_m'])"),$(py "repr(j['tip_y_m'])"),$(py "repr(j['tip_z_m'])")"
for extra in "" "--advance-range-m 0,0.01" "--press-N 0.05" "--clamp-rpy-deg 30,-20,45"; do
  # shellcheck disable=SC2086
  run reach "${D[@]}" --target-m "$T" "${U[@]}" $extra --json
  expect_rc 0 "uniform system, reach $extra"
  save r3
  # shellcheck disable=SC2086
  run reach "${D[@]}" --target-m "$T" "${U[@]}" $extra --uniform --json
  expect_rc 0 "uniform system, reach $extra --uniform"
  save ru
  check r3,ru "r3['model'] == 'rod3' and 'model' not in ru and r3['reachable'] and ru['reachable'] and r3['advance_m'] == ru['advance_m']" \
    "uniform system $extra: both reach, at the same advance"
  check r3,ru "dist(tip(r3), target(r3)) <= $TOL and r3['distance_m'] == dist(tip(r3), target(r3)) and dist(tip(r3), tip(ru)) <= 2 * $TOL" \
    "uniform system $extra: the 3-D tip on the target and on the uniform one, to the tolerance"
  check r3,ru "dist(r3['field_vector_mT'], ru['field_vector_mT']) <= 1e-6 * math.hypot(*ru['field_vector_mT']) and dist(r3['uniform_field_vector_mT'], ru['field_vector_mT']) <= 1e-12" \
    "uniform system $extra: the field at the clamp is the uniform answer's"
  check r3 "r3['uniform_error_m'] <= 1e-9 * $LENGTH and abs(r3['uniform_miss_m'] - r3['distance_m']) <= 1e-9 * $LENGTH" \
    "uniform system $extra: no uniform error, and the uniform answer's currents land where the 3-D ones do"
  check r3,ru "dist(r3['currents_A'], ru['currents_A']) <= 1e-6 * math.hypot(*ru['currents_A']) and dist(r3['uniform_currents_A'], ru['currents_A']) <= 1e-12" \
    "uniform system $extra: the currents are the uniform answer's"
done
# The clamp turned: the currents are R b (1 mT/A), R = Rz(yaw) Ry(pitch) Rx(roll) of the clamp.
cat >"$WORK/rpy.py" <<'EOF'
import math


def turned(v, roll, pitch, yaw):
    """R v with R = Rz(yaw) Ry(pitch) Rx(roll), angles in degrees."""
    r, p, y = (math.radians(a) for a in (roll, pitch, yaw))
    x = [v[0], math.cos(r) * v[1] - math.sin(r) * v[2], math.sin(r) * v[1] + math.cos(r) * v[2]]
    x = [math.cos(p) * x[0] + math.sin(p) * x[2], x[1], -math.sin(p) * x[0] + math.cos(p) * x[2]]
    return [math.cos(y) * x[0] - math.sin(y) * x[1], math.sin(y) * x[0] + math.cos(y) * x[1], x[2]]
EOF
check_py "j['clamp_rpy_deg'] == [30, -20, 45] and __import__('sys').path.insert(0, '$WORK') is None and math.dist(j['currents_A'], __import__('rpy').turned(j['field_vector_mT'], 30, -20, 45)) <= 1e-9" \
  "the clamp turned, --uniform: the currents are the clamp's field turned into the system's frame"
check r3 "math.dist(r3['currents_A'], __import__('sys').path.insert(0, '$WORK') or __import__('rpy').turned(r3['field_vector_mT'], 30, -20, 45)) <= 1e-9" \
  "the clamp turned: the 3-D answer's currents are its field at the clamp turned into the system's frame"

# Reach to press: the rise of the currents is the uniform B2.
run reach "${D[@]}" --target-m "$T" "${U[@]}" --press-N 0.05 --json
save p3
run reach "${D[@]}" --target-m "$T" "${U[@]}" --press-N 0.05 --uniform --json
save pu
check p3,pu "p3['pressable'] and pu['pressable'] and abs(p3['press_field_mT'] - pu['press_field_mT']) <= 1e-6 * pu['press_field_mT'] and abs(p3['press_force_N'] - 0.05) <= 1e-6 * 0.05" \
  "uniform system, reach to press: B2 is the uniform one, the force the one asked for"
check p3 "dist(p3['press_currents_A'], [p3['press_scale'] * i for i in p3['currents_A']]) <= 1e-12 * math.hypot(*p3['press_currents_A']) and abs(math.hypot(*p3['press_force_vector_N']) - p3['press_force_N']) <= 1e-15" \
  "reach to press: its currents are c times the reach's, its force the vector's size"
# Beyond the coils' limits: the largest rise is short of the force, exit 1 as the uniform model's.
run reach "${D[@]}" --target-m "$T" "${U[@]}" --press-N 5 --json
expect_rc 1 "uniform system, reach to press beyond the coils"
save p3
run reach "${D[@]}" --target-m "$T" "${U[@]}" --press-N 5 --uniform --json
expect_rc 1 "uniform system, reach to press beyond the coils, --uniform"
save pu
check p3,pu "p3['reachable'] and not p3['pressable'] and not pu['pressable'] and max(abs(i) for i in p3['press_currents_A']) == 60 and abs(p3['press_force_N'] - pu['press_force_N']) <= 1e-6 * pu['press_force_N'] and 'limits' in p3['message']" \
  "uniform system, reach to press beyond the coils: a current on its limit, the uniform model's largest force"

# ---------------------------------------------------------------------------------------------------------------------
# (b) Reach in the three coils' field: the currents put mscr shape's 3-D tip on the target.

# shellcheck disable=SC2054
S3=(--system "$THREE" --limits "$THREE_LIMITS" --clamp-at-m -0.015,0.003,0)
run shape "${D[@]}" "${S3[@]}" --field-mT 20 --angle-deg 86 --azimuth-deg 17 --json
expect_rc 0 "three coils: the target's shape"
T3="$(py "repr(j['tip_x_m'])"),$(py "repr(j['tip_y_m'])"),$(py "repr(j['tip_z_m'])")"
run reach "${D[@]}" --target-m "$T3" "${S3[@]}" --json
expect_rc 0 "three coils: reach with currents"
save t3
check t3 "t3['model'] == 'rod3' and t3['reachable'] and t3['distance_m'] <= $TOL and t3['stable'] is True and t3['solves'] >= 1 and t3['system'] == 'three_coils_example' and len(t3['currents_A']) == 3" \
  "three coils: reached, stable, with three currents"
check t3 "t3['uniform_miss_m'] > 100 * $TOL and t3['uniform_error_m'] > 100 * $TOL" \
  "three coils: the uniform model misses there (the case is one where it matters)"
I3=$("$PY" -c "import json; print(','.join(repr(x) for x in json.load(open('$WORK/t3.json'))['currents_A']))")
run shape "${D[@]}" "${S3[@]}" --currents-A "$I3" --json
expect_rc 0 "three coils: shape of the reach's currents"
save s3
check t3,s3 "dist(tip(s3), target(t3)) <= $TOL" "three coils: the reach's currents put mscr shape's 3-D tip on the target"
check t3,s3 "dist(s3['field_vector_mT'], t3['field_vector_mT']) <= 1e-9 * math.hypot(*t3['field_vector_mT']) and s3['uniform_tip_m'] == t3['uniform_tip_m']" \
  "three coils: the field at the clamp and the uniform tip for it are mscr shape's"
IU=$("$PY" -c "import json; print(','.join(repr(x) for x in json.load(open('$WORK/t3.json'))['uniform_currents_A']))")
run shape "${D[@]}" "${S3[@]}" --currents-A "$IU" --json
expect_rc 0 "three coils: shape of the uniform answer's currents"
save su
check t3,su "abs(t3['uniform_miss_m'] - dist(tip(su), target(t3))) <= 1e-9" \
  "three coils: uniform_miss_m is the distance of the uniform answer's 3-D tip to the target"
run reach "${D[@]}" --target-m "$T3" "${S3[@]}" --uniform --json
save tu
check t3,tu "dist(t3['uniform_field_vector_mT'], tu['field_vector_mT']) <= 1e-12 and t3['uniform_currents_A'] == tu['currents_A']" \
  "three coils: the uniform answer beside the 3-D one is --uniform's"

# More than three coils: the currents are the least-norm ones of the clamp field (mscr currents), and they hit.
EIGHT="$SRC/config/systems/eight_coils.yaml"
# shellcheck disable=SC2054
S8=(--system "$EIGHT" --limits "$SRC/config/systems/eight_coils_limits.yaml" --clamp-at-m 0.01,0,0)
run shape "${D[@]}" "${S8[@]}" --field-mT 20 --angle-deg 70 --azimuth-deg -20 --json
T8="$(py "repr(j['tip_x_m'])"),$(py "repr(j['tip_y_m'])"),$(py "repr(j['tip_z_m'])")"
run reach "${D[@]}" --target-m "$T8" "${S8[@]}" --json
expect_rc 0 "eight coils: reach with currents"
save e8
B8=$("$PY" -c "import json; print(','.join(repr(x) for x in json.load(open('$WORK/e8.json'))['field_vector_mT']))")
run currents "${S8[@]:0:4}" --at-m 0.01,0,0 --field-mT "$B8" --json
save c8
check e8,c8 "len(e8['currents_A']) == 8 and dist(e8['currents_A'], c8['currents_A']) <= 1e-9 * math.hypot(*c8['currents_A'])" \
  "eight coils: the reach's currents are the backward model's least-norm currents of its clamp field"
I8=$("$PY" -c "import json; print(','.join(repr(x) for x in json.load(open('$WORK/e8.json'))['currents_A']))")
run shape "${D[@]}" "${S8[@]}" --currents-A "$I8" --json
save s8
check e8,s8 "dist(tip(s8), target(e8)) <= $TOL" "eight coils: the reach's currents put mscr shape's 3-D tip on the target"

# Reach to press with a small force: the rise is the one mscr force finds from the same currents.
run reach "${D[@]}" --target-m "$T3" "${S3[@]}" --press-N 0.003 --json
expect_rc 0 "three coils: reach to press"
save tp
check tp "tp['pressable'] and abs(tp['press_force_N'] - 0.003) <= 1e-6 * 0.003 and dist(tp['press_currents_A'], [tp['press_scale'] * i for i in tp['currents_A']]) <= 1e-12 * math.hypot(*tp['press_currents_A'])" \
  "three coils, reach to press: the force asked for, with c times the currents"
IP=$("$PY" -c "import json; print(','.join(repr(x) for x in json.load(open('$WORK/tp.json'))['currents_A']))")
run force "${D[@]}" "${S3[@]}" --currents-A "$IP" --force-N 0.003 --json
expect_rc 0 "three coils: force from the reach's currents"
save fp
check tp,fp "abs(fp['press_scale'] - tp['press_scale']) <= 1e-6 * tp['press_scale'] and dist(fp['force_vector_N'], tp['press_force_vector_N']) <= 1e-6 * 0.003" \
  "three coils: mscr force from the reach's currents rises by the same c, with the same force"

# ---------------------------------------------------------------------------------------------------------------------
# (c) Force: B2 as a rise of the step-1 currents.

run force "${D[@]}" "${S3[@]}" --b1-mT 20 --angle-deg 86 --azimuth-deg 17 --force-N 0.003 --json
expect_rc 0 "three coils: force"
save f3
check f3 "f3['model'] == 'rod3' and f3['attainable'] and f3['press_scale'] >= 1 and dist(f3['currents_A'], [f3['press_scale'] * i for i in f3['step1_currents_A']]) <= 1e-12 * math.hypot(*f3['currents_A'])" \
  "three coils, force: the currents are c times step 1's"
check f3 "abs(f3['force_N'] - 0.003) <= 1e-6 * 0.003 and abs(math.hypot(*f3['force_vector_N']) - f3['force_N']) <= 1e-15 and f3['force_vector_N'] == [f3['force_x_N'], f3['force_y_N'], f3['force_z_N']]" \
  "three coils, force: the force's size is the one asked for"
check f3 "abs(f3['b1_mT'] - 20) <= 1e-9 and abs(f3['b2_mT'] / f3['b1_mT'] - f3['press_scale']) <= 1e-3" \
  "three coils, force: step 1's field at the clamp is the flags', B2 about c times it"
IF=$("$PY" -c "import json; print(','.join(repr(x) for x in json.load(open('$WORK/f3.json'))['step1_currents_A']))")
run shape "${D[@]}" "${S3[@]}" --currents-A "$IF" --json
save fs
# (The uniform model takes the flags' field here and the currents' there: the same field, to rounding.)
check f3,fs "tip(f3) == tip(fs) and dist(f3['uniform_tip_m'], fs['uniform_tip_m']) <= 1e-12 and abs(f3['uniform_error_m'] - fs['uniform_error_m']) <= 1e-12" \
  "three coils, force: the step-1 tip and the uniform one are mscr shape's of step 1's currents"
run force "${D[@]}" "${S3[@]}" --b1-mT 20 --angle-deg 86 --azimuth-deg 17 --force-N 0.003 --uniform --json
save fu
check f3,fu "f3['uniform_b2_mT'] == fu['b2_mT'] and f3['uniform_force_vector_N'] == fu['force_vector_N'] and f3['uniform_attainable'] == fu['attainable'] and 'model' not in fu" \
  "three coils, force: the uniform answer beside the 3-D one is --uniform's"
run force "${D[@]}" "${S3[@]}" --b1-mT 20 --angle-deg 86 --azimuth-deg 17 --force-N 1 --json
expect_rc 1 "three coils: a force beyond the coils"
check_py "not j['attainable'] and max(abs(i) / m for i, m in zip(j['currents_A'], [35, 35, 35])) >= 1 - 1e-12 and j['force_N'] < 1 and 'limits' in j['message']" \
  "three coils: beyond the coils, the largest rise (a current on its limit) and the force it gives"

# In the uniform system: the 3-D force is the uniform one; the currents given are the field at the clamp.
run force "${D[@]}" "${U[@]}" --b1-mT 20 --angle-deg 60 --azimuth-deg 30 --force-N 0.05 --json
expect_rc 0 "uniform system: force"
save f3
run force "${D[@]}" "${U[@]}" --b1-mT 20 --angle-deg 60 --azimuth-deg 30 --force-N 0.05 --uniform --json
save fu
check f3,fu "abs(f3['b2_mT'] - fu['b2_mT']) <= 1e-6 * fu['b2_mT'] and dist(f3['force_vector_N'], fu['force_vector_N']) <= 1e-6 * 0.05 and f3['uniform_error_m'] <= 1e-9 * $LENGTH" \
  "uniform system, force: B2 and the 3-D force are the uniform model's"
IF=$("$PY" -c "import json; print(','.join(repr(x) for x in json.load(open('$WORK/f3.json'))['step1_currents_A']))")
run force "${D[@]}" "${U[@]}" --currents-A "$IF" --force-N 0.05 --json
expect_rc 0 "uniform system: force from currents"
save fc
check f3,fc "abs(fc['press_scale'] - f3['press_scale']) <= 1e-9 * f3['press_scale'] and abs(fc['b1_mT'] - 20) <= 1e-9" \
  "uniform system: force from the currents of the field is force from the field"

# ---------------------------------------------------------------------------------------------------------------------
# (d) Paths planned in 3-D (mscr_rod3_plan_compute: each of the planar planner's routes followed in 3-D, the route
# chosen by the 3-D verdicts).

# Beside the axis: no snap, every route's 3-D verdict the uniform one, every waypoint's 3-D tip the planner's.
run path "${D[@]}" "${U[@]}" --from-field-mT 20 --from-angle-deg 60 --to-field-mT 20 --to-angle-deg 120 --json
expect_rc 0 "uniform system: a path beside the axis"
check_py "j['model'] == 'rod3' and j['safe'] and j['uniform_safe'] and j['arrived'] and j['uniform_arrived'] and j['snap'] is None and j['uniform_snap'] is None and j['solves'] >= len(j['waypoints'])" \
  "uniform system, a path beside the axis: safe in 3-D too, no snap"
check_py "len(j['routes_3d']) == 4 and all(r['safe'] == r['uniform_safe'] and not r['snapped'] for r in j['routes_3d'])" \
  "uniform system, a path beside the axis: every route's 3-D verdict is the uniform one"
check_py "[r['route'] for r in j['routes_3d'] if r['chosen']] == [j['route']] and min(r['duration_s'] for r in j['routes_3d'] if r['safe']) == j['duration_s']" \
  "uniform system, a path beside the axis: the route chosen is the fastest one safe in 3-D"
check_py "all(math.dist(w['tip_m'], w['uniform_tip_m']) <= 1e-9 * $LENGTH for w in j['waypoints']) and math.dist(j['arrival_tip_m'], j['uniform_arrival_tip_m']) <= 1e-9 * $LENGTH and math.dist(j['goal_tip_m'], j['uniform_goal_tip_m']) <= 1e-9 * $LENGTH and j['end_tip_m'] == j['arrival_tip_m']" \
  "uniform system, a path beside the axis: the 3-D tips, the arrival and the goal's tip are the planner's"
# Through the axis (from 170 to -170 degrees): the routes that cross the axis (direct, great-circle) snap out of the
# plane in the uniform model and in 3-D; the turn is planned safe by another route, the same in both models.
run path "${D[@]}" "${U[@]}" --from-field-mT 20 --from-angle-deg 170 --to-field-mT 20 --to-angle-deg -170 --json
expect_rc 0 "uniform system: the turn through the axis"
save ta
check ta "ta['safe'] and ta['uniform_safe'] and ta['route'] in ('azimuth', 'low-field') and ta['snap'] is None and len(ta['routes_3d']) == 4 and all(r['safe'] == r['uniform_safe'] for r in ta['routes_3d'])" \
  "uniform system, through the axis: planned safe, every route's 3-D verdict the uniform one"
check ta "all(r['snapped'] and not r['safe'] and r['snap_leg'] == r['waypoints_reached'] - 1 for r in ta['routes_3d'] if r['route'] in ('direct', 'great-circle')) and not any(r['snapped'] for r in ta['routes_3d'] if r['route'] in ('azimuth', 'low-field'))" \
  "uniform system, through the axis: direct and great-circle snap in 3-D past their last waypoint, the others do not"
check ta "all(math.dist(w['tip_m'], w['uniform_tip_m']) <= 1e-9 * $LENGTH for w in ta['waypoints'])" \
  "uniform system, through the axis: the chosen route's 3-D tips are the planner's"
# The direct route forced: unsafe, its 3-D snap reported where the field crosses the axis.
run path "${D[@]}" "${U[@]}" --from-field-mT 20 --from-angle-deg 170 --to-field-mT 20 --to-angle-deg -170 --route direct --json
expect_rc 1 "uniform system: the direct route through the axis"
save td
check td "not td['safe'] and not td['uniform_safe'] and not td['arrived'] and td['route'] == 'direct' and td['uniform_snap']['kind'] == 'out_of_plane' and td['snap'] is not None and td['snap']['leg'] == len(td['waypoints']) - 1" \
  "uniform system, the direct route: the 3-D rod snaps too, past the planner's last waypoint"
check td "[(r['route'], r['snapped'], r['snap_leg'], r['snap_fraction']) for r in td['routes_3d']] == [('direct', True, td['snap']['leg'], td['snap']['fraction'])] and td['snap']['fraction'] == td['snap']['snap_fraction'] and 0 <= td['snap']['fraction'] <= 1" \
  "uniform system, the direct route: routes_3d is the one route, with the snap's leg and fraction"
# On the straight line from 20 mT at 170 degrees to 20 mT at -170 degrees (1 mT per ampere) the field crosses the axis
# at (20 cos 170 deg, 0, 0) mT.
check td "dist(td['snap']['currents_A'], [20 * math.cos(math.radians(170)), 0, 0]) <= 1e-3 and abs(td['snap']['t_s'] - td['uniform_snap']['t_s']) <= td['waypoints'][-1]['t_s'] - td['waypoints'][-2]['t_s']" \
  "uniform system, the direct route: the 3-D snap is where the field crosses the axis, at the planner's time within a leg"
check td "td['snap']['tip_m'] == td['end_tip_m'] and dist(td['end_tip_m'], td['uniform_snap']['tip_m']) <= 1e-5 * $LENGTH and all(math.dist(w['tip_m'], w['uniform_tip_m']) <= 1e-9 * $LENGTH for w in td['waypoints'])" \
  "uniform system, the direct route: up to the snap the 3-D tips are the planner's"
# The three coils: the chosen route is safe in 3-D, and its last waypoint's 3-D tip is where mscr shape puts the rod
# in its currents.
run path "${D[@]}" "${S3[@]}" --from-field-mT 15 --from-angle-deg 60 --to-field-mT 15 --to-angle-deg 100 --json
expect_rc 0 "three coils: a path"
save p3
check p3 "p3['safe'] and p3['arrived'] and p3['snap'] is None and all(len(w['currents_A']) == 3 for w in p3['waypoints']) and [r['safe'] for r in p3['routes_3d'] if r['chosen'] and r['route'] == p3['route']] == [True]" \
  "three coils: the chosen route is safe in 3-D"
IL=$("$PY" -c "import json; print(','.join(repr(x) for x in json.load(open('$WORK/p3.json'))['waypoints'][-1]['currents_A']))")
run shape "${D[@]}" "${S3[@]}" --currents-A "$IL" --json
save sl
check p3,sl "dist(p3['waypoints'][-1]['tip_m'], tip(sl)) <= 1e-9 and dist(p3['arrival_tip_m'], tip(sl)) <= 1e-9 and dist(p3['goal_tip_m'], tip(sl)) <= 1e-9 and dist(p3['uniform_arrival_tip_m'], sl['uniform_tip_m']) <= 1e-9 and dist(p3['arrival_tip_m'], p3['uniform_arrival_tip_m']) > 1e-4" \
  "three coils: the last waypoint's 3-D tip and the goal's are mscr shape's of the last currents, away from the planner's"
run path "${D[@]}" "${S3[@]}" --from-field-mT 15 --from-angle-deg 60 --to-field-mT 15 --to-angle-deg 100 --uniform --json
check_py "'model' not in j and 'routes_3d' not in j and j['safe'] and 'uniform_tip_m' not in j['waypoints'][0]" \
  "three coils, path --uniform: the planner alone"
# Eight coils (bench_rod3_plan's case: 20 mT, the clamp at (-15, 0, 0) mm, from psi 170 deg, alpha 0.2 rad to psi
# -170 deg, alpha 0.2 rad): the azimuth route is safe in the uniform model but snaps in 3-D, and low-field is chosen;
# its last waypoint's 3-D tip is mscr shape's of its currents.
ALPHA=$("$PY" -c "import math; print(repr(math.degrees(0.2)))")
# shellcheck disable=SC2054
S8P=(--system "$EIGHT" --limits "$SRC/config/systems/eight_coils_limits.yaml" --clamp-at-m -0.015,0,0)
run path "${D[@]}" "${S8P[@]}" --from-field-mT 20 --from-angle-deg 170 --from-azimuth-deg "$ALPHA" --to-field-mT 20 \
  --to-angle-deg -170 --to-azimuth-deg "$ALPHA" --json
expect_rc 0 "eight coils: the turn through the axis"
save p8
check p8 "[(r['uniform_safe'], r['safe'], r['snapped']) for r in p8['routes_3d'] if r['route'] == 'azimuth'] == [(True, False, True)]" \
  "eight coils: the azimuth route is safe in the uniform model and snaps in 3-D"
check p8 "p8['route'] == 'low-field' and p8['safe'] and p8['arrived'] and p8['snap'] is None and [r['route'] for r in p8['routes_3d'] if r['chosen']] == ['low-field'] and all(len(w['currents_A']) == 8 for w in p8['waypoints'])" \
  "eight coils: low-field is chosen, safe in 3-D"
IL=$("$PY" -c "import json; print(','.join(repr(x) for x in json.load(open('$WORK/p8.json'))['waypoints'][-1]['currents_A']))")
run shape "${D[@]}" "${S8P[@]}" --currents-A "$IL" --json
save s8l
check p8,s8l "dist(p8['waypoints'][-1]['tip_m'], tip(s8l)) <= 1e-9 and dist(p8['goal_tip_m'], tip(s8l)) <= 1e-9" \
  "eight coils: the last waypoint's 3-D tip is mscr shape's of its currents"

# ---------------------------------------------------------------------------------------------------------------------
# (e) Refusals.

bad reach "--uniform needs --system" "${D[@]}" --target-m "$T" --uniform
bad force "--uniform needs --system" "${D[@]}" --b1-mT 20 --angle-deg 60 --force-N 0.05 --uniform
bad path "--uniform needs --system" "${D[@]}" --from-field-mT 20 --from-angle-deg 60 --to-field-mT 20 --to-angle-deg 120 --uniform
bad reach "--clamp-rpy-deg needs --system" "${D[@]}" --target-m "$T" --clamp-rpy-deg 0,0,10
bad force "--currents-A needs --system" "${D[@]}" --force-N 0.05 --currents-A 1,2,3
bad reach "--clamp-rpy-deg" "${D[@]}" --target-m "$T" "${U[@]}" --clamp-rpy-deg 0,10
bad reach "--map" "${D[@]}" --target-m 0.02,0.01 "${U[@]}" --map
bad force "not both" "${D[@]}" "${U[@]}" --b1-mT 20 --angle-deg 60 --force-N 0.05 --currents-A 1,2,3
bad force "has 2 values but 'Uniform' has 3 coils" "${D[@]}" "${U[@]}" --force-N 0.05 --currents-A 1,2
bad force "--b1-mT" "${D[@]}" "${U[@]}" --force-N 0.05
bad path "--from-tip-angle-deg needs --uniform" "${D[@]}" "${U[@]}" --from-field-mT 20 --from-angle-deg 60 \
  --from-tip-angle-deg 30 --to-field-mT 20 --to-angle-deg 120
bad path "the 3-D follow takes a path at one advance" "${D[@]}" "${U[@]}" --from-field-mT 20 --from-angle-deg 60 \
  --to-field-mT 20 --to-angle-deg 60 --to-advance-m 0.005
# A path at one advance other than 0 is followed in 3-D on the advanced rod: on the uniform system as safe as in the
# uniform model, its goal tip the uniform one (1e-9 m).
run path "${D[@]}" "${U[@]}" --from-field-mT 20 --from-angle-deg 60 --from-advance-m 0.005 --to-field-mT 20 \
  --to-angle-deg 90 --json
if [ "$RC" -eq 0 ] && python3 - "$WORK/out" <<'PY'; then
import json, math, sys
d = json.load(open(sys.argv[1]))
g, u = d["goal_tip_m"], d["uniform_goal_tip_m"]
assert d["model"] == "rod3" and d["safe"] and d["uniform_safe"], d
assert math.dist(g, u) <= 1e-9, (g, u)
PY
  pass
else
  fail "a path at 5 mm of advance: exit $RC, stderr '$(cat "$WORK/err")', stdout '$(head -c 300 "$WORK/out")'"
fi
# Currents beyond the limits: the current-limit exit (1) with one line naming the coil and its limit.
run force "${D[@]}" "${U[@]}" --force-N 0.05 --currents-A 10,70,0 --json
if [ "$RC" -eq 1 ] && [ "$(wc -l <"$WORK/err")" -eq 1 ] && [ ! -s "$WORK/out" ] &&
  grep -qF "mscr force: --currents-A: the current 70 A of Coil_y is beyond its limit 60 A" "$WORK/err"; then
  pass
else
  fail "currents beyond the limits: exit $RC, stderr '$(cat "$WORK/err")', stdout '$(head -c 200 "$WORK/out")'"
fi

finish
