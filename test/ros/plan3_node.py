#!/usr/bin/python3
"""~plan with a navigation system of coils: the core's 3-D rule (mscr_rod3_plan_compute), the uniform planner's
routes each followed in 3-D in the coils' real field with the full Hessian's verdict and chosen by the 3-D verdicts.

- An exactly uniform system (interior order-1 sources, 1 mT per ampere along x, y and z: the currents are the field
  at the clamp in mT): the turn through the axis (20 mT, psi 170 to -170 degrees, the target the tip of the ideal
  system's -170 degrees by `mscr shape`) is planned safe with model "rod3", and on every route the 3-D verdict is the
  uniform one; the route and duration are the tool's (`mscr path --system`, another front end on the same core); the
  goal's 3-D tip is the uniform one and on the target. The direct route forced is unsafe in both models, its 3-D snap
  where its field crosses the axis, (20 cos 170 deg, 0, 0) mT.
- The 8-coil example, the clamp at (-15, 0, 0) mm of the system's frame by tf: the same turn at alpha 0.2 rad (the
  target the tool's 3-D tip of that field): the azimuth route is safe in the uniform model but snaps in 3-D, and
  low-field is chosen, safe in 3-D; its last currents put the tool's 3-D rod on the reply's goal and arrival tips,
  and the tool's uniform model on uniform_goal_tip. ~field_trajectory carries the chosen route's trajectory. With
  ~uniform_model true the node plans with the uniform model alone (model "uniform").
- The core plans without the node's mutex: a ~predict during the 8-coil plan is answered before it, and a
  ~field_state taken meanwhile makes the plan stale (SOLVER_FAILED, nothing published).
- An unsafe plan publishes nothing and leaves the current state. An advance change (the 3-D follow does not move the
  shaft), a bad route and a target that is not finite are INVALID_REQUEST, and the node keeps serving; a press force
  is left to ~contact (press_field_strength NaN).
"""
import math
import os
import threading
import time
import unittest

import rospy
import rostest
from mscr_planner.msg import FieldCommand, FieldTrajectory
from mscr_planner.srv import Plan, PlanRequest, Predict

from collected import Collected
from rig import executable, field_vector, joined, place_clamps, tool_json

PKG = 'mscr_planner'
UNIFORM = '/mscr_planner_plan3_uniform'  # the exactly uniform system, advances up to 1 cm
EIGHT = '/mscr_planner_plan3_eight'  # the 8-coil example with its limits
EIGHT_UNIFORM = '/mscr_planner_plan3_eight_uniform'  # the same, ~uniform_model true
NODES = (UNIFORM, EIGHT, EIGHT_UNIFORM)
HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(os.path.dirname(os.path.dirname(HERE)), 'config')
DESIGN = os.path.join(CONFIG, 'default.yaml')
UNIFORM_CALIBRATION = os.path.join(HERE, 'config', 'uniform_system.yaml')
UNIFORM_LIMITS = os.path.join(HERE, 'config', 'uniform_system_limits.yaml')
EIGHT_CALIBRATION = os.path.join(CONFIG, 'systems', 'eight_coils.yaml')
EIGHT_LIMITS = os.path.join(CONFIG, 'systems', 'eight_coils_limits.yaml')
# Where the clamps sit in the system's frame, the clamp's axes the system's: the uniform system's anywhere (its field
# is the same everywhere), the 8-coil example's at bench_rod3_plan's (-15, 0, 0) mm.
UNIFORM_CLAMP = (0.004, -0.006, 0.005)
EIGHT_CLAMP = (-0.015, 0.0, 0.0)
STARTUP_TIMEOUT = 60.0  # [s]
MESSAGE_TIMEOUT = 10.0  # [s]
FIELD = 0.02  # [T]
FROM_PSI, TO_PSI = math.radians(170.0), math.radians(-170.0)
EIGHT_ALPHA = 0.2  # [rad]
LENGTH = 0.03  # [m] the design's magnetic length
REACH_TOLERANCE = 1e-6  # [m] the core's reach tolerance
# The node's tips against the tool's for the same currents and clamp: the same solver on inputs equal to rounding.
TOOL_TOLERANCE = 1e-9  # [m]
# In the exactly uniform system the 3-D rod is the planar one: tips equal to the solvers' tolerances.
SAME_TIP = 1e-9 * LENGTH  # [m]


def distance(p, q):
    return math.sqrt(sum((a - b) ** 2 for a, b in zip(p, q)))


def xyz(v):
    return (v.x, v.y, v.z)


def verdicts(line):
    """(route, uniform safe, 3-D safe) of a routes_3d line "route: uniform safe|unsafe, 3-D safe|unsafe"."""
    route, rest = line.split(': ', 1)
    uniform, rod3 = rest.split(', ')
    assert uniform.startswith('uniform ') and rod3.startswith('3-D '), line
    return route, uniform == 'uniform safe', rod3 == '3-D safe'


class Plan3Node(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node('plan3_node_test', anonymous=True)
        cls.tool_path = executable('mscr')
        unturned = (0.0, 0.0, 0.0)
        cls.broadcaster = place_clamps([(UNIFORM, UNIFORM_CLAMP, unturned), (EIGHT, EIGHT_CLAMP, unturned),
                                        (EIGHT_UNIFORM, EIGHT_CLAMP, unturned)])
        cls.states = {n: Collected(n + '/current_state', FieldCommand) for n in NODES}
        cls.trajectories = {n: Collected(n + '/field_trajectory', FieldTrajectory) for n in NODES}
        cls.field_state = {n: rospy.Publisher(n + '/field_state', FieldCommand, queue_size=1, latch=True)
                           for n in NODES}
        for node in NODES:
            rospy.wait_for_service(node + '/plan', timeout=STARTUP_TIMEOUT)
        deadline = time.time() + STARTUP_TIMEOUT
        for p in cls.field_state.values():
            while p.get_num_connections() < 1 and time.time() < deadline:
                time.sleep(0.05)
        # The targets: the tip of psi -170 degrees in the ideal system (the uniform one's 3-D rod), and the 3-D tip of
        # the 8-coil example's field of psi -170 degrees, alpha 0.2 rad at its clamp.
        ideal = cls.tool('shape', '--design-file', DESIGN, '--field-mT', repr(1e3 * FIELD), '--angle-deg', '-170')
        cls.uniform_target = tuple(ideal['tip_%s_m' % a] for a in 'xyz')
        eight = cls.tool('shape', '--design-file', DESIGN, '--system', EIGHT_CALIBRATION, '--clamp-at-m',
                         joined(EIGHT_CLAMP), '--field-mT', repr(1e3 * FIELD), '--angle-deg', '-170',
                         '--azimuth-deg', repr(math.degrees(EIGHT_ALPHA)))
        cls.eight_target = tuple(eight['tip_%s_m' % a] for a in 'xyz')

    @classmethod
    def tool(cls, *flags):
        return tool_json(cls.tool_path, flags, exits=(0, 1))

    def start_at(self, node, b):
        """Make the field b [T] at advance 0 the node's current state through ~field_state."""
        command = FieldCommand()
        command.field.x, command.field.y, command.field.z = b
        seen = self.states[node].count()
        self.field_state[node].publish(command)
        state = self.states[node].wait_for(seen, lambda m: distance(xyz(m.field), b) <= 1e-12, MESSAGE_TIMEOUT, newest=True)
        self.assertIsNotNone(state, node + ': ~field_state not taken')

    def plan(self, node, target, route='', **kwargs):
        request = PlanRequest(route=route, **kwargs)
        request.target.point.x, request.target.point.y, request.target.point.z = target
        deadline = time.time() + MESSAGE_TIMEOUT
        while True:  # the clamp's static transform may still be on its way to the node's listener
            r = rospy.ServiceProxy(node + '/plan', Plan)(request)
            if r.status != r.TRANSFORM_FAILED or time.time() > deadline:
                return r
            time.sleep(0.1)

    def check_published(self, node, r):
        """~field_trajectory carries the reply's trajectory."""
        def same(m):
            return len(m.waypoints) == len(r.trajectory.waypoints) and all(
                xyz(a.field) == xyz(b.field) and list(a.currents) == list(b.currents)
                for a, b in zip(m.waypoints, r.trajectory.waypoints))
        self.assertIsNotNone(self.trajectories[node].wait_for(0, same, MESSAGE_TIMEOUT, newest=True),
                             node + ': the reply\'s trajectory was not published')

    def test_1_uniform_system_turn(self):
        self.start_at(UNIFORM, field_vector(FIELD, FROM_PSI, 0.0))
        r = self.plan(UNIFORM, self.uniform_target)
        self.assertEqual(r.status, r.OK, r.message)
        self.assertTrue(r.success and r.safe and r.uniform_safe, r.message)
        self.assertEqual(r.model, 'rod3')
        self.assertEqual(len(r.routes_3d), 4, r.routes_3d)
        lines = [verdicts(line) for line in r.routes_3d]
        self.assertEqual([v[0] for v in lines], ['direct', 'great-circle', 'azimuth', 'low-field'])
        for route, uniform, rod3 in lines:
            self.assertEqual(uniform, rod3, '%s: the 3-D verdict is the uniform one' % route)
        self.assertEqual([v[1:] for v in lines], [(False, False), (False, False), (True, True), (True, True)])
        self.assertIn(r.route, ('azimuth', 'low-field'))
        self.assertFalse(r.has_snap)
        # The tool plans the same route, as long, from the same start to the same target.
        tool = self.tool('path', '--design-file', DESIGN, '--system', UNIFORM_CALIBRATION, '--limits', UNIFORM_LIMITS,
                         '--clamp-at-m', joined(UNIFORM_CLAMP), '--from-field-mT', repr(1e3 * FIELD),
                         '--from-angle-deg', '170', '--to-target-m', joined(self.uniform_target))
        self.assertEqual((tool['route'], tool['variant']), (r.route, r.variant))
        self.assertAlmostEqual(tool['duration_s'], r.duration, delta=1e-9)
        self.assertEqual(len(tool['waypoints']), len(r.trajectory.waypoints))
        # The goal on the target, its 3-D tip the uniform one; the rod arrives there.
        self.assertLessEqual(distance(xyz(r.goal_tip), self.uniform_target), REACH_TOLERANCE)
        self.assertAlmostEqual(r.distance, distance(xyz(r.goal_tip), self.uniform_target), delta=1e-12)
        self.assertLessEqual(distance(xyz(r.goal_tip), xyz(r.uniform_goal_tip)), SAME_TIP)
        self.assertLessEqual(distance(xyz(r.arrival_tip), xyz(r.goal_tip)), SAME_TIP)
        self.assertAlmostEqual(r.goal_field_strength, FIELD, delta=1e-3 * FIELD)
        # 1 mT per ampere, the clamp's axes the system's: every waypoint's currents are its field in mT.
        for w in r.trajectory.waypoints:
            self.assertEqual(len(w.currents), 3)
            self.assertLessEqual(distance(w.currents, [1e3 * v for v in xyz(w.field)]), 1e-9)
        self.assertEqual(len(r.tip_track.poses), len(r.trajectory.waypoints))
        self.assertLessEqual(distance(xyz(r.tip_track.poses[-1].pose.position), xyz(r.goal_tip)), SAME_TIP)
        self.check_published(UNIFORM, r)

    def test_2_uniform_system_direct(self):
        self.start_at(UNIFORM, field_vector(FIELD, FROM_PSI, 0.0))
        states, trajectories = self.states[UNIFORM].count(), self.trajectories[UNIFORM].count()
        r = self.plan(UNIFORM, self.uniform_target, route='direct')
        self.assertEqual(r.status, r.UNSAFE_PATH, r.message)
        self.assertFalse(r.success or r.safe or r.uniform_safe, r.message)
        self.assertEqual((r.model, r.route), ('rod3', 'direct'))
        self.assertEqual(r.routes_3d, ['direct: uniform unsafe, 3-D unsafe'])
        self.assertTrue(r.has_snap, r.message)
        self.assertIn(r.snap_kind, ('fold', 'unstable'))
        # On the straight line from psi 170 to -170 degrees the field crosses the axis at (20 cos 170 deg, 0, 0) mT.
        self.assertLessEqual(distance(xyz(r.snap_field), (FIELD * math.cos(FROM_PSI), 0.0, 0.0)), 1e-6, r.snap_field)
        self.assertTrue(0.0 < r.snap_time < r.duration, r.snap_time)
        self.assertIn('not safe in the coils\' field', r.message)
        # Nothing is published and the current state stays.
        time.sleep(0.5)
        self.assertEqual(self.states[UNIFORM].count(), states)
        self.assertEqual(self.trajectories[UNIFORM].count(), trajectories)

    def test_3_eight_coils_turn(self):
        self.start_at(EIGHT, field_vector(FIELD, FROM_PSI, EIGHT_ALPHA))
        began = time.time()
        r = self.plan(EIGHT, self.eight_target)
        rospy.loginfo('plan3: ~plan of the 8-coil turn in %.2f s', time.time() - began)
        self.assertEqual(r.status, r.OK, r.message)
        self.assertTrue(r.success and r.safe, r.message)
        self.assertEqual(r.model, 'rod3')
        lines = {v[0]: v[1:] for v in (verdicts(line) for line in r.routes_3d)}
        self.assertEqual(lines['azimuth'], (True, False), r.routes_3d)
        self.assertEqual(lines['low-field'], (True, True), r.routes_3d)
        self.assertEqual(r.route, 'low-field')
        self.assertTrue(r.uniform_safe)
        self.assertFalse(r.has_snap)
        self.assertLessEqual(distance(xyz(r.goal_tip), self.eight_target), REACH_TOLERANCE)
        for w in r.trajectory.waypoints:
            self.assertEqual(len(w.currents), 8)
        # The last waypoint's currents in the tool: its 3-D rod is on the goal's and the arrival's tips, its uniform
        # model on uniform_goal_tip, millimetres away.
        last = r.trajectory.waypoints[-1].currents
        shape = self.tool('shape', '--design-file', DESIGN, '--system', EIGHT_CALIBRATION, '--clamp-at-m',
                          joined(EIGHT_CLAMP), '--currents-A', joined(last))
        tip = [shape['tip_%s_m' % a] for a in 'xyz']
        self.assertLessEqual(distance(xyz(r.goal_tip), tip), TOOL_TOLERANCE)
        self.assertLessEqual(distance(xyz(r.arrival_tip), tip), TOOL_TOLERANCE)
        self.assertLessEqual(distance(xyz(r.uniform_goal_tip), shape['uniform_tip_m']), TOOL_TOLERANCE)
        self.assertGreater(distance(xyz(r.goal_tip), xyz(r.uniform_goal_tip)), 1e-3)
        self.check_published(EIGHT, r)

    def test_3b_eight_coils_served_meanwhile(self):
        """The core plans without the node's mutex: a ~predict made while the 8-coil turn is planned (seconds) is
        answered before it; a ~field_state taken meanwhile makes the plan stale, refused with nothing published."""
        self.start_at(EIGHT, field_vector(FIELD, FROM_PSI, EIGHT_ALPHA))
        done = {}

        def plan():
            done['reply'] = self.plan(EIGHT, self.eight_target)
            done['at'] = time.time()
        thread = threading.Thread(target=plan)
        thread.start()
        time.sleep(0.3)
        p = rospy.ServiceProxy(EIGHT + '/predict', Predict)(field_strength=0.01, field_angle=1.0)
        predicted = time.time()
        self.assertEqual(p.status, p.OK, p.message)
        # Meanwhile the field controller reports another state.
        other = FieldCommand()
        other.field.x, other.field.y, other.field.z = field_vector(FIELD, math.radians(100.0), EIGHT_ALPHA)
        trajectories = self.trajectories[EIGHT].count()
        self.field_state[EIGHT].publish(other)
        thread.join(120.0)
        self.assertLess(predicted, done['at'], '~predict waited for the plan')
        r = done['reply']
        self.assertEqual(r.status, r.SOLVER_FAILED, r.message)
        self.assertIn('the current state changed while the plan was computed', r.message)
        time.sleep(0.3)
        self.assertEqual(self.trajectories[EIGHT].count(), trajectories)

    def test_4_eight_coils_uniform_model(self):
        self.start_at(EIGHT_UNIFORM, field_vector(FIELD, FROM_PSI, EIGHT_ALPHA))
        r = self.plan(EIGHT_UNIFORM, self.eight_target)
        self.assertEqual(r.model, 'uniform', r.message)
        self.assertEqual(list(r.routes_3d), [])
        self.assertEqual(r.uniform_safe, r.safe)
        self.assertEqual(xyz(r.uniform_goal_tip), xyz(r.goal_tip))
        self.assertEqual(len(r.goal_currents), 8)

    def test_5_refusals_keep_serving(self):
        self.start_at(UNIFORM, field_vector(FIELD, FROM_PSI, 0.0))
        # The 3-D follow does not move the shaft: a fixed advance other than the start's is refused by the core.
        r = self.plan(UNIFORM, self.uniform_target, fix_advance=True, advance=0.005)
        self.assertEqual(r.status, r.INVALID_REQUEST, r.message)
        self.assertFalse(r.success)
        self.assertIn('one advance', r.message)
        r = self.plan(UNIFORM, self.uniform_target, route='sideways')
        self.assertEqual(r.status, r.INVALID_REQUEST, r.message)
        r = self.plan(UNIFORM, (float('nan'), 0.0, 0.0))
        self.assertEqual(r.status, r.INVALID_REQUEST, r.message)
        # Still serving: the turn is planned as before. A press force is not planned by the 3-D rule: the goal is the
        # 3-D reach's without it, and the press is left to ~contact.
        self.start_at(UNIFORM, field_vector(FIELD, FROM_PSI, 0.0))
        r = self.plan(UNIFORM, self.uniform_target, press_force=0.2)
        self.assertEqual(r.status, r.OK, r.message)
        self.assertEqual(r.model, 'rod3')
        self.assertTrue(math.isnan(r.press_field_strength))
        self.assertTrue(r.message.endswith('; the press is left to ~contact'), r.message)
        self.assertLessEqual(distance(xyz(r.goal_tip), self.uniform_target), REACH_TOLERANCE)


if __name__ == '__main__':
    rostest.rosrun(PKG, 'plan3_node', Plan3Node)
