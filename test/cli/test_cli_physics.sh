# Physics through the command line, against closed forms and round trips: a zero field leaves the rod straight,
# a uniform rod's contact force is -A M (B2 - B1) (cos psi, sin psi), the force command inverts that, reach and shape
# invert each other, and the score's B1 reproduces its angle and force through shape and contact.
# Usage: bash test_cli_physics.sh <path-to-mscr> <source-dir>
MSCR=$1
SRC=$2
source "$(dirname "$0")/cli_lib.sh"

# Zero field: tip (L, 0), straight centreline of K + 1 points, for K = 100 and K = 40. The tip is a sum of K
# element lengths, exact to rounding.
for k in 100 40; do
  run shape --design "$OPT" --field-mT 0 --angle-deg 180 --elements $k --json
  expect_rc 0 "shape at 0 mT, K = $k"
  check_py "abs(j['tip_x_m'] - 0.03) < 1e-15 and j['tip_y_m'] == 0 and j['tip_angle_deg'] == 0" "0 mT, K = $k: tip"
  check_py "len(j['centerline']) == $k + 1 and all(p[1] == 0 and p[2] == 0 for p in j['centerline']) and j['centerline'][0] == [0, 0, 0]" \
    "0 mT, K = $k: straight centerline from the clamp"
  check_py "all(abs(p[0] - i * 0.03 / $k) < 1e-15 for i, p in enumerate(j['centerline']))" "0 mT, K = $k: equal spacing"
done
# At 180 deg a field below the buckling field leaves the rod straight as well.
run shape --design 0.2,0.2,0.2,0.2,0.2 --field-mT 5 --angle-deg 180 --json
check_py "j['tip_angle_deg'] == 0 and abs(j['tip_x_m'] - 0.03) < 1e-15" "uniform 0.2 at 5 mT, 180 deg: straight"

# A M (B2 - B1) for a uniform rod of volume fraction phi and diameter D [m]: A = pi D^2 / 4, M = 640e3 phi.
am() { "$PY" -c "import math; print(math.pi * $2**2 / 4 * 640e3 * $1)"; }

# contact_closed_form DESCRIPTION PHI D B1 B2 PSI ARGS...: the contact force equals -A M (B2 - B1) (cos psi, sin psi).
contact_closed_form() {
  local what=$1 phi=$2 d=$3 b1=$4 b2=$5 psi=$6
  shift 6
  run contact "$@" --b1-mT "$b1" --b2-mT "$b2" --angle-deg "$psi" --json
  expect_rc 0 "contact, $what"
  local a
  a=$(am "$phi" "$d")
  check_py "abs(j['force_N'] - $a * ($b2 - $b1) / 1000) < 1e-9" "contact, $what: R = A M (B2 - B1) = $a * ($b2 - $b1) mT"
  check_py "abs(j['force_x_N'] + $a * ($b2 - $b1) / 1000 * math.cos(math.radians($psi))) < 1e-9 and abs(j['force_y_N'] + $a * ($b2 - $b1) / 1000 * math.sin(math.radians($psi))) < 1e-9" \
    "contact, $what: F = -A M (B2 - B1) (cos psi, sin psi)"
}
contact_closed_form "uniform 0.2, 120 deg" 0.2 0.003 30 80 120 --design 0.2,0.2,0.2,0.2,0.2,0.2,0.2,0.2,0.2,0.2
contact_closed_form "uniform 0.4, 90 deg, K = 60" 0.4 0.003 10 25 90 --design 0.4,0.4,0.4 --elements 60
contact_closed_form "uniform 0.1, 150 deg" 0.1 0.003 40 80 150 --design 0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1
# The material from a design file: a thinner rod carries less moment.
printf 'design: [0.3, 0.3, 0.3, 0.3, 0.3]\ndiameter: 0.002\nelements: 50\n' >"$WORK/thin.yaml"
contact_closed_form "uniform 0.3, D = 2 mm from a design file" 0.3 0.002 20 70 135 --design-file "$WORK/thin.yaml"
# B2 = B1 presses with no force.
run contact --design "$OPT" --b1-mT 45 --b2-mT 45 --angle-deg 180 --json
check_py "j['force_N'] < 1e-9" "contact at B2 = B1: no force"

# force inverts contact for a uniform rod: B2 = B1 + R / (A M).
a=$(am 0.2 0.003)
run force --design 0.2,0.2,0.2,0.2,0.2 --b1-mT 30 --angle-deg 120 --force-N 0.03 --json
expect_rc 0 "force 0.03 N, uniform 0.2"
check_py "j['attainable'] is True and abs(j['b2_mT'] - (30 + 0.03 / $a * 1000)) < 1e-6 and abs(j['force_N'] - 0.03) < 1e-9" \
  "force: B2 = B1 + R / (A M) for a uniform rod"
# Above A M (B_max - B1) the force is unattainable, and the largest available is that at B_max.
run force --design 0.2,0.2,0.2,0.2,0.2 --b1-mT 30 --angle-deg 120 --force-N 0.1 --json
expect_rc 1 "force 0.1 N, uniform 0.2 (the most is A M (80 - 30) mT = 0.045 N)"
check_py "j['attainable'] is False and abs(j['force_N'] - $a * 0.05) < 1e-9" "force unattainable: the largest force A M (B_max - B1)"

# reach inverts shape: the tip of a shape is reached with that field, and the reach answer's shape lands on it.
for fa in "20 90" "35 150" "60 45"; do
  set -- $fa
  run shape --design "$OPT" --field-mT "$1" --angle-deg "$2" --json
  tx=$(py "repr(j['tip_x_m'])")
  ty=$(py "repr(j['tip_y_m'])")
  run reach --design "$OPT" --target-m "$tx,$ty" --json
  expect_rc 0 "reach of the tip of shape at $1 mT, $2 deg"
  check_py "j['reachable'] is True and math.hypot(j['tip_x_m'] - $tx, j['tip_y_m'] - $ty) <= 1e-6" \
    "reach of ($tx, $ty): tip within 1e-6 m"
  # The answer is the smallest B1 that reaches the point, so it is at most the field that made it.
  check_py "j['field_mT'] <= $1 + 1e-3" "reach of the $1 mT tip needs no more than $1 mT"
  lands_on "$tx" "$ty" "the shape at the reach answer lands on the target"
done

# reach --map: the same round trip with a workspace map of 4 mT x 4 deg for the first guess (on this grid the map's
# nearest sample misses the tips of 60 mT, 3 deg and 3.6 mT, 150 deg, so these go through the retry with the built-in
# guesses), and a point 50 mm from the clamp: unreachable (exit 1), its nearest tip at least 50 mm - L away.
for fa in "20 90" "35 150" "60 45" "60 3" "3.6 150"; do
  set -- $fa
  run shape --design "$OPT" --field-mT "$1" --angle-deg "$2" --json
  tx=$(py "repr(j['tip_x_m'])")
  ty=$(py "repr(j['tip_y_m'])")
  run reach --design "$OPT" --target-m "$tx,$ty" --map --map-field-step-mT 4 --map-angle-step-deg 4 --json
  expect_rc 0 "reach --map of the tip of shape at $1 mT, $2 deg"
  check_py "j['reachable'] is True and math.hypot(j['tip_x_m'] - $tx, j['tip_y_m'] - $ty) <= 1e-6" \
    "reach --map of ($tx, $ty): tip within 1e-6 m"
  check_py "j['first_guess'] in ('map', 'map, then built-in') and j['map_field_step_mT'] == 4" \
    "reach --map of ($tx, $ty): the first guess came from the map"
  b=$(py "repr(j['field_mT'])")
  p=$(py "repr(j['angle_deg'])")
  run shape --design "$OPT" --field-mT "$b" --angle-deg "$p" --json
  check_py "math.hypot(j['tip_x_m'] - $tx, j['tip_y_m'] - $ty) <= 1e-6" \
    "shape at the reach --map answer ($b mT, $p deg) lands on the target"
done
run reach --design "$OPT" --target-m 0.04,0.03 --map --map-field-step-mT 4 --map-angle-step-deg 4 --json
expect_rc 1 "reach --map of a point 50 mm from the clamp"
check_py "j['reachable'] is False and j['first_guess'] == 'map' and abs(j['distance_m'] - math.hypot(j['tip_x_m'] - 0.04, j['tip_y_m'] - 0.03)) <= 1e-12 and j['distance_m'] >= 0.05 - 0.03 - 1e-12" \
  "reach --map unreachable: the nearest tip from the map, at least 50 mm - L away"

# The score's B1 reproduces the score through shape and contact in the score's scheme, the paper's. The navigation
# commands' own default, the second-order scheme, is nearer the continuum: the paper's scheme over-bends, by about
# 1 % of the tip angle at K = 100.
run score --design "$OPT" --json
expect_rc 0 "score of the optimum"
check_py "j['scheme'] == 'paper'" "score: the paper's scheme by default"
s=$(py "repr(j['score_deg'])")
b1=$(py "repr(j['b1_mT'])")
f=$(py "repr(j['force_N'])")
check_py "j['feasible'] is True and 0.1 <= j['force_N'] <= 0.4" "score of the optimum: a force in the band"
run shape --design "$OPT" --field-mT "$b1" --angle-deg 180 --scheme paper --json
check_py "abs(j['tip_angle_deg'] - $s) < 1e-6 and j['scheme'] == 'paper'" \
  "shape at the score's B1 = $b1 mT gives its angle $s deg"
run contact --design "$OPT" --b1-mT "$b1" --b2-mT 80 --angle-deg 180 --scheme paper --json
check_py "abs(j['force_N'] - $f) < 1e-9" "contact at the score's B1 gives its force $f N"
run shape --design "$OPT" --field-mT "$b1" --angle-deg 180 --json
check_py "j['scheme'] == 'second-order' and 0 < $s - j['tip_angle_deg'] < 0.02 * $s" \
  "shape at the score's B1, second order by default: less bent than the paper's scheme, by under 2 %"
# The scheme: a design file's key is the default of every command, the flag overrides it; the two schemes' tips
# differ by the paper's first-order error (0.1 to 0.5 mm here), the second order's own being below 4 um.
printf 'design: [0.2, 0, 1, 1, 1, 0, 1, 0, 1, 1]\nscheme: paper\n' >"$WORK/paper.yaml"
run shape --design-file "$WORK/paper.yaml" --field-mT 30 --angle-deg 120 --json
check_py "j['scheme'] == 'paper'" "shape: the design file's scheme"
paper_x=$(py "repr(j['tip_x_m'])")
paper_y=$(py "repr(j['tip_y_m'])")
run shape --design-file "$WORK/paper.yaml" --field-mT 30 --angle-deg 120 --scheme second-order --json
check_py "j['scheme'] == 'second-order' and 1e-4 < math.hypot(j['tip_x_m'] - $paper_x, j['tip_y_m'] - $paper_y) < 5e-4" \
  "shape: --scheme overrides the design file's, and moves the tip by the paper's first-order error"
run shape --design "$OPT" --field-mT 30 --angle-deg 120 --elements 400 --json
check_py "j['scheme'] == 'second-order'" "shape: second order by default"
x400=$(py "repr(j['tip_x_m'])")
y400=$(py "repr(j['tip_y_m'])")
run shape --design "$OPT" --field-mT 30 --angle-deg 120 --json
check_py "math.hypot(j['tip_x_m'] - $x400, j['tip_y_m'] - $y400) < 4e-6" "shape: K = 100 within 4 um of K = 400 in the second-order scheme"
run design --seed 1 --generations-max 1 --population 10 --elites 1 --crossover 8 --mutants 1 --quiet --json
check_py "j['scheme'] == 'paper'" "design: the paper's scheme by default"

# A uniform 0.2 rod presses with at most A M B2 = 0.072 N < 0.1 N: infeasible, score 0.
run score --design 0.2,0.2,0.2,0.2,0.2,0.2,0.2,0.2,0.2,0.2 --json
expect_rc 0 "score of uniform 0.2"
check_py "j['feasible'] is False and j['score_deg'] == 0" "uniform 0.2 never reaches 0.1 N"

finish
