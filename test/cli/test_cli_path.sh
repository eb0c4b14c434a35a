# mscr path through the command line, against the forward solves: the default design turned from 150 to -150 deg at
# 50 mT snaps out of the plane at the axis on the direct route, while auto arrives at the tip that `mscr shape` gives
# at the goal field; the waypoints are stable equilibria that `mscr equilibria` lists at their fields; a target made
# by `mscr shape` is reached; a start on the mirror branch stays stable but arrives elsewhere.
# Usage: bash test_cli_path.sh <path-to-mscr> <source-dir>
MSCR=$1
SRC=$2
source "$(dirname "$0")/cli_lib.sh"

P=(--design "$OPT" --from-field-mT 50 --from-angle-deg 150 --to-field-mT 50 --to-angle-deg -150)

# Direct: unsafe, an out-of-plane snap where the field (in the x-y plane) crosses the axis, within 1 deg of it.
run path "${P[@]}" --route direct --json
expect_rc 1 "the direct route through the axis"
save direct
check direct 'not direct["safe"] and direct["route"] == "direct" and direct["snap"]["kind"] == "out_of_plane"' \
  "direct snaps out of the plane"
check direct '180 - abs(math.degrees(math.atan2(direct["snap"]["field_vector_mT"][1], direct["snap"]["field_vector_mT"][0]))) <= 1' \
  "the snap is at the axis"
check direct 'len(direct["candidates"]) == 1 and direct["snap"]["tip_m"] == direct["waypoints"][-1]["tip_m"]' \
  "the track ends at the state before the snap"

# Auto: safe, arrives at the ramp state of the goal field (mscr shape's tip), within 20 um.
run path "${P[@]}" --json --svg "$WORK/path.svg"
expect_rc 0 "auto through the axis"
save auto
run shape --design "$OPT" --field-mT 50 --angle-deg -150 --json
save goal
check auto,goal 'auto["safe"] and auto["arrived"] and auto["snap"] is None' "auto is safe"
check auto,goal 'dist(auto["arrival_tip_m"], tip(goal)) <= 20e-6 and dist(auto["waypoints"][-1]["tip_m"], tip(goal)) <= 20e-6' \
  "auto arrives at mscr shape's tip"
check auto 'dist(auto["waypoints"][0]["field_vector_mT"], [50 * math.cos(math.radians(150)), 50 * math.sin(math.radians(150)), 0]) <= 1e-9' \
  "the first waypoint is the start field"
check auto 'dist(auto["waypoints"][-1]["field_vector_mT"], [50 * math.cos(math.radians(150)), -50 * math.sin(math.radians(150)), 0]) <= 1e-9' \
  "the last waypoint is the goal field"
check auto 'all(a["t_s"] <= b["t_s"] for a, b in zip(auto["waypoints"], auto["waypoints"][1:])) and abs(auto["waypoints"][-1]["t_s"] - auto["duration_s"]) <= 1e-9' \
  "times rise to the duration"
check auto 'any(not c["safe"] for c in auto["candidates"]) and all(c["duration_s"] >= auto["duration_s"] for c in auto["candidates"] if c["safe"])' \
  "auto is the fastest safe candidate"
if grep -q "<svg" "$WORK/path.svg" 2>/dev/null; then pass; else fail "--svg wrote no figure"; fi

# Every fifth waypoint of the safe path, solved again by mscr equilibria at its field: one of the equilibria listed
# has the waypoint's tip and is stable in and out of the plane.
fields=$("$PY" -c 'import json, math, sys
j = json.load(open(sys.argv[1]))
w = j["waypoints"]
for k in range(0, len(w), 5):
    b = w[k]["field_vector_mT"]
    alpha = math.atan2(b[2], b[1]) if abs(b[1]) + abs(b[2]) > 0 else 0.0
    psi = math.atan2(b[1] * math.cos(alpha) + b[2] * math.sin(alpha), b[0])
    print(k, repr(math.sqrt(sum(c * c for c in b))), repr(math.degrees(psi)), repr(math.degrees(alpha)))' "$WORK/auto.json")
while read -r k b psi alpha; do
  run equilibria --design "$OPT" --field-mT "$b" --angle-deg "$psi" --azimuth-deg "$alpha" --json
  save eq
  check auto,eq "any(dist(auto['waypoints'][$k]['tip_m'], tip(e)) <= 1e-6 and e['stable_in_plane'] and e['stable_out_of_plane'] for e in eq['equilibria'])" \
    "waypoint $k is a stable equilibrium"
done <<<"$fields"

# A target made by mscr shape at a field out of the plane: reach plans the goal, the path arrives on it.
run shape --design "$OPT" --field-mT 45 --angle-deg 100 --azimuth-deg 60 --json
save made
T=$("$PY" -c 'import json, sys
j = json.load(open(sys.argv[1]))
print("%r,%r,%r" % (j["tip_x_m"], j["tip_y_m"], j["tip_z_m"]))' "$WORK/made.json")
run path --design "$OPT" --from-field-mT 30 --from-angle-deg 40 --from-azimuth-deg -30 --to-target-m "$T" --json
expect_rc 0 "a path to a target"
save target
check target,made 'target["safe"] and dist(target["arrival_tip_m"], tip(made)) <= 20e-6' "arrives on the target"

# At 180 deg both bent states are stable: from the one bent down, raising the field keeps it bent down, stable all
# along, but not the goal's ramp state (bent up): the arrival check rejects it.
run equilibria --design "$OPT" --field-mT 43.3 --angle-deg 180 --json
save eq180
DOWN=$("$PY" -c 'import json, sys
j = json.load(open(sys.argv[1]))
print(repr(min(e["tip_angle_deg"] for e in j["equilibria"] if e["stable_in_plane"] and e["stable_out_of_plane"])))' \
  "$WORK/eq180.json")
run path --design "$OPT" --from-field-mT 43.3 --from-angle-deg 180 --from-tip-angle-deg "$DOWN" --to-field-mT 50 \
  --to-angle-deg 180 --route direct --json
expect_rc 1 "a route that ends on the mirror branch"
save mirror
check mirror 'not mirror["safe"] and not mirror["arrived"] and mirror["snap"] is None' "rejected by the arrival check"
check mirror 'abs(mirror["arrival_tip_m"][1] + mirror["goal_tip_m"][1]) <= 20e-6 and mirror["goal_tip_m"][1] > 0' \
  "it arrives at the mirror image of the goal's state"

finish
