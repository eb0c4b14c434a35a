#!/usr/bin/python3
"""The closed loop through ROS (loop.test): ~reach_target on the simulator of a catheter that differs from the
planner's model (EI x 1.2, A M x 0.9, a 1 mT field offset along y, 0.1 mm of tip noise, 20 ms of latency).

- Three reachable targets (the model's own tips at fields well inside max_field, found by ~predict), reached one after
  the other from where the last one ended: each within 0.2 mm in at most 5 corrections, the first one's open-loop
  move missing by more than a millimetre; the feedback after each move, ~model_estimate published.
- A planner whose ~tip_measurement nothing publishes stops with NO_MEASUREMENT after the goal's timeout.
- Bad goals are refused with INVALID_GOAL: a tolerance of zero, no corrections, a target that is not finite.
- A cancel during a move stops it with PREEMPTED, and the next goal reaches its target from where it stopped.
"""
import math
import time
import unittest

import actionlib
import rospy
import rostest
from geometry_msgs.msg import PointStamped
from mscr_planner.msg import ModelEstimate, ReachTargetAction, ReachTargetGoal, ReachTargetResult
from mscr_planner.srv import Predict

from goal_wait import wait_done

PKG = 'mscr_planner'
FRAME = 'mscr_base'
TOLERANCE = 2e-4  # [m] the goal for the worst case
MAX_CORRECTIONS = 5
# The targets: the model's tips at these fields (strength [T], angle, azimuth [rad]).
FIELDS = [(0.02, 1.3, 0.3), (0.025, 1.6, -0.5), (0.012, 2.0, 0.8)]
STARTUP_TIMEOUT = 60.0  # [s]


def goal(x, y, z, tolerance=TOLERANCE, corrections=MAX_CORRECTIONS, timeout=0.0):
    g = ReachTargetGoal()
    g.target.header.frame_id = FRAME
    g.target.point.x, g.target.point.y, g.target.point.z = x, y, z
    g.tolerance = tolerance
    g.max_corrections = corrections
    g.measurement_timeout = timeout
    return g


class Loop(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('loop_test', anonymous=True)
        cls.client = actionlib.SimpleActionClient('/mscr_planner/reach_target', ReachTargetAction)
        assert cls.client.wait_for_server(rospy.Duration(STARTUP_TIMEOUT)), 'no ~reach_target'
        cls.blind = actionlib.SimpleActionClient('/mscr_planner_blind/reach_target', ReachTargetAction)
        assert cls.blind.wait_for_server(rospy.Duration(STARTUP_TIMEOUT)), 'no blind ~reach_target'
        rospy.wait_for_service('/mscr_planner/predict', STARTUP_TIMEOUT)
        cls.predict = rospy.ServiceProxy('/mscr_planner/predict', Predict)
        cls.estimates = []
        rospy.Subscriber('/mscr_planner/model_estimate', ModelEstimate, cls.estimates.append)

    def send(self, client, g, wait=60.0):
        feedback = []
        client.send_goal(g, feedback_cb=feedback.append)
        self.assertTrue(wait_done(client, wait), 'no result')
        result = client.get_result()
        # The feedback and the result come on topics of their own: the last feedback may come just after the result.
        deadline = time.time() + 1.0
        while len(feedback) < len(result.errors) and time.time() < deadline:
            time.sleep(0.01)
        return result, feedback

    def test_1_reaches_targets(self):
        for i, (strength, angle, azimuth) in enumerate(FIELDS):
            p = self.predict(field_strength=strength, field_angle=angle, field_azimuth=azimuth, advance=0.0)
            self.assertTrue(p.success, p.message)
            t = p.tip
            result, feedback = self.send(self.client, goal(t.x, t.y, t.z))
            print('target %d: %s; errors %s, compute %s' % (i, result.message, ['%.3g' % e for e in result.errors],
                  ['%.3g' % f.compute_time for f in feedback]))
            self.assertEqual(result.status, ReachTargetResult.REACHED, result.message)
            self.assertLessEqual(result.corrections, MAX_CORRECTIONS)
            self.assertLessEqual(result.error, TOLERANCE)
            self.assertEqual(len(result.errors), result.corrections + 1)
            # A feedback after each move, with the error the result lists for it. The last one comes just before the
            # result, on a topic of its own: a client that has the result first drops it (actionlib ignores feedback of
            # a finished goal).
            self.assertGreaterEqual(len(feedback), result.corrections)
            self.assertEqual([f.correction for f in feedback], list(range(len(feedback))))
            for f in feedback:
                self.assertEqual(f.error, result.errors[f.correction])
                self.assertGreater(f.compute_time, 0.0)
            m = result.measured_tip.point
            self.assertAlmostEqual(math.sqrt((m.x - t.x) ** 2 + (m.y - t.y) ** 2 + (m.z - t.z) ** 2), result.error,
                                   places=12)
            if i == 0:
                # Open loop, the model misses the different catheter by millimetres.
                self.assertGreater(result.open_loop_error, 1e-3)
                self.assertGreaterEqual(result.corrections, 1)
        # The estimate was published after every move, and it moved from the design's ratio towards the true one
        # (0.9 / 1.2 = 0.75).
        deadline = time.time() + 2.0
        while time.time() < deadline and (not self.estimates or self.estimates[-1].measurements == 0):
            time.sleep(0.05)
        last = self.estimates[-1]
        self.assertGreater(last.measurements, len(FIELDS))
        self.assertLess(abs(last.ratio - 0.75), abs(1.0 - 0.75))

    def test_2_no_measurement(self):
        p = self.predict(field_strength=0.015, field_angle=1.0, field_azimuth=0.0, advance=0.0)
        t = p.tip
        started = time.time()
        result, feedback = self.send(self.blind, goal(t.x, t.y, t.z, timeout=0.5))
        self.assertEqual(result.status, ReachTargetResult.NO_MEASUREMENT, result.message)
        self.assertIn('no measured tip', result.message)
        self.assertEqual(feedback, [])
        self.assertTrue(math.isnan(result.error))
        self.assertLess(time.time() - started, 30.0)

    def test_3_bad_goals(self):
        for g, words in [(goal(0.02, 0.01, 0.0, tolerance=0.0), 'tolerance'),
                         (goal(0.02, 0.01, 0.0, tolerance=float('nan')), 'tolerance'),
                         (goal(0.02, 0.01, 0.0, corrections=0), 'max_corrections'),
                         (goal(0.02, 0.01, 0.0, timeout=-1.0), 'measurement_timeout'),
                         (goal(float('nan'), 0.01, 0.0), '')]:
            result, feedback = self.send(self.client, g, wait=10.0)
            self.assertEqual(result.status, ReachTargetResult.INVALID_GOAL, result.message)
            self.assertIn(words, result.message)
            self.assertEqual(feedback, [])

    def test_4_cancel(self):
        far = self.predict(field_strength=0.04, field_angle=2.4, field_azimuth=-1.0, advance=0.0)
        self.assertTrue(far.success, far.message)
        self.client.send_goal(goal(far.tip.x, far.tip.y, far.tip.z))
        time.sleep(0.3)
        self.client.cancel_goal()
        self.assertTrue(wait_done(self.client, 10.0), 'no result after the cancel')
        result = self.client.get_result()
        self.assertEqual(result.status, ReachTargetResult.PREEMPTED, result.message)
        self.assertEqual(self.client.get_state(), actionlib.GoalStatus.PREEMPTED)
        p = self.predict(field_strength=0.02, field_angle=1.0, field_azimuth=0.0, advance=0.0)
        result, _ = self.send(self.client, goal(p.tip.x, p.tip.y, p.tip.z))
        self.assertEqual(result.status, ReachTargetResult.REACHED, result.message)
        self.assertLessEqual(result.error, TOLERANCE)


if __name__ == '__main__':
    rostest.rosrun(PKG, 'loop', Loop)
