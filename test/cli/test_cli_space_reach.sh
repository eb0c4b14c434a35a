# Reach and maps in space through the command line, against the forward solves they invert: a target made by
# `mscr shape` at some field, azimuth and advance is reached, and `shape` at the answer lands on it; reach to press is
# checked by `mscr contact` from the answer; the workspace's volumes are Pappus's on its own outlines, and a range of
# advances covers the sets of its ends.
# Usage: bash test_cli_space_reach.sh <path-to-mscr> <source-dir>
MSCR=$1
SRC=$2
source "$(dirname "$0")/cli_lib.sh"

# shape_at ANSWER [FLAGS...]: the shape at a reach answer's field, azimuth and advance, saved as "again".
shape_at() {
  local a=$1
  shift
  local args
  args=$("$PY" -c 'import json, sys
j = json.load(open(sys.argv[1]))
print(repr(j["field_mT"]), repr(j["angle_deg"]), repr(j["azimuth_deg"]), repr(j["advance_m"]))' "$WORK/$a.json")
  set -- $args "$@"
  local b=$1 psi=$2 alpha=$3 s=$4
  shift 4
  run shape --design "$OPT" --field-mT "$b" --angle-deg "$psi" --azimuth-deg "$alpha" --advance-m "$s" "$@" --json
  save again
}

# target_of NAME: the tip of a saved shape as X,Y,Z.
target_of() {
  "$PY" -c 'import json, sys
j = json.load(open(sys.argv[1]))
print("%r,%r,%r" % (j["tip_x_m"], j["tip_y_m"], j["tip_z_m"]))' "$WORK/$1.json"
}

# A target made by shape at (B, psi, alpha, s) is reached at the advance s alone, and shape at the answer lands on it.
# The reach tolerance is 1e-6 m.
for case in "40 120 60 0.01" "30 -90 -130 0.004" "55 170 20 0" "25 60 150 0.012 --shaft-rigid"; do
  set -- $case
  B=$1 PSI=$2 ALPHA=$3 S=$4
  shift 4
  run shape --design "$OPT" --field-mT "$B" --angle-deg "$PSI" --azimuth-deg "$ALPHA" --advance-m "$S" "$@" --json
  save made
  T=$(target_of made)
  run reach --design "$OPT" --target-m "$T" --advance-range-m "$S,$S" "$@" --json
  expect_rc 0 "reach the tip of $B mT, $PSI deg, azimuth $ALPHA deg, advance $S m"
  save answer
  check answer "answer['reachable'] and answer['advance_m'] == $S and answer['advance_range_m'] == [$S, $S] and answer['distance_m'] <= 1e-6" \
    "$case: reached at the advance $S m"
  check answer,made "abs(answer['field_vector_mT'][1] * made['tip_z_m'] - answer['field_vector_mT'][2] * made['tip_y_m']) <= 1e-12 * answer['field_mT'] * math.hypot(made['tip_y_m'], made['tip_z_m'])" \
    "$case: the field lies in the target's bending plane"
  check answer "abs(math.hypot(*answer['field_vector_mT']) - answer['field_mT']) <= 1e-12 * answer['field_mT'] and answer['field_mT'] <= answer['max_field_mT']" \
    "$case: the field vector has the answer's strength, within the limit"
  shape_at answer "$@"
  expect_rc 0 "$case: shape at the answer"
  check again,answer "dist(tip(again), target(answer)) <= 1e-6 and dist(tip(again), tip(answer)) <= 1e-9 and again['elements'] == answer['elements']" \
    "$case: shape at the answer lands on the target"
  check again "again['stable']" "$case: the answer's state is stable in 3-D"
done

# --advance-m S is the range S,S, and so is a design file's advance.
run shape --design "$OPT" --field-mT 40 --angle-deg 120 --azimuth-deg 60 --advance-m 0.01 --json
save made
T=$(target_of made)
run reach --design "$OPT" --target-m "$T" --advance-range-m 0.01,0.01 --json
save range
run reach --design "$OPT" --target-m "$T" --advance-m 0.01 --json
save flag
printf 'design: [0.2, 0, 1, 1, 1, 0, 1, 0, 1, 1]\nadvance: 0.01\n' >"$WORK/advanced.yaml"
run reach --design-file "$WORK/advanced.yaml" --target-m "$T" --json
save file
check range,flag,file "range == flag == file and range['reachable']" "--advance-m 0.01 and a design's advance are the range 0.01,0.01"

# A range of advances: the answer's advance lies in it, shape there lands on the target, and no advance of the range
# needs more field than the best one (the made advance, reached alone, is one of them).
for case in "40 120 60 0.008" "35 -150 10 0.003"; do
  set -- $case
  run shape --design "$OPT" --field-mT "$1" --angle-deg "$2" --azimuth-deg "$3" --advance-m "$4" --json
  save made
  T=$(target_of made)
  run reach --design "$OPT" --target-m "$T" --advance-range-m "$4,$4" --json
  save alone
  run reach --design "$OPT" --target-m "$T" --advance-range-m 0,0.02 --json
  expect_rc 0 "$case: reach over the advances 0 to 0.02 m"
  save answer
  check answer,alone "answer['reachable'] and 0 <= answer['advance_m'] <= 0.02 and answer['field_mT'] <= alone['field_mT'] + 1e-9" \
    "$case: the range's answer needs no more field than the advance $4 m alone"
  shape_at answer
  check again,answer "dist(tip(again), target(answer)) <= 1e-6 and again['stable']" \
    "$case: shape at the range's answer lands on the target, stable in 3-D"
done

# A target in the x-y plane given with Z = 0 is the planar answer: the same field, angle and tip, azimuth 0.
run shape --design "$OPT" --field-mT 40 --angle-deg 120 --json
save made
XY=$("$PY" -c 'import json, sys
j = json.load(open(sys.argv[1]))
print("%r,%r" % (j["tip_x_m"], j["tip_y_m"]))' "$WORK/made.json")
run reach --design "$OPT" --target-m "$XY" --json
save planar
run reach --design "$OPT" --target-m "$XY,0" --json
expect_rc 0 "reach $XY,0"
save spatial
check planar,spatial "spatial['azimuth_deg'] == 0 and spatial['advance_m'] == 0 and all(spatial[k] == planar[k] for k in ('reachable', 'field_mT', 'angle_deg', 'tip_x_m', 'tip_y_m', 'tip_angle_deg')) and spatial['tip_z_m'] == 0" \
  "a target with Z = 0 is the planar answer"
check planar "'first_guess' in planar and 'azimuth_deg' not in planar and 'advance_m' not in planar" \
  "a planar target X,Y keeps the planar answer's members"
# Turning the target about x turns the answer: the same field and advance, the azimuth of the target.
run shape --design "$OPT" --field-mT 40 --angle-deg 120 --advance-m 0.005 --json
save made
read -r T0 T60 < <("$PY" -c 'import json, math, sys
j = json.load(open(sys.argv[1]))
x, y = j["tip_x_m"], j["tip_y_m"]
print("%r,%r,0 %r,%r,%r" % (x, y, x, y * math.cos(math.pi / 3), y * math.sin(math.pi / 3)))' "$WORK/made.json")
run reach --design "$OPT" --target-m "$T0" --advance-range-m 0,0.01 --json
save turned0
run reach --design "$OPT" --target-m "$T60" --advance-range-m 0,0.01 --json
save turned60
check turned0,turned60 "turned0['reachable'] and turned60['reachable'] and abs(turned60['azimuth_deg'] - 60) <= 1e-9 and abs(turned60['field_mT'] - turned0['field_mT']) <= 1e-9 * turned0['field_mT'] and abs(turned60['advance_m'] - turned0['advance_m']) <= 1e-12 and abs(turned60['angle_deg'] - turned0['angle_deg']) <= 1e-9" \
  "a target turned by 60 deg about x: the same answer at azimuth 60 deg"

# Reach to press: contact at the answer's B1 and B2 presses with the force asked for, at the target.
run shape --design "$OPT" --field-mT 40 --angle-deg 120 --azimuth-deg 60 --advance-m 0.01 --json
save made
T=$(target_of made)
run reach --design "$OPT" --target-m "$T" --advance-range-m 0,0.02 --json
save free
run reach --design "$OPT" --target-m "$T" --advance-range-m 0,0.02 --press-N 0.1 --json
expect_rc 0 "reach to press with 0.1 N"
save press
check press,free "press['pressable'] and press['requested_force_N'] == 0.1 and press['reachable'] and press['field_mT'] <= press['press_field_mT'] <= press['max_field_mT'] and press['field_mT'] >= free['field_mT'] - 1e-9" \
  "reach to press: B1 <= B2 <= the limit, and no less field than the free reach"
read -r B1 B2 PSI ALPHA S < <("$PY" -c 'import json, sys
j = json.load(open(sys.argv[1]))
print(repr(j["field_mT"]), repr(j["press_field_mT"]), repr(j["angle_deg"]), repr(j["azimuth_deg"]), repr(j["advance_m"]))' "$WORK/press.json")
run contact --design "$OPT" --b1-mT "$B1" --b2-mT "$B2" --angle-deg "$PSI" --azimuth-deg "$ALPHA" --advance-m "$S" --json
expect_rc 0 "contact from the press answer"
save contact
check contact,press "abs(contact['force_N'] - 0.1) <= 1e-6 and abs(press['press_force_N'] - 0.1) <= 1e-6 and dist(tip(contact), target(press)) <= 1e-6" \
  "contact from the press answer presses with 0.1 N on the target"
# A force beyond the design: the answer reaches, cannot press, and gives the largest force, which contact confirms.
run reach --design "$OPT" --target-m "$T" --advance-range-m 0,0.02 --press-N 3 --json
expect_rc 1 "reach to press with 3 N"
save weak
check weak "weak['reachable'] and not weak['pressable'] and 0 < weak['press_force_N'] < 3 and 'message' in weak" \
  "3 N: reachable, not pressable, the best force below 3 N, with a message"
read -r B1 B2 PSI ALPHA S < <("$PY" -c 'import json, sys
j = json.load(open(sys.argv[1]))
print(repr(j["field_mT"]), repr(j["press_field_mT"]), repr(j["angle_deg"]), repr(j["azimuth_deg"]), repr(j["advance_m"]))' "$WORK/weak.json")
run contact --design "$OPT" --b1-mT "$B1" --b2-mT "$B2" --angle-deg "$PSI" --azimuth-deg "$ALPHA" --advance-m "$S" --json
save contact
check contact,weak "abs(contact['force_N'] - weak['press_force_N']) <= 1e-9 * weak['press_force_N']" \
  "3 N: contact at the answer's B2 gives the best force reported"
# Unreachable in space: exit 1, the nearest tip printed, and shape at its field gives that tip.
run reach --design "$OPT" --target-m 0.01,0.01,0.01 --json
expect_rc 1 "reach (0.01, 0.01, 0.01)"
save far
check far "not far['reachable'] and 'message' in far and abs(far['distance_m'] - dist(tip(far), target(far))) <= 1e-12 and far['distance_m'] > 1e-3" \
  "unreachable: the nearest tip and its distance"
shape_at far
check again,far "dist(tip(again), tip(far)) <= 1e-9" "unreachable: shape at the answer's field gives the nearest tip"

# The workspace: the volumes are 2 pi times the first moments of the outlines' parts above the axis (Pappus),
# computed here from the JSON outlines.
cat >"$WORK/moment.py" <<'EOF'
def upper(poly):
    """The part y >= 0 of a closed polygon (first point repeated last), clipped against the axis."""
    out = []
    for (x0, y0), (x1, y1) in zip(poly, poly[1:]):
        if y0 >= 0:
            out.append((x0, y0))
        if (y0 >= 0) != (y1 >= 0):
            out.append((x0 + y0 / (y0 - y1) * (x1 - x0), 0.0))
    return out + out[:1]
def moments(polys):
    """Area and first moment (integral y dA) of polygons, signed by orientation, by Green's theorem."""
    area = moment = 0.0
    for p in polys:
        for (x0, y0), (x1, y1) in zip(p, p[1:]):
            c = x0 * y1 - x1 * y0
            area += c / 2
            moment += c * (y0 + y1) / 6
    return area, moment
EOF
# pappus EXPRESSION DESCRIPTION: the expression on the saved answers, with upper and moments from moment.py.
pappus() {
  local v
  v=$("$PY" -c 'import json, math, sys
exec(open(sys.argv[1] + "/moment.py").read())
env = dict(globals())
for name in sys.argv[2].split(","):
    env[name] = json.load(open(sys.argv[1] + "/" + name + ".json"))
print(eval(sys.argv[3], env))' "$WORK" "$1" "$2" 2>&1)
  if [ "$v" = "True" ]; then pass; else fail "$3: '$2' is '$v'"; fi
}
GRID=(--field-step-mT 3 --angle-step-deg 3)
run workspace --design "$OPT" "${GRID[@]}" --json
expect_rc 0 "workspace on a 3 mT x 3 deg grid"
save plane
pappus plane "plane['reachable_outlines'] == 1 and abs(plane['reachable_volume_mm3'] - 2 * math.pi * moments([upper(plane['reachable_boundary'])])[1] * 1e9) <= 1e-9 * plane['reachable_volume_mm3']" \
  "the reachable volume is 2 pi times the first moment of the outline's upper half"
pappus plane "abs(plane['force_capable_volume_mm3'] - 2 * math.pi * moments([upper(p) for p in plane['force_capable_boundaries']])[1] * 1e9) <= 1e-9 * plane['force_capable_volume_mm3'] and 0 < plane['force_capable_volume_mm3'] < plane['reachable_volume_mm3']" \
  "the force-capable volume is 2 pi times the first moment of its outlines' upper halves"
# The set is symmetric about the axis: the upper half holds half of its area.
pappus plane "abs(moments([upper(plane['reachable_boundary'])])[0] * 1e6 - plane['reachable_area_mm2'] / 2) <= 0.01 * plane['reachable_area_mm2']" \
  "the upper half of the reachable set holds half its area"
# A single advance is --advance-m: the same map.
run workspace --design "$OPT" "${GRID[@]}" --advance-m 0.006 --json
save at6
run workspace --design "$OPT" "${GRID[@]}" --advance-range-m 0.006,0.006 --json
save point6
check at6,point6 "all(at6[k] == point6[k] for k in at6 if k != 'compute_s') and set(at6) == set(point6)" \
  "--advance-range-m 0.006,0.006 is --advance-m 0.006"
# A range: its section contains the sections of its two ends (to two outline accuracies), so its area is at least
# theirs, and its volume is Pappus's on its own outlines.
run workspace --design "$OPT" "${GRID[@]}" --advance-range-m 0,0.006 --advances 3 --plot "$WORK/section.svg" --json
expect_rc 0 "workspace over the advances 0 to 0.006 m"
save range
cat >>"$WORK/moment.py" <<'EOF'
def inside(polys, x, y):
    """Even-odd rule over all the polygons (holes are outside)."""
    c = False
    for p in polys:
        for (x0, y0), (x1, y1) in zip(p, p[1:]):
            if (y0 > y) != (y1 > y) and x < x0 + (y - y0) / (y1 - y0) * (x1 - x0):
                c = not c
    return c
def covered(polys, points, r):
    """Every point lies inside the polygons or within r of a point inside them (tried on eight neighbours)."""
    ring = [(r * math.cos(k * math.pi / 4), r * math.sin(k * math.pi / 4)) for k in range(8)]
    return all(inside(polys, x, y) or any(inside(polys, x + dx, y + dy) for dx, dy in ring) for x, y in points)
EOF
pappus range,plane "range['advance_range_m'] == [0, 0.006] and range['advances'] == 3 and range['section_reachable_area_mm2'] >= moments([upper(plane['reachable_boundary'])])[0] * 1e6" \
  "the range's section is at least as large as the upper half of the advance 0's set"
pappus range,plane "covered(range['section_reachable'], upper(plane['reachable_boundary'])[::5], 2 * range['outline_accuracy_m'] + 2 * plane['outline_accuracy_m'])" \
  "the range's section contains the advance 0's"
pappus range,at6 "covered(range['section_reachable'], upper(at6['reachable_boundary'])[::5], 2 * range['outline_accuracy_m'] + 2 * at6['outline_accuracy_m'])" \
  "the range's section contains the advance 0.006's"
pappus range "all(y >= 0 for p in range['section_reachable'] + range['section_force_capable'] for x, y in p)" \
  "the section lies in the half-plane rho >= 0"
pappus range "abs(range['reachable_volume_mm3'] - 2 * math.pi * moments(range['section_reachable'])[1] * 1e9) <= 1e-9 * range['reachable_volume_mm3'] and abs(range['section_reachable_area_mm2'] - moments(range['section_reachable'])[0] * 1e6) <= 1e-9 * range['section_reachable_area_mm2']" \
  "the range's volume and area are its outlines'"
pappus range "abs(range['force_capable_volume_mm3'] - 2 * math.pi * moments(range['section_force_capable'])[1] * 1e9) <= 1e-9 * range['force_capable_volume_mm3'] and 0 < range['section_force_capable_area_mm2'] <= range['section_reachable_area_mm2']" \
  "the range's force-capable section: Pappus's volume, inside the reachable area"
# The map and the reach agree: points of the section with a 1 mm disc around them inside it, turned to spread azimuths,
# are reached over the same range; points with such a disc outside it are not. The points are a low-discrepancy
# sequence over the section's bounding box, eight of each.
"$PY" -c 'import json, math, sys
exec(open(sys.argv[1] + "/moment.py").read())
polys = json.load(open(sys.argv[1] + "/range.json"))["section_reachable"]
done = {True: 0, False: 0}
for i in range(1, 2000):
    x, y, a = -0.03 + 0.08 * (i * 0.618034 % 1), 0.045 * (i * 0.414214 % 1), 2 * math.pi * (i * 0.732051 % 1)
    disc = [inside(polys, x, y)] + [inside(polys, x + 1e-3 * math.cos(k * math.pi / 4), y + 1e-3 * math.sin(k * math.pi / 4)) for k in range(8)]
    want = all(disc) if all(disc) or not any(disc) else None
    if want is None or done[want] == 8:
        continue
    done[want] += 1
    print("%d %r,%r,%r" % (want, x, y * math.cos(a), y * math.sin(a)))' "$WORK" >"$WORK/targets.txt"
if [ "$(grep -c '^1 ' "$WORK/targets.txt")" -eq 8 ] && [ "$(grep -c '^0 ' "$WORK/targets.txt")" -eq 8 ]; then pass
else fail "the section gave no eight points inside and eight outside: $(cat "$WORK/targets.txt")"; fi
while read -r want T; do
  run reach --design "$OPT" --target-m "$T" --advance-range-m 0,0.006 --json
  if [ "$want" = 1 ]; then expect_rc 0 "$T, 1 mm inside the section, is reached"
  else expect_rc 1 "$T, 1 mm outside the section, is not reached"; fi
done <"$WORK/targets.txt"
if "$PY" -c 'import sys, xml.dom.minidom; xml.dom.minidom.parse(sys.argv[1])' "$WORK/section.svg" 2>/dev/null &&
  grep -q "Section over the advances 0-6 mm" "$WORK/section.svg"; then pass
else fail "section.svg is not a well-formed drawing of the section"; fi

finish
