#!/bin/bash
# Capture docs/rviz_paths.png: rviz (rviz/mscr.rviz) under Xvfb, after the node planned the turn through the rod's axis
# from 50 mT at 150 deg to the ramp state of 50 mT at -150 deg, once on the direct route (unsafe: red, up to its
# snap) and once on auto (the safe route: amber tip track, blue field arrows at its waypoints; the centreline of the start state in green). Needs rviz, xvfb and scrot
# (apt-get install rviz xvfb scrot) and a build (scripts/build.sh).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$MSCR_ROOT"
mscr_source_devel
OUT=${1:-$MSCR_ROOT/docs/rviz_paths.png}
PORT=${MSCR_CAPTURE_PORT:-11533}
DISPLAY_NUMBER=${MSCR_CAPTURE_DISPLAY:-97}
export ROS_MASTER_URI=http://localhost:$PORT
export DISPLAY=:$DISPLAY_NUMBER
Xvfb ":$DISPLAY_NUMBER" -screen 0 1200x860x24 >/dev/null 2>&1 &
xvfb=$!
roslaunch -p "$PORT" mscr_planner planner.launch workspace_map:=false </dev/null >"$ROS_LOG_DIR/capture.log" 2>&1 &
launch=$!
# The package's config, the camera closer to the turn about the axis.
CONFIG=$(mktemp --suffix=.rviz)
sed -e 's/^      Distance: 0.12$/      Distance: 0.095/' -e 's/^      Yaw: 3.9$/      Yaw: 3.75/' \
    -e 's/^  Height: 600$/  Height: 860/' -e 's/^  Width: 800$/  Width: 1200/' "$MSCR_ROOT/rviz/mscr.rviz" >"$CONFIG"
rviz=
stop() {
  [ -z "$rviz" ] || { kill -INT "$rviz" 2>/dev/null || true; wait "$rviz" 2>/dev/null || true; }
  kill -INT "$launch" 2>/dev/null || true; wait "$launch" 2>/dev/null || true
  kill "$xvfb" 2>/dev/null || true; rm -f "$CONFIG"
}
trap stop EXIT
/usr/bin/python3 - <<'PY'
import math
import rospy
from geometry_msgs.msg import PointStamped, Vector3
from mscr_planner.msg import FieldCommand
from mscr_planner.srv import Plan, Predict, Reach

rospy.init_node('capture_paths')
for name in ('/mscr_planner/plan', '/mscr_planner/predict'):
    rospy.wait_for_service(name, timeout=60)
b, start, goal = 0.05, math.radians(150), math.radians(-150)
state = rospy.Publisher('/mscr_planner/field_state', FieldCommand, queue_size=1, latch=True)
while state.get_num_connections() == 0:
    rospy.sleep(0.05)
state.publish(FieldCommand(field=Vector3(b * math.cos(start), b * math.sin(start), 0.0), advance=0.0))
rospy.sleep(0.5)
tip = rospy.ServiceProxy('/mscr_planner/predict', Predict)(b, goal, 0.0, 0.0).tip
target = PointStamped(point=tip)
target.header.frame_id = 'mscr_base'
reach = rospy.ServiceProxy('/mscr_planner/reach', Reach)(target, 0.0, False, 0.0)
print('reach:', reach.message, '|', reach.direct_message)
plan = rospy.ServiceProxy('/mscr_planner/plan', Plan)
for route in ('direct', ''):
    r = plan(target, 0.0, route, False, 0.0)
    print('plan %s: status %d: %s' % (route or 'auto', r.status, r.message))
# Last, the shape of the start state (the centreline; the target sphere stays the goal's).
print('start:', rospy.ServiceProxy('/mscr_planner/predict', Predict)(b, start, 0.0, 0.0).message)
PY
rviz -d "$CONFIG" >"$ROS_LOG_DIR/capture_rviz.log" 2>&1 &
rviz=$!
sleep 8
# The 3-D view alone, without rviz's panels (the displays' dock is 364 px wide, the tool bar 62 px high).
scrot -o -a 364,62,816,768 "$OUT"
echo "wrote $OUT"
