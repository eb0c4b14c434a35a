# The rod in space through the command line, against the symmetries and the explicit models they stand for: turning
# the bending plane by alpha turns every answer rigidly, (psi, alpha) and (-psi, alpha + 180) are the same field, a soft
# shaft of the unfilled matrix is a longer rod with unfilled leading voxels, a rigid shaft translates the rod, and
# `equilibria` lists the state that `shape` reaches, with both verdicts.
# Usage: bash test_cli_space.sh <path-to-mscr> <source-dir>
MSCR=$1
SRC=$2
source "$(dirname "$0")/cli_lib.sh"

# compare A B EXPRESSION DESCRIPTION: a python expression on a and b, the answers saved as A and B.
compare() {
  local v
  v=$("$PY" -c 'import json, math, sys
a = json.load(open(sys.argv[1]))
b = json.load(open(sys.argv[2]))
def rel(p, q):
    """Largest difference of two lists of points, relative to the largest coordinate."""
    scale = max(abs(c) for pt in p for c in pt)
    return max(abs(x - y) for pp, qq in zip(p, q) for x, y in zip(pp, qq)) / scale
print(eval(sys.argv[3]))' "$WORK/$1.json" "$WORK/$2.json" "$3" 2>&1)
  if [ "$v" = "True" ]; then pass; else fail "$4: '$3' is '$v'"; fi
}

# Azimuth 90 deg puts the planar y into z: the same shape, turned about x.
for fa in "45 180" "30 120" "60 -45"; do
  set -- $fa
  run shape --design "$OPT" --field-mT "$1" --angle-deg "$2" --json
  save plane
  run shape --design "$OPT" --field-mT "$1" --angle-deg "$2" --azimuth-deg 90 --json
  expect_rc 0 "shape at $1 mT, $2 deg, azimuth 90 deg"
  save turned
  compare plane turned "len(a['centerline']) == len(b['centerline']) and rel([[p[0], 0, p[1]] for p in a['centerline']], b['centerline']) <= 1e-12" \
    "$1 mT, $2 deg: azimuth 90 deg turns the centreline's y into z"
  compare plane turned "b['tip_z_m'] == a['tip_y_m'] and abs(b['tip_y_m']) <= 1e-12 * abs(a['tip_y_m']) and b['tip_x_m'] == a['tip_x_m']" \
    "$1 mT, $2 deg: azimuth 90 deg, the tip"
  compare plane turned "b['stable_in_plane'] == a['stable_in_plane'] and b['stable_out_of_plane'] == a['stable_out_of_plane']" \
    "$1 mT, $2 deg: the verdicts do not depend on the azimuth"
  compare plane turned "abs(b['field_vector_mT'][2] - a['field_vector_mT'][1]) <= 1e-12 * $1 and abs(b['field_vector_mT'][1]) <= 1e-12 * $1" \
    "$1 mT, $2 deg: the field turns with the plane"
done

# (psi, alpha) and (-psi, alpha + 180 deg) are one field: the same centreline in space.
for fa in "40 120 30" "25 60 -75" "70 -150 170"; do
  set -- $fa
  run shape --design "$OPT" --field-mT "$1" --angle-deg "$2" --azimuth-deg "$3" --json
  save one
  run shape --design "$OPT" --field-mT "$1" --angle-deg "$((-$2))" --azimuth-deg "$(($3 + 180))" --json
  expect_rc 0 "shape at $1 mT, $((-$2)) deg, azimuth $(($3 + 180)) deg"
  save other
  compare one other "rel(a['centerline'], b['centerline']) <= 1e-12" \
    "($2, $3) and ($((-$2)), $(($3 + 180))) deg: the same centreline to 1e-12"
  compare one other "max(abs(x - y) for x, y in zip(a['field_vector_mT'], b['field_vector_mT'])) <= 1e-12 * $1" \
    "($2, $3) and ($((-$2)), $(($3 + 180))) deg: the same field vector"
done

# The contact force turns with the plane too.
run contact --design "$OPT" --b1-mT 30 --b2-mT 70 --angle-deg 150 --json
save plane
run contact --design "$OPT" --b1-mT 30 --b2-mT 70 --angle-deg 150 --azimuth-deg 90 --json
save turned
compare plane turned "b['force_z_N'] == a['force_y_N'] and abs(b['force_y_N']) <= 1e-12 * abs(a['force_y_N']) and b['force_x_N'] == a['force_x_N'] and b['force_N'] == a['force_N']" \
  "contact at azimuth 90 deg: the force's y turns into z"

# A soft shaft of the unfilled matrix advanced by two voxels (6 mm) is the rod [0, 0, design] of L + 6 mm with
# K + 20 elements of the same length.
printf 'design: [0, 0, 0.2, 0, 1, 1, 1, 0, 1, 0, 1, 1]\nlength: 0.036\nelements: 120\n' >"$WORK/longer.yaml"
for fa in "20 90" "45 180" "60 -120"; do
  set -- $fa
  run shape --design "$OPT" --advance-m 0.006 --field-mT "$1" --angle-deg "$2" --json
  expect_rc 0 "shape advanced 6 mm at $1 mT, $2 deg"
  save advanced
  run shape --design-file "$WORK/longer.yaml" --field-mT "$1" --angle-deg "$2" --json
  save longer
  compare advanced longer "a['elements'] == b['elements'] == 120 and a['advance_m'] == 0.006 and abs(a['tip_x_m'] - b['tip_x_m']) <= 1e-10 and abs(a['tip_y_m'] - b['tip_y_m']) <= 1e-10" \
    "$1 mT, $2 deg: the soft shaft's tip is the longer rod's to 1e-10 m"
  compare advanced longer "a['stable'] == b['stable'] and abs(a['tip_angle_deg'] - b['tip_angle_deg']) <= 1e-8" \
    "$1 mT, $2 deg: the soft shaft's tip angle and verdict are the longer rod's"
done
run contact --design "$OPT" --advance-m 0.006 --b1-mT 30 --b2-mT 70 --angle-deg 150 --json
save advanced
run contact --design-file "$WORK/longer.yaml" --b1-mT 30 --b2-mT 70 --angle-deg 150 --json
save longer
compare advanced longer "abs(a['force_x_N'] - b['force_x_N']) <= 1e-9 and abs(a['force_y_N'] - b['force_y_N']) <= 1e-9" \
  "contact: the soft shaft presses as the longer rod does"
# The shaft from a design file is the shaft from the flags.
printf 'design: [0.2, 0, 1, 1, 1, 0, 1, 0, 1, 1]\nadvance: 0.006\nshaft_shear_modulus: 2e5\nshaft_diameter: 0.0025\n' \
  >"$WORK/shaft.yaml"
run shape --design-file "$WORK/shaft.yaml" --field-mT 45 --angle-deg 150 --json
save file
run shape --design "$OPT" --advance-m 0.006 --shaft-shear-modulus-Pa 2e5 --shaft-diameter-m 0.0025 --field-mT 45 \
  --angle-deg 150 --json
if cmp -s "$WORK/out" "$WORK/file.json"; then pass; else fail "a shaft from the design file differs from the same flags"; fi
# A softer, thinner shaft bends further than the default one under the same field.
run shape --design "$OPT" --advance-m 0.006 --field-mT 45 --angle-deg 150 --json
save default_shaft
compare default_shaft file "abs(b['tip_angle_deg']) > abs(a['tip_angle_deg'])" "a softer, thinner shaft turns the tip further"

# A rigid shaft translates the rod by s along x.
for fa in "20 90" "45 180"; do
  set -- $fa
  run shape --design "$OPT" --field-mT "$1" --angle-deg "$2" --azimuth-deg 30 --json
  save plain
  run shape --design "$OPT" --shaft-rigid --advance-m 0.0123 --field-mT "$1" --angle-deg "$2" --azimuth-deg 30 --json
  expect_rc 0 "shape on a rigid shaft at $1 mT, $2 deg"
  save moved
  compare plain moved "abs(b['tip_x_m'] - a['tip_x_m'] - 0.0123) <= 1e-15 and b['tip_y_m'] == a['tip_y_m'] and b['tip_z_m'] == a['tip_z_m']" \
    "$1 mT, $2 deg: a rigid shaft moves the tip by s along x"
  compare plain moved "b['centerline'][:2] == [[0, 0, 0], [0.0123, 0, 0]] and len(b['centerline']) == len(a['centerline']) + 1 and all(abs(q[0] - p[0] - 0.0123) <= 1e-15 and q[1:] == p[1:] for p, q in zip(a['centerline'], b['centerline'][1:]))" \
    "$1 mT, $2 deg: the rigid shaft's centreline is the rod's, moved by s, after the shaft"
done

# equilibria contains the state that shape reaches, marked as the ramp's, with the same verdicts.
for fa in "45 180 0" "50 -170 0" "30 120 40" "70 60 -90"; do
  set -- $fa
  run shape --design "$OPT" --field-mT "$1" --angle-deg "$2" --azimuth-deg "$3" --json
  save shape
  run equilibria --design "$OPT" --field-mT "$1" --angle-deg "$2" --azimuth-deg "$3" --json
  expect_rc 0 "equilibria at $1 mT, $2 deg, azimuth $3 deg"
  save eq
  compare shape eq "[(abs(e['tip_angle_deg'] - a['tip_angle_deg']) <= 1e-8 and max(abs(e[k] - a[k]) for k in ('tip_x_m', 'tip_y_m', 'tip_z_m')) <= 1e-12, e['stable_in_plane'] == a['stable_in_plane'] and e['stable_out_of_plane'] == a['stable_out_of_plane']) for e in b['equilibria'] if e['ramp']] == [(True, True)]" \
    "$1 mT, $2 deg, azimuth $3 deg: the ramp's equilibrium is shape's state, with its verdicts"
  compare shape eq "all(abs(e['tip_z_m'] * math.cos(math.radians($3)) - e['tip_y_m'] * math.sin(math.radians($3))) <= 1e-15 for e in b['equilibria'])" \
    "$1 mT, $2 deg, azimuth $3 deg: every tip lies in the bending plane"
done
# At 50 mT and -170 deg the default design holds a state that is stable in the plane and not out of it (bent to the
# far side of the field), besides the ramp's state, which is stable in both.
run equilibria --design "$OPT" --field-mT 50 --angle-deg -170 --json
check_py "any(e['stable_in_plane'] and not e['stable_out_of_plane'] for e in j['equilibria'])" \
  "50 mT, -170 deg: a state stable in the plane and unstable out of it"
check_py "[e['stable_in_plane'] and e['stable_out_of_plane'] for e in j['equilibria'] if e['ramp']] == [True]" \
  "50 mT, -170 deg: the ramp's state is stable in 3-D"
# The equilibria of an advanced rod: those of the longer rod on a soft shaft, those of the plain rod moved by s on a
# rigid one.
run equilibria --design "$OPT" --advance-m 0.006 --field-mT 50 --angle-deg -170 --json
save eq_soft
run equilibria --design-file "$WORK/longer.yaml" --field-mT 50 --angle-deg -170 --json
save eq_longer
compare eq_soft eq_longer "len(a['equilibria']) == len(b['equilibria']) == 3 and all(abs(p['tip_x_m'] - q['tip_x_m']) <= 1e-10 and abs(p['tip_y_m'] - q['tip_y_m']) <= 1e-10 and (p['stable_in_plane'], p['stable_out_of_plane'], p['ramp']) == (q['stable_in_plane'], q['stable_out_of_plane'], q['ramp']) for p, q in zip(a['equilibria'], b['equilibria']))" \
  "50 mT, -170 deg: the soft shaft's equilibria are the longer rod's"
run equilibria --design "$OPT" --field-mT 50 --angle-deg -170 --json
save eq_plain
run equilibria --design "$OPT" --advance-m 0.006 --shaft-rigid --field-mT 50 --angle-deg -170 --json
save eq_rigid
compare eq_plain eq_rigid "len(a['equilibria']) == len(b['equilibria']) and all(p['tip_angle_deg'] == q['tip_angle_deg'] and abs(q['tip_x_m'] - p['tip_x_m'] - 0.006) <= 1e-15 and q['tip_y_m'] == p['tip_y_m'] for p, q in zip(a['equilibria'], b['equilibria']))" \
  "50 mT, -170 deg: a rigid shaft moves every equilibrium by s"
# No field: the straight rod is the only equilibrium (the residual's slope bound is 1, no other root).
run equilibria --design "$OPT" --field-mT 0 --angle-deg 90 --json
check_py "len(j['equilibria']) == 1 and j['equilibria'][0]['tip_angle_deg'] == 0 and j['equilibria'][0]['ramp']" \
  "0 mT: the straight rod alone"

# The figures: well-formed SVG, written whole; nothing written on bad input.
run shape --design "$OPT" --field-mT 40 --angle-deg 120 --azimuth-deg 60 --advance-m 0.01 --svg "$WORK/shape.svg"
expect_rc 0 "shape --svg"
run equilibria --design "$OPT" --field-mT 50 --angle-deg -170 --svg "$WORK/eq.svg" --json
expect_rc 0 "equilibria --svg"
for f in shape eq; do
  if "$PY" -c 'import sys, xml.dom.minidom; xml.dom.minidom.parse(sys.argv[1])' "$WORK/$f.svg" 2>/dev/null; then pass
  else fail "$f.svg is not well-formed"; fi
done
n=$(grep -c '<circle' "$WORK/eq.svg")
if [ "$n" -ge 5 ]; then pass; else fail "eq.svg: $n circles for 3 equilibria, the ring and the clamp"; fi
n=$(grep -c '<polyline' "$WORK/eq.svg")
if [ "$n" -ge 4 ]; then pass; else fail "eq.svg: $n polylines for the 3 equilibria's centrelines and the straight rod"; fi
run shape --design "$OPT" --field-mT 40 --angle-deg 120 --advance-m -1 --svg "$WORK/none.svg"
expect_rc 2 "shape --svg with a negative advance"
if [ ! -e "$WORK/none.svg" ]; then pass; else fail "a refused shape --svg wrote its file"; fi

finish
