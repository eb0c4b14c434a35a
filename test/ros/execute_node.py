#!/usr/bin/python3
"""~execute through ROS (execute.test): a plan of ~plan streamed end to end on ~field_command (every command received,
in order, each the trajectory interpolated at its tick, at the rate, the commanded state then the plan's end); a
cancel half-way (the stream stops within one period and the last field is held); a new goal preempting a running one
(two streams never interleave); a single command of ~reach stopping a stream; the path and goal tolerances against
~tip_measurement; and each refusal, with its sentence. The commanded state is set before each case by a field
reported on ~field_state, as a field controller reports it.
"""
import bisect
import math
import statistics
import threading
import time
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PointStamped
from mscr_planner.msg import (CoilCurrents, ExecuteFieldTrajectoryAction, ExecuteFieldTrajectoryActionFeedback,
                              ExecuteFieldTrajectoryActionResult, ExecuteFieldTrajectoryGoal,
                              ExecuteFieldTrajectoryResult, FieldCommand, FieldTrajectory, FieldWaypoint)
from mscr_planner.srv import Plan, PlanRequest, Reach, ReachRequest

from goal_wait import wait_done
from rig import field_vector

PKG = 'mscr_planner'
NODE = '/mscr_planner'
COILS = '/coils/mscr_planner'  # the node on the 8-coil example system, its frame coil_base
RATE = 100.0  # [Hz] ~command_rate's default
PERIOD = 1.0 / RATE
FIELD = 0.05  # [T] the key example: 50 mT turned from 150 deg to -150 deg
DEG = math.pi / 180.0
# The tips of 50 mT at -150 and 150 deg (docs/node.md's demo), planned to with the advance fixed at 0.
TIP_MINUS_150 = (-0.00878091, -0.0236442, 0.0)
TIP_PLUS_150 = (-0.00878091, 0.0236442, 0.0)
STARTUP_TIMEOUT = 60.0  # [s]
RESULT_TIMEOUT = 20.0  # [s]
# [T] The stream's fields are the waypoints interpolated in doubles, here as in the node: equal to rounding.
FIELD_ROUNDING = 1e-12


def vec(v):
    return (v.x, v.y, v.z)


def dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def ticks(duration):
    """The stream's tick times: every period from 0, and the end itself when no tick falls on it."""
    n = int(math.floor(duration * RATE)) + 1
    times = [min(k / RATE, duration) for k in range(n)]
    if (n - 1) / RATE < duration:
        times.append(duration)
    return times


def interpolate(trajectory, t):
    """The field and advance of a FieldTrajectory at t, linear between waypoints."""
    times = [w.time_from_start.to_sec() for w in trajectory.waypoints]
    t = max(0.0, min(t, times[-1]))
    i = max(0, bisect.bisect_right(times, t) - 1)
    a = trajectory.waypoints[i]
    if i + 1 == len(times) or times[i + 1] <= times[i]:
        return vec(a.field), a.advance
    b = trajectory.waypoints[i + 1]
    u = (t - times[i]) / (times[i + 1] - times[i])
    return (tuple(x + u * (y - x) for x, y in zip(vec(a.field), vec(b.field))),
            a.advance + u * (b.advance - a.advance))


class Collector(object):
    def __init__(self, topic, kind):
        self.lock = threading.Lock()
        self.messages = []
        self.hook = None  # called with each message after it is kept
        self.sub = rospy.Subscriber(topic, kind, self.take, queue_size=10000)

    def take(self, m):
        with self.lock:
            self.messages.append((rospy.Time.now(), m))
        hook = self.hook
        if hook:
            hook(m)

    def since(self, start):
        with self.lock:
            return [m for (t, m) in self.messages if t >= start]

    def clear(self):
        with self.lock:
            self.messages = []


class Execute(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('execute_test', anonymous=True)
        rospy.wait_for_service(NODE + '/plan', STARTUP_TIMEOUT)
        cls.plan_srv = rospy.ServiceProxy(NODE + '/plan', Plan)
        cls.reach_srv = rospy.ServiceProxy(NODE + '/reach', Reach)
        cls.client = actionlib.SimpleActionClient(NODE + '/execute', ExecuteFieldTrajectoryAction)
        cls.other = actionlib.SimpleActionClient(NODE + '/execute', ExecuteFieldTrajectoryAction)
        assert cls.client.wait_for_server(rospy.Duration(STARTUP_TIMEOUT)), '~execute never appeared'
        assert cls.other.wait_for_server(rospy.Duration(STARTUP_TIMEOUT))
        cls.commands = Collector(NODE + '/field_command', FieldCommand)
        cls.states = Collector(NODE + '/current_state', FieldCommand)
        cls.feedback = Collector(NODE + '/execute/feedback', ExecuteFieldTrajectoryActionFeedback)
        cls.field_state = rospy.Publisher(NODE + '/field_state', FieldCommand, queue_size=1, latch=True)
        cls.tip = rospy.Publisher(NODE + '/tip_measurement', PointStamped, queue_size=10)
        deadline = time.time() + STARTUP_TIMEOUT
        while (cls.field_state.get_num_connections() == 0 or cls.tip.get_num_connections() == 0) and \
                time.time() < deadline:
            time.sleep(0.05)

    # --- helpers -------------------------------------------------------------------------------------------------

    def reset(self, strength, angle):
        """The field controller reports strength [T] at angle [rad] (azimuth 0, advance 0): the commanded state."""
        m = FieldCommand()
        m.field.x, m.field.y, m.field.z = field_vector(strength, angle)
        m.strength, m.angle = strength, angle
        start = rospy.Time.now()
        self.field_state.publish(m)
        deadline = time.time() + 10.0
        while time.time() < deadline:
            for s in self.states.since(start):
                if dist(vec(s.field), vec(m.field)) < 1e-12 and s.advance == 0.0:
                    return
            time.sleep(0.01)
        self.fail('~current_state never became the field reported')

    def plan(self, target):
        r = PlanRequest()
        r.target.header.frame_id = 'mscr_base'
        r.target.point.x, r.target.point.y, r.target.point.z = target
        r.fix_advance = True
        r.advance = 0.0
        answer = self.plan_srv(r)
        self.assertTrue(answer.success, answer.message)
        return answer

    def goal(self, trajectory, path_tolerance=0.0, goal_tolerance=0.0):
        g = ExecuteFieldTrajectoryGoal()
        g.trajectory = trajectory
        g.path_tolerance = path_tolerance
        g.goal_tolerance = goal_tolerance
        return g

    def run_goal(self, goal, client=None):
        client = client or self.client
        client.send_goal(goal)
        self.assertTrue(wait_done(client, RESULT_TIMEOUT), 'no result')
        return client.get_state(), client.get_result()

    def refused(self, trajectory, words, **tolerances):
        state, result = self.run_goal(self.goal(trajectory, **tolerances))
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertEqual(result.error_code, ExecuteFieldTrajectoryResult.INVALID_GOAL, result.message)
        self.assertIn(words, result.message)
        self.assertTrue(result.message.startswith('refused: '), result.message)

    def wait_feedback(self, start, seconds):
        """Until the stream's feedback passed `seconds` from its start."""
        deadline = time.time() + RESULT_TIMEOUT
        while time.time() < deadline:
            f = self.feedback.since(start)
            if f and f[-1].feedback.time_from_start.to_sec() >= seconds:
                return
            time.sleep(0.002)
        self.fail('the stream never reached %g s' % seconds)

    def latched_state(self):
        """What a subscriber that comes now gets on ~current_state: exactly one message."""
        late = Collector(NODE + '/current_state', FieldCommand)
        time.sleep(1.0)
        late.sub.unregister()
        latched = late.since(rospy.Time(0))
        self.assertEqual(len(latched), 1)
        return latched[0]

    def streamed(self, start):
        """The commands received since start with the goal id of the feedback that carries each (None: a hold)."""
        by_stamp = {}
        for f in self.feedback.since(start):
            by_stamp[f.feedback.command.header.stamp] = (f.status.goal_id.id, f.feedback)
        out = []
        for c in self.commands.since(start):
            goal_id, fb = by_stamp.get(c.header.stamp, (None, None))
            out.append((c, goal_id, fb))
        return out

    def streamed_when(self, start, done, timeout=2.0):
        """streamed(start) once done holds of it, or as it is after timeout: the last command's feedback comes on a
        topic of its own and may come after the result."""
        deadline = time.time() + timeout
        while True:
            streamed = self.streamed(start)
            if done(streamed) or time.time() >= deadline:
                return streamed
            time.sleep(0.02)

    # --- cases ---------------------------------------------------------------------------------------------------

    def test_1_refusals(self):
        self.reset(0.0, 0.0)
        start = rospy.Time.now()
        empty = self.plan(TIP_PLUS_150).trajectory
        empty.waypoints = []
        self.refused(empty, 'no waypoint')
        # A trajectory that does not start at the commanded state: ~plan from 50 mT at 150 deg while the commanded
        # state is zero field (a plan moves the start of the next plan, not the commanded state).
        self.reset(FIELD, 150.0 * DEG)
        planned = self.plan(TIP_MINUS_150).trajectory
        self.reset(0.0, 0.0)
        self.refused(planned, 'does not start at the commanded state')
        self.reset(FIELD, 150.0 * DEG)
        fast = self.plan(TIP_MINUS_150).trajectory
        for w in fast.waypoints:
            w.time_from_start = rospy.Duration.from_sec(0.5 * w.time_from_start.to_sec())
        self.refused(fast, 'break the rate limits')
        # ~plan moves its own start to its end: each plan below from the commanded state again.
        self.reset(FIELD, 150.0 * DEG)
        strong = self.plan(TIP_MINUS_150).trajectory
        strong.waypoints[5].field.x = -0.09  # above max_field 0.08 T
        self.refused(strong, 'above max_field')
        self.reset(FIELD, 150.0 * DEG)
        elsewhere = self.plan(TIP_MINUS_150).trajectory
        elsewhere.header.frame_id = 'world'
        self.refused(elsewhere, "not in the node's frame")
        self.reset(FIELD, 150.0 * DEG)
        self.refused(self.plan(TIP_MINUS_150).trajectory, 'tolerance must be finite', path_tolerance=-1.0)
        # The direct line through the axis, under the rate limits, snaps out of the plane: not stable all along.
        direct = self.plan(TIP_MINUS_150).trajectory
        a, b = field_vector(FIELD, 150.0 * DEG), field_vector(FIELD, -150.0 * DEG)
        n = 60
        direct.waypoints = []
        t = 0.0
        for i in range(n + 1):
            u = i / float(n)
            w = FieldWaypoint()
            w.field.x, w.field.y, w.field.z = tuple(x + u * (y - x) for x, y in zip(a, b))
            if i > 0:
                # Each segment 1 % slower than the rate limits (~max_turn_rate, ~max_field_rate) allow.
                q = direct.waypoints[-1].field
                turn = abs(math.atan2(q.x * w.field.y - q.y * w.field.x, q.x * w.field.x + q.y * w.field.y))
                change = abs(math.hypot(w.field.x, w.field.y) - math.hypot(q.x, q.y))
                t += 1.01 * max(turn / (math.pi / 4.0), change / 0.02)
            w.time_from_start = rospy.Duration.from_sec(t)
            direct.waypoints.append(w)
        self.refused(direct, 'not stable all along')
        self.refused(direct, 'out_of_plane')
        # Nothing was commanded by any of them.
        self.assertEqual(self.commands.since(start), [])

    def test_2_end_to_end(self):
        self.reset(FIELD, 150.0 * DEG)
        answer = self.plan(TIP_MINUS_150)
        trajectory = answer.trajectory
        duration = trajectory.waypoints[-1].time_from_start.to_sec()
        start = rospy.Time.now()
        state, result = self.run_goal(self.goal(trajectory))
        self.assertEqual(state, GoalStatus.SUCCEEDED, result.message)
        self.assertEqual(result.error_code, ExecuteFieldTrajectoryResult.SUCCESSFUL, result.message)
        time.sleep(0.2)
        received = [c for (c, _, _) in self.streamed(start)]
        expected = ticks(duration)
        self.assertEqual(len(received), len(expected))
        for k, (c, t) in enumerate(zip(received, expected)):
            b, s = interpolate(trajectory, t)
            self.assertLess(dist(vec(c.field), b), FIELD_ROUNDING, 'command %d' % k)
            self.assertEqual(c.advance, s)
            self.assertAlmostEqual(c.strength, math.sqrt(sum(x * x for x in b)), delta=FIELD_ROUNDING)
            self.assertEqual(c.header.frame_id, 'mscr_base')
        stamps = [c.header.stamp.to_sec() for c in received]
        # Absolute deadlines: the k-th command k periods after the stream's start, without drift (the 2 ms figures are
        # the benchmark's, bench/ros_exec_bench.py; a shared test machine may delay single commands). The start is the
        # stamps' median offset from their deadlines, not the first stamp: a first command published late, which
        # delays none of the others, would shift every deviation by its delay.
        offset = statistics.median(stamps[k] - expected[k] for k in range(len(stamps)))
        deviations = [abs(stamps[k] - expected[k] - offset) for k in range(len(stamps))]
        late = 'the first command %.3g s off the start, the worst %.3g s' % (stamps[0] - offset, max(deviations))
        self.assertLess(statistics.median(deviations), 0.002, late)
        self.assertLess(max(deviations), 0.05, late)
        self.assertTrue(all(b >= a for a, b in zip(stamps, stamps[1:])))
        # Feedback: the waypoints passed, in order, up to the last.
        fb = [f.feedback for f in self.feedback.since(start)]
        self.assertEqual(len(fb), len(expected))
        self.assertEqual([f.waypoint for f in fb], sorted(f.waypoint for f in fb))
        self.assertEqual(fb[-1].waypoint, len(trajectory.waypoints) - 1)
        self.assertLess(dist(vec(fb[-1].predicted_tip), vec(answer.arrival_tip)), 1e-9)
        self.assertFalse(fb[-1].has_measurement)
        self.assertTrue(math.isnan(fb[-1].tip_error))
        # The commanded state is the plan's end.
        self.assertLess(dist(vec(result.last_command.field), vec(trajectory.waypoints[-1].field)), FIELD_ROUNDING)
        last_state = self.states.since(start)[-1]
        self.assertLess(dist(vec(last_state.field), vec(answer.goal_field)), 1e-9)
        self.assertEqual(last_state.advance, answer.goal_advance)
        # And a second execution of the same plan is refused: it no longer starts there.
        self.refused(trajectory, 'does not start at the commanded state')

    def test_3_cancel(self):
        self.reset(FIELD, 150.0 * DEG)
        trajectory = self.plan(TIP_MINUS_150).trajectory
        start = rospy.Time.now()
        self.client.send_goal(self.goal(trajectory))
        self.wait_feedback(start, 0.8)
        cancelled = rospy.Time.now()
        self.client.cancel_goal()
        self.assertTrue(wait_done(self.client, RESULT_TIMEOUT))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        result = self.client.get_result()
        self.assertEqual(result.error_code, ExecuteFieldTrajectoryResult.SUCCESSFUL)
        self.assertIn('held', result.message)
        time.sleep(0.3)
        streamed = self.streamed(start)
        held, goal_id, fb = streamed[-1]
        self.assertIsNone(fb, 'the last command is the hold, which has no feedback')
        before = streamed[-2][0]
        self.assertIsNotNone(streamed[-2][2])
        # The stream stops within one period of the cancel, and the held field is the last commanded one.
        self.assertLess((held.header.stamp - cancelled).to_sec(), PERIOD)
        self.assertLess((before.header.stamp - cancelled).to_sec(), PERIOD)
        self.assertEqual(vec(held.field), vec(before.field))
        self.assertEqual(vec(result.last_command.field), vec(held.field))
        self.assertLess(len(streamed), len(ticks(trajectory.waypoints[-1].time_from_start.to_sec())))
        # The commanded state is the held field, and a subscriber that comes now gets it latched (not the plan's end,
        # which ~plan published last before).
        last_state = self.states.since(start)[-1]
        self.assertLess(dist(vec(last_state.field), vec(held.field)), 1e-12)
        self.assertLess(dist(vec(self.latched_state().field), vec(held.field)), 1e-12)

    def test_4_new_goal_preempts(self):
        self.reset(FIELD, 150.0 * DEG)
        first = self.plan(TIP_MINUS_150).trajectory  # then ~plan starts from its end
        second = self.plan(TIP_PLUS_150).trajectory
        end = first.waypoints[-1].time_from_start.to_sec()
        hold = FieldWaypoint()
        hold.field = first.waypoints[-1].field
        hold.advance = first.waypoints[-1].advance
        hold.time_from_start = rospy.Duration.from_sec(end + 3.0)
        first.waypoints.append(hold)
        start = rospy.Time.now()
        self.client.send_goal(self.goal(first))
        self.wait_feedback(start, end + 0.3)  # holding at the end of the first
        self.other.send_goal(self.goal(second))
        self.assertTrue(wait_done(self.other, RESULT_TIMEOUT))
        self.assertTrue(wait_done(self.client, RESULT_TIMEOUT))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED, self.client.get_result().message)
        self.assertEqual(self.other.get_state(), GoalStatus.SUCCEEDED, self.other.get_result().message)
        expected = len(ticks(second.waypoints[-1].time_from_start.to_sec()))

        def second_done(streamed):
            ids = [g for (_, g, _) in streamed if g is not None]
            return bool(ids) and len([1 for g in ids if g == ids[-1]]) >= expected

        time.sleep(0.2)
        streamed = self.streamed_when(start, second_done)
        ids = [g for (_, g, _) in streamed if g is not None]
        first_id, second_id = ids[0], ids[-1]
        self.assertNotEqual(first_id, second_id)
        # One stream, then the other: the goal ids change once, in arrival order and in the stamps.
        switches = sum(1 for a, b in zip(ids, ids[1:]) if a != b)
        self.assertEqual(switches, 1)
        stamps = [c.header.stamp for (c, _, _) in streamed]
        self.assertEqual(stamps, sorted(stamps))
        # Each command on its own trajectory at its own time from start.
        for c, goal_id, fb in streamed:
            if fb is None:
                continue
            trajectory = first if goal_id == first_id else second
            b, _ = interpolate(trajectory, fb.time_from_start.to_sec())
            self.assertLess(dist(vec(c.field), b), FIELD_ROUNDING)
        self.assertEqual(len([1 for (_, g, _) in streamed if g == second_id]), expected)

    def test_5_single_command_stops_a_stream(self):
        self.reset(FIELD, 150.0 * DEG)
        trajectory = self.plan(TIP_MINUS_150).trajectory
        start = rospy.Time.now()
        self.client.send_goal(self.goal(trajectory))
        self.wait_feedback(start, 0.5)
        r = ReachRequest()
        r.target.header.frame_id = 'mscr_base'
        r.target.point.x, r.target.point.y = 0.0192, 0.0212
        reached = self.reach_srv(r)
        self.assertTrue(reached.success, reached.message)
        self.assertTrue(wait_done(self.client, RESULT_TIMEOUT))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        self.assertIn('single command', self.client.get_result().message)
        time.sleep(0.3)
        streamed = self.streamed(start)
        last, goal_id, _ = streamed[-1]
        self.assertIsNone(goal_id)
        self.assertLess(dist(vec(last.field), vec(reached.field)), 1e-15)
        # The hold, then the reach's command: nothing of the stream after it.
        self.assertEqual(vec(streamed[-2][0].field), vec(streamed[-3][0].field))

    def test_6_tolerances(self):
        self.reset(FIELD, 150.0 * DEG)
        trajectory = self.plan(TIP_MINUS_150).trajectory
        # The measured tip echoes the predicted one, stamped as its command: within a path tolerance of 0.1 mm.
        def echo_tip(m):
            p = PointStamped()
            p.header.stamp = m.feedback.command.header.stamp
            p.header.frame_id = 'mscr_base'
            p.point = m.feedback.predicted_tip
            self.tip.publish(p)

        self.feedback.hook = echo_tip
        start = rospy.Time.now()
        try:
            state, result = self.run_goal(self.goal(trajectory, path_tolerance=1e-4))
        finally:
            self.feedback.hook = None
        self.assertEqual(state, GoalStatus.SUCCEEDED, result.message)
        measured = [f.feedback for f in self.feedback.since(start) if f.feedback.has_measurement]
        self.assertGreater(len(measured), 10)
        # Each measurement is the tip of the command in effect at its stamp: no error at all.
        self.assertLess(max(f.tip_error for f in measured), 1e-12)

        # A tip 1 m away: the path tolerance stops the stream and holds the field.
        self.reset(FIELD, 150.0 * DEG)
        trajectory = self.plan(TIP_MINUS_150).trajectory
        stop = threading.Event()

        def far():
            while not stop.is_set():
                p = PointStamped()
                p.header.stamp = rospy.Time.now()
                p.header.frame_id = 'mscr_base'
                p.point.x = 1.0
                self.tip.publish(p)
                time.sleep(0.01)

        thread = threading.Thread(target=far)
        thread.start()
        try:
            state, result = self.run_goal(self.goal(trajectory, path_tolerance=1e-3))
            self.assertEqual(state, GoalStatus.ABORTED)
            self.assertEqual(result.error_code, ExecuteFieldTrajectoryResult.PATH_TOLERANCE_VIOLATED, result.message)
            self.assertIn('path tolerance', result.message)
            # And at the goal: played to the end, then the measured tip is 1 m off.
            self.reset(FIELD, 150.0 * DEG)
            trajectory = self.plan(TIP_MINUS_150).trajectory
            state, result = self.run_goal(self.goal(trajectory, goal_tolerance=1e-3))
            self.assertEqual(state, GoalStatus.ABORTED)
            self.assertEqual(result.error_code, ExecuteFieldTrajectoryResult.GOAL_TOLERANCE_VIOLATED, result.message)
            self.assertIn('goal tolerance', result.message)
        finally:
            stop.set()
            thread.join()
        # Without measurements a goal tolerance cannot be checked: it says so.
        time.sleep(0.2)
        self.reset(FIELD, 150.0 * DEG)
        trajectory = self.plan(TIP_MINUS_150).trajectory
        state, result = self.run_goal(self.goal(trajectory, goal_tolerance=1e-3))
        self.assertEqual(result.error_code, ExecuteFieldTrajectoryResult.GOAL_TOLERANCE_VIOLATED, result.message)
        self.assertIn('no tip came', result.message)

    def test_8_plan_executes(self):
        """~plan with execute: the safe plan is sent to ~execute, which plays it whole; without it, nothing moves."""
        results = Collector(NODE + '/execute/result', ExecuteFieldTrajectoryActionResult)
        deadline = time.time() + 10.0
        while results.sub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)
        self.reset(FIELD, 150.0 * DEG)
        start = rospy.Time.now()
        r = PlanRequest()
        r.target.header.frame_id = 'mscr_base'
        r.target.point.x, r.target.point.y, r.target.point.z = TIP_MINUS_150
        r.fix_advance = True
        r.execute = True
        answer = self.plan_srv(r)
        self.assertTrue(answer.success, answer.message)
        self.assertIn('sent to ~execute', answer.message)
        deadline = time.time() + RESULT_TIMEOUT
        while not results.since(start) and time.time() < deadline:
            time.sleep(0.01)
        done = results.since(start)
        self.assertEqual(len(done), 1)
        self.assertEqual(done[0].status.status, GoalStatus.SUCCEEDED, done[0].result.message)
        time.sleep(0.2)
        duration = answer.trajectory.waypoints[-1].time_from_start.to_sec()
        received = self.commands.since(start)
        self.assertEqual(len(received), len(ticks(duration)))
        self.assertLess(dist(vec(received[-1].field), vec(answer.goal_field)), 1e-9)
        # Without execute the plan is published and nothing is commanded.
        self.reset(FIELD, 150.0 * DEG)
        # ~field_state (~plan's room) and ~execute publish the current state through one handle: a subscriber that
        # comes now gets the newest, the field just reported, not the end of the execution before it.
        self.assertLess(dist(vec(self.latched_state().field), field_vector(FIELD, 150.0 * DEG)), 1e-12)
        start = rospy.Time.now()
        r.execute = False
        answer = self.plan_srv(r)
        self.assertTrue(answer.success, answer.message)
        self.assertNotIn('~execute', answer.message)
        time.sleep(0.5)
        self.assertEqual(self.commands.since(start), [])
        self.assertEqual(results.since(start), [])

    def test_7_coils(self):
        """With a system of coils: every streamed command has its currents under the same header, and a trajectory
        the coils cannot make is refused."""
        rospy.wait_for_service(COILS + '/plan', STARTUP_TIMEOUT)
        client = actionlib.SimpleActionClient(COILS + '/execute', ExecuteFieldTrajectoryAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(STARTUP_TIMEOUT)))
        commands = Collector(COILS + '/field_command', FieldCommand)
        currents = Collector(COILS + '/coil_currents', CoilCurrents)
        deadline = time.time() + 10.0
        while (commands.sub.get_num_connections() == 0 or currents.sub.get_num_connections() == 0) and \
                time.time() < deadline:
            time.sleep(0.05)
        r = PlanRequest()
        r.target.header.frame_id = 'coil_base'
        r.target.point.x, r.target.point.y = 0.0192, 0.0212
        answer = rospy.ServiceProxy(COILS + '/plan', Plan)(r)
        self.assertTrue(answer.success, answer.message)
        start = rospy.Time.now()
        client.send_goal(self.goal(answer.trajectory))
        self.assertTrue(wait_done(client, RESULT_TIMEOUT))
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED, client.get_result().message)
        time.sleep(0.3)
        streamed = commands.since(start)
        self.assertEqual(len(streamed), len(ticks(answer.trajectory.waypoints[-1].time_from_start.to_sec())))
        by_stamp = dict((c.header.stamp, c) for c in currents.since(start))
        for c in streamed:
            self.assertEqual(c.header.frame_id, 'coil_base')
            self.assertIn(c.header.stamp, by_stamp)
            self.assertEqual(len(by_stamp[c.header.stamp].currents), 8)
        # The waypoints' currents (the plan's) are the streamed ones where a tick falls on a waypoint: the first.
        self.assertEqual(list(by_stamp[streamed[0].header.stamp].currents),
                         list(answer.trajectory.waypoints[0].currents))
        # 80 mT at 90 deg, ramped from the commanded state at 20 mT/s: within max_field and the rates, stable, but
        # beyond the coils at the clamp.
        end = answer.trajectory.waypoints[-1]
        ramp = FieldTrajectory()
        ramp.header.frame_id = 'coil_base'
        first = FieldWaypoint()
        first.field, first.advance = end.field, end.advance
        last = FieldWaypoint()
        last.field.y = 0.08
        last.time_from_start = rospy.Duration.from_sec(1.01 * max(
            abs(0.08 - math.sqrt(end.field.x ** 2 + end.field.y ** 2 + end.field.z ** 2)) / 0.02,
            math.acos(end.field.y / math.sqrt(end.field.x ** 2 + end.field.y ** 2 + end.field.z ** 2)) / (math.pi / 4)))
        ramp.waypoints = [first, last]
        client.send_goal(self.goal(ramp))
        self.assertTrue(wait_done(client, RESULT_TIMEOUT))
        result = client.get_result()
        self.assertEqual(result.error_code, ExecuteFieldTrajectoryResult.INVALID_GOAL, result.message)
        self.assertIn('current limits', result.message)


if __name__ == '__main__':
    rostest.rosrun(PKG, 'execute', Execute)
