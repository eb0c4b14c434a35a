# The main job: install what is missing, build, start a ROS master and the planner with the default design, a range of
# advances of 20 mm and a world frame turned by 45 degrees about x and shifted by 50 mm, call its services (a
# prediction, a reach, a contact at 0.2 N from that reach, the same target sent in the world frame, a reach to press
# in space, two refused requests, the workspace map once it is finished, a reach outside it), then close the loop with
# the simulated catheter beside it (a planned turn executed, the tip it measures, and a reach in closed loop that
# corrects the model from the measured tip), print the answers and shut everything down. Exits non-zero when anything
# did not answer as expected.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$MSCR_ROOT"
bash scripts/install_deps.sh
bash scripts/build.sh
mscr_source_devel
mkdir -p "$ROS_LOG_DIR"

# A free port for a master of our own, so that a roscore already running here is left alone.
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("localhost", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$port
core_pid="" launch_pid=""
stop() {
  # roslaunch and roscore shut their children down on SIGINT; SIGKILL would leave rosmaster and rosout behind.
  if [ -n "$launch_pid" ]; then kill -INT "$launch_pid" 2>/dev/null || true; wait "$launch_pid" 2>/dev/null || true; fi
  if [ -n "$core_pid" ]; then kill -INT "$core_pid" 2>/dev/null || true; wait "$core_pid" 2>/dev/null || true; fi
  launch_pid="" core_pid=""
}
trap stop EXIT

wait_for() {  # seconds, description, command...
  local seconds=$1 what=$2; shift 2
  for _ in $(seq $((seconds * 10))); do "$@" >/dev/null 2>&1 && return 0; sleep 0.1; done
  echo "demo: $what did not come up within $seconds s" >&2
  return 1
}

roscore -p "$port" </dev/null >"$ROS_LOG_DIR/demo_roscore.log" 2>&1 &
core_pid=$!
wait_for 30 "the ROS master on port $port" rosparam get /rosdistro || { cat "$ROS_LOG_DIR/demo_roscore.log" >&2; exit 1; }
# The simulated catheter (docs/sim.md) is not the model: 20 % stiffer, its magnets 10 % weaker, 1 mT of field offset
# along y, 0.1 mm of noise on its measured tip. It only plays what the planner commands; the loop at the end uses it.
roslaunch mscr_planner planner.launch advance_max:=0.02 xyz:="-0.05 0 0" rpy:="0.7853981633974483 0 0" sim:=true \
  sim_stiffness_scale:=1.2 sim_magnetization_scale:=0.9 sim_field_offset:="0 0.001 0" sim_tip_noise:=0.0001 \
  sim_latency:=0.02 sim_seed:=1 </dev/null >"$ROS_LOG_DIR/demo_roslaunch.log" 2>&1 &
launch_pid=$!
wait_for 60 "the planner's services" rosservice info /mscr_planner/contact \
  || { cat "$ROS_LOG_DIR/demo_roslaunch.log" >&2; exit 1; }

# Print a service answer with the K + 1 centreline poses summarised, and check success and status.
brief='
import sys, yaml
answer = yaml.safe_load(sys.stdin.read())
path = answer.get("centerline")
if path is not None:
    poses = path["poses"]
    if poses:
        first, last = poses[0]["pose"]["position"], poses[-1]["pose"]["position"]
        path["poses"] = "%d poses, (%.6g, %.6g, %.6g) -> (%.6g, %.6g, %.6g) m" % (
            len(poses), first["x"], first["y"], first["z"], last["x"], last["y"], last["z"])
    else:
        path["poses"] = "[]"
    path["header"] = "frame_id %r" % path["header"]["frame_id"]
track = answer.get("tip_track")
if track is not None:
    poses = track["poses"]
    track["poses"] = "%d poses%s" % (len(poses), ", (%.6g, %.6g, %.6g) -> (%.6g, %.6g, %.6g) m" % (
        poses[0]["pose"]["position"]["x"], poses[0]["pose"]["position"]["y"], poses[0]["pose"]["position"]["z"],
        poses[-1]["pose"]["position"]["x"], poses[-1]["pose"]["position"]["y"], poses[-1]["pose"]["position"]["z"])
        if poses else "")
    track["header"] = "frame_id %r" % track["header"]["frame_id"]
trajectory = answer.get("trajectory")
if trajectory is not None:
    points = trajectory["waypoints"]
    def field(w):
        return "(%.6g, %.6g, %.6g) T" % (w["field"]["x"], w["field"]["y"], w["field"]["z"])
    trajectory["waypoints"] = "%d waypoints%s" % (len(points), ", %s at 0 s -> %s at %.6g s" % (
        field(points[0]), field(points[-1]),
        points[-1]["time_from_start"]["secs"] + 1e-9 * points[-1]["time_from_start"]["nsecs"]) if points else "")
    trajectory["header"] = "frame_id %r" % trajectory["header"]["frame_id"]
boundary = answer.get("reachable_boundary")
if boundary is not None:
    points = boundary["polygon"]["points"]
    boundary["polygon"]["points"] = "%d points%s" % (len(points), ", first (%.6g, %.6g) m" % (points[0]["x"], points[0]["y"]) if points else "")
    boundary["header"] = "frame_id %r, stamp %d.%09d" % (boundary["header"]["frame_id"], boundary["header"]["stamp"]["secs"], boundary["header"]["stamp"]["nsecs"])
    for key in ("force_capable_boundaries", "reachable_sections", "force_capable_sections"):
        answer[key] = ["%d points" % len(p["points"]) for p in answer[key]]
print(yaml.safe_dump(answer, sort_keys=False, width=120).rstrip())
expected_success, expected_status = sys.argv[1] == "true", int(sys.argv[2])
if answer["success"] != expected_success or answer["status"] != expected_status:
    sys.exit("demo: expected success %s and status %d" % (sys.argv[1], expected_status))
'
failures=0
call() {  # service, request, expected success, expected status
  echo
  echo "\$ rosservice call $1 \"$2\""
  local out
  if ! out=$(timeout 60 rosservice call "$1" "$2"); then
    echo "demo: $1 did not answer" >&2
    failures=$((failures + 1))
    return 0
  fi
  printf '%s\n' "$out" | python3 -c "$brief" "$3" "$4" || failures=$((failures + 1))
}

call /mscr_planner/predict "{field_strength: 0.045, field_angle: 3.141592653589793}" true 0
call /mscr_planner/reach "{target: {header: {frame_id: mscr_base}, point: {x: 0.0192, y: 0.0212, z: 0.0}}}" true 0
call /mscr_planner/contact "{force: 0.2, from_last_reach: true}" true 0
echo
echo "\$ rostopic echo -n 1 /mscr_planner/field_command"
timeout 30 rostopic echo -n 1 /mscr_planner/field_command || failures=$((failures + 1))
# The same target in the world frame (mscr_base is turned by 45 deg about x and its origin is at x = -50 mm there):
# the node transforms it with tf and answers in mscr_base, as above.
call /mscr_planner/reach "{target: {header: {frame_id: world}, point: {x: -0.0308, y: 0.014990663761154806, z: 0.014990663761154806}}}" true 0
# Reach to press, in space: a field from which ~contact presses on the target with 0.2 N, then that contact.
call /mscr_planner/reach "{target: {header: {frame_id: world}, point: {x: -0.0308, y: 0.0, z: 0.0212}}, press_force: 0.2}" true 0
call /mscr_planner/contact "{force: 0.2, from_last_reach: true}" true 0
# Field paths. The field controller reports the field it applied, 50 mT at 150 deg in the x-y plane, and the node plans
# the move to the tip that 50 mT at -150 deg reaches, at the advance 0. Straight through the rod's axis (route direct) the state, still
# bent up, would snap out of its plane: UNSAFE_PATH, with the snap. The plan (auto) turns the bending plane instead,
# and is published on ~field_trajectory.
echo
echo "\$ rostopic pub -1 /mscr_planner/field_state mscr_planner/FieldCommand \"{field: {x: -0.0433013, y: 0.025, z: 0.0}, strength: 0.05, angle: 2.6179939, azimuth: 0.0, advance: 0.0}\""
timeout 30 rostopic pub -1 /mscr_planner/field_state mscr_planner/FieldCommand \
  "{field: {x: -0.04330127018922193, y: 0.025, z: 0.0}, strength: 0.05, angle: 2.6179938779914944, azimuth: 0.0, advance: 0.0}" \
  || failures=$((failures + 1))
call /mscr_planner/plan "{target: {header: {frame_id: mscr_base}, point: {x: -0.0085045, y: -0.0235502, z: 0.0}}, fix_advance: true, advance: 0.0, route: direct}" false 11
call /mscr_planner/plan "{target: {header: {frame_id: mscr_base}, point: {x: -0.0085045, y: -0.0235502, z: 0.0}}, fix_advance: true, advance: 0.0}" true 0
# Refused: a force above the clinical band, and a target in a frame that tf does not know.
call /mscr_planner/contact "{force: 0.5, from_last_reach: true}" false 4
call /mscr_planner/reach "{target: {header: {frame_id: catheter_lab}, point: {x: 0.0192, y: 0.0212, z: 0.0}}}" false 10
# The workspace map, computed in the background since startup (about 20 s over the range of advances on one core),
# and a reach outside it.
wait_for 240 "the workspace map" sh -c 'rosservice call /mscr_planner/workspace | grep -q "^status: 0"' \
  || failures=$((failures + 1))
call /mscr_planner/workspace "{}" true 0
call /mscr_planner/reach "{target: {header: {frame_id: mscr_base}, point: {x: 0.0, y: 0.025, z: 0.0}}}" false 3

# The loop. The field controller reports 50 mT at 150 deg again, and ~plan with execute sends the turn through the
# axis planned above to ~execute, which streams it on ~field_command at 100 Hz. The simulated catheter follows; its
# measured tip (mscr_sim's ~tip, remapped to the planner's ~tip_measurement) lands where the simulated catheter goes,
# millimetres from the model's arrival (the catheter is not the model). Then ~reach_target (docs/loop.md): plan,
# execute, measure, correct the model's estimate, until the measured tip is within 0.1 mm.
echo
echo "\$ rostopic pub -1 /mscr_planner/field_state mscr_planner/FieldCommand \"{field: {x: -0.0433013, y: 0.025, z: 0.0}, strength: 0.05, angle: 2.6179939, azimuth: 0.0, advance: 0.0}\""
timeout 30 rostopic pub -1 /mscr_planner/field_state mscr_planner/FieldCommand \
  "{field: {x: -0.04330127018922193, y: 0.025, z: 0.0}, strength: 0.05, angle: 2.6179938779914944, azimuth: 0.0, advance: 0.0}" \
  || failures=$((failures + 1))
call /mscr_planner/plan "{target: {header: {frame_id: mscr_base}, point: {x: -0.0085045, y: -0.0235502, z: 0.0}}, fix_advance: true, advance: 0.0, execute: true}" true 0
sleep 3
echo
echo "\$ rostopic echo -n 1 /mscr_planner/tip_measurement    # the simulated catheter's measured tip"
timeout 30 rostopic echo -n 1 /mscr_planner/tip_measurement || failures=$((failures + 1))
echo
echo "\$ python3 (actionlib): ~reach_target (0.0192, 0.0212, 0) m in mscr_base, tolerance 0.1 mm, at most 5 corrections"
timeout 120 python3 - <<'LOOP' || failures=$((failures + 1))
import sys
import actionlib
import rospy
from mscr_planner.msg import ReachTargetAction, ReachTargetGoal
rospy.init_node("demo_loop", anonymous=True)
client = actionlib.SimpleActionClient("/mscr_planner/reach_target", ReachTargetAction)
if not client.wait_for_server(rospy.Duration(30)):
    sys.exit("demo: ~reach_target is not served")
goal = ReachTargetGoal()
goal.target.header.frame_id = "mscr_base"
goal.target.point.x, goal.target.point.y = 0.0192, 0.0212
goal.tolerance, goal.max_corrections, goal.measurement_timeout = 1e-4, 5, 2.0
client.send_goal(goal)
if not client.wait_for_result(rospy.Duration(90)):
    sys.exit("demo: ~reach_target gave no result")
r = client.get_result()
print("status: %d (%s)" % (r.status, "REACHED" if r.status == 0 else "not reached"))
print("open_loop_error: %.4g m" % r.open_loop_error)
print("errors after each move: [%s] m" % ", ".join("%.4g" % e for e in r.errors))
print("corrections: %d" % r.corrections)
print("message: %s" % r.message)
sys.exit(0 if r.status == 0 else 1)
LOOP
echo
echo "\$ rostopic echo -n 1 /mscr_planner/model_estimate"
timeout 30 rostopic echo -n 1 /mscr_planner/model_estimate || failures=$((failures + 1))

stop
trap - EXIT
echo
if [ "$failures" -ne 0 ]; then
  echo "demo: $failures call(s) did not answer as expected" >&2
  exit 1
fi
echo "demo: all calls answered as expected"
