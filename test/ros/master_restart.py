#!/usr/bin/python3
"""The ROS master dies and a new one starts on the same port: within 10 s the node is found again, without restarting
it. roscpp registers publishers and services once, so this relies on the node's MasterWatch.

Starts its own master (rosmaster --core on a free port; no rostest, whose master it would kill) and the node, makes
the node publish on every latched topic (~predict, ~reach, and the workspace map), then kills the master with SIGKILL
(a crash: rosmaster is one process with no children, so nothing is left behind) and starts a new one. Checked, each
within 10 s of the new master's start: the services are registered again; a new subscriber receives the latched
message each topic had before the crash (no request is made in between); new clients get the same answers as before;
a publisher started after the restart on ~field_state is connected to the node (its field becomes ~current_state);
an action client of ~execute started after the restart is served;
the node's private parameters are back on the new master, every key with the value it had before the crash.
Prints how long each took. Every process it starts is stopped by SIGINT and waited for, whatever happens.

Usage: master_restart.py NODE_EXECUTABLE DESIGN_FILE (ctest passes both).
"""
import math
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
import traceback

NAME = 'mscr_planner_restart'
BUDGET = 10.0  # [s] from the new master's start
STARTUP_TIMEOUT = 60.0  # [s]


def free_port():
    with socket.socket() as s:
        s.bind(('localhost', 0))
        return s.getsockname()[1]


def wait_for(what, predicate, seconds, poll=0.02):
    deadline = time.time() + seconds
    while time.time() < deadline:
        try:
            if predicate():
                return
        except Exception:  # the master or the node is not there yet
            pass
        time.sleep(poll)
    raise AssertionError('%s within %g s' % (what, seconds))


def stop(proc):
    if proc is not None and proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def main():
    node_executable, design_file = sys.argv[1], sys.argv[2]
    port = free_port()
    logs = tempfile.mkdtemp(prefix='mscr_master_restart_')
    os.environ.update(ROS_MASTER_URI='http://localhost:%d' % port, ROS_HOSTNAME='localhost',
                      ROS_LOG_DIR=os.environ.get('ROS_LOG_DIR', logs), ROS_HOME=os.environ.get('ROS_HOME', logs))
    # Imported once the environment names this test's master.
    import rosgraph
    import rosparam
    import rospy
    from mscr_planner.msg import FieldCommand
    from mscr_planner.srv import Predict, Reach, ReachRequest, Workspace
    from nav_msgs.msg import Path
    from visualization_msgs.msg import MarkerArray

    def start_master(tag):
        log = open(os.path.join(logs, 'master_%s.log' % tag), 'w')
        proc = subprocess.Popen(['rosmaster', '--core', '-p', str(port)], stdin=subprocess.DEVNULL, stdout=log,
                                stderr=log)
        wait_for('the master to answer', lambda: rosgraph.Master('/master_restart').is_online(), 30)
        return proc

    def service(name):
        return '/%s/%s' % (NAME, name)

    master = node = None
    try:
        master = start_master('first')
        for params, ns in rosparam.load_file(design_file, default_namespace='/' + NAME):
            rosparam.upload_params(ns, params)
        node = subprocess.Popen([node_executable, '__name:=' + NAME], stdin=subprocess.DEVNULL,
                                stdout=open(os.path.join(logs, 'node.log'), 'w'), stderr=subprocess.STDOUT)
        rospy.init_node('master_restart_test', anonymous=True, disable_signals=True)
        rospy.wait_for_service(service('workspace'), timeout=STARTUP_TIMEOUT)
        workspace = rospy.ServiceProxy(service('workspace'), Workspace)
        wait_for('the workspace map', lambda: workspace().status == 0, STARTUP_TIMEOUT, poll=0.1)
        before = rospy.ServiceProxy(service('predict'), Predict)(field_strength=0.03, field_angle=2.0)
        assert before.success, before.message
        request = ReachRequest()
        request.target.point.x, request.target.point.y = before.tip.x, before.tip.y
        reached = rospy.ServiceProxy(service('reach'), Reach)(request)
        assert reached.success, reached.message
        parameters = rosgraph.Master('/master_restart').getParam('/' + NAME)
        assert 'design' in parameters and 'max_field' in parameters, parameters

        master.send_signal(signal.SIGKILL)
        master.wait()
        time.sleep(1.0)  # the node runs on without a master for a while
        assert node.poll() is None, 'the node exited when the master died'
        restarted = time.time()
        master = start_master('second')
        up = time.time() - restarted
        lookup = rosgraph.Master('/master_restart')
        wait_for('~reach registered again', lambda: lookup.lookupService(service('reach')), BUDGET, poll=0.01)
        services_s = time.time() - restarted
        for name in ('predict', 'contact', 'workspace', 'plan'):
            assert lookup.lookupService(service(name)), name

        # New subscribers, before any request: each gets the message latched before the crash.
        latched = {}
        for topic, kind in (('centerline', Path), ('field_command', FieldCommand), ('markers', MarkerArray),
                            ('workspace_markers', MarkerArray)):
            left = BUDGET - (time.time() - restarted)
            assert left > 0, 'no time left for ~%s' % topic
            latched[topic] = rospy.wait_for_message(service(topic), kind, timeout=left)
        topics_s = time.time() - restarted
        shape = [(q.pose.position.x, q.pose.position.y) for q in latched['centerline'].poses]
        assert shape and shape == [(q.pose.position.x, q.pose.position.y) for q in reached.centerline.poses]
        assert latched['field_command'].strength == reached.field_strength, latched['field_command']
        assert len(latched['workspace_markers'].markers) > 0

        # New clients get the answers of before.
        after = rospy.ServiceProxy(service('predict'), Predict)(field_strength=0.03, field_angle=2.0)
        assert after.success and (after.tip.x, after.tip.y) == (before.tip.x, before.tip.y), after.message
        again = rospy.ServiceProxy(service('reach'), Reach)(request)
        assert again.success and again.field_strength == reached.field_strength, again.message
        answered_s = time.time() - restarted
        assert answered_s <= BUDGET, 'answered %.2f s after the master restarted' % answered_s

        # A field controller that starts now: the new master connects it to the node's subscription.
        states = []
        rospy.Subscriber(service('current_state'), FieldCommand, states.append)
        applied = FieldCommand(strength=0.02, angle=1.0)
        applied.field.x, applied.field.y = 0.02 * math.cos(1.0), 0.02 * math.sin(1.0)
        controller = rospy.Publisher(service('field_state'), FieldCommand, queue_size=1, latch=True)
        controller.publish(applied)
        wait_for('~field_state connected after the restart', lambda: any(
            abs(s.field.x - applied.field.x) < 1e-12 and abs(s.field.y - applied.field.y) < 1e-12 for s in states),
            BUDGET - (time.time() - restarted))
        subscribed_s = time.time() - restarted

        # An action client that starts now: ~execute's topics (actionlib's own) were registered again too, and the
        # field just reported, the commanded state, is executed as a trajectory of one waypoint.
        import actionlib
        from goal_wait import wait_done
        from actionlib_msgs.msg import GoalStatus
        from mscr_planner.msg import ExecuteFieldTrajectoryAction, ExecuteFieldTrajectoryGoal, FieldWaypoint
        client = actionlib.SimpleActionClient(service('execute'), ExecuteFieldTrajectoryAction)
        assert client.wait_for_server(rospy.Duration(BUDGET)), '~execute not found after the restart'
        waypoint = FieldWaypoint()
        waypoint.field = applied.field
        goal = ExecuteFieldTrajectoryGoal()
        goal.trajectory.waypoints = [waypoint]
        client.send_goal(goal)
        assert wait_done(client, BUDGET), 'no result of ~execute after the restart'
        assert client.get_state() == GoalStatus.SUCCEEDED, client.get_result().message
        executed_s = time.time() - restarted

        # The private parameters, as `rosparam get` finds them: every key with its value of before.
        assert lookup.getParam('/' + NAME) == parameters, lookup.getParam('/' + NAME)
        for key, value in parameters.items():
            assert lookup.getParam('/%s/%s' % (NAME, key)) == value, key
        print('new master up after %.2f s; ~reach registered again after %.2f s, latched topics received after %.2f s, '
              'services answered after %.2f s, a new publisher on ~field_state taken after %.2f s, a new client of '
              '~execute served after %.2f s, %d private parameters back (budget %g s)'
              % (up, services_s, topics_s, answered_s, subscribed_s, executed_s, len(parameters), BUDGET))
    finally:
        stop(node)
        stop(master)
        if node is not None and node.returncode not in (0, None):
            print('the node exited with status %d; its log is in %s' % (node.returncode, logs))


if __name__ == '__main__':
    try:
        main()
    except AssertionError:
        traceback.print_exc()
        sys.exit('master_restart: FAILED')
