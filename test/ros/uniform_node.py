#!/usr/bin/python3
"""The uniform-field model's error on /diagnostics. With a navigation system of coils, every field the node commands
with currents is followed by a DiagnosticArray whose status (named '<node>: uniform field', stamped as the
FieldCommand) compares the 3-D rod in the field those currents make along the catheter with the uniform model in the
field they make at the clamp: uniform_error_m is the distance of the two tips it reports, the level is OK within
~uniform_tolerance and WARN beyond it, WARN too with the clamp outside the calibration's workspace (in_workspace
false), and the field it reports at the clamp is the commanded one (the backward model's currents make it). The
uniform tip is the node's own uniform answer for that field (~predict of the ideal node, the same design), and both tips and their distance are what
`mscr shape --system` (the tool, another front end on the same core, given the clamp's pose as roll, pitch and yaw)
answers for the currents published on ~coil_currents. The ideal system publishes no diagnostics.
"""
import math
import os
import sys
import time
import unittest

import rosgraph
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from mscr_planner.msg import CoilCurrents, FieldCommand
from mscr_planner.srv import Contact, Plan, PlanRequest, Predict, Reach, ReachRequest

from collected import Collected
from rig import executable, place_clamps, tool_json

PKG = 'mscr_planner'
STRICT = '/mscr_planner_strict'  # the 3-coil example, ~uniform_tolerance 1e-6 m
LENIENT = '/mscr_planner_lenient'  # the same, 0.1 m
OUTSIDE = '/mscr_planner_outside'  # the 3-coil example without limits, its clamp outside the workspace, 0.1 m
EIGHT = '/mscr_planner_eight'  # the 8-coil example without limits, the default tolerance
IDEAL = '/mscr_planner_ideal'
SYSTEM_NODES = (STRICT, LENIENT, OUTSIDE, EIGHT)
DEFAULT_TOLERANCE = 5e-4  # [m] ~uniform_tolerance's default
# The design every node loads.
DEFAULT_DESIGN = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), 'config',
                              'default.yaml')
STARTUP_TIMEOUT = 60.0  # [s]
MESSAGE_TIMEOUT = 10.0  # [s] for a message that must come (the 3-D solve from the straight rod is part of it)
QUIET_TIME = 2.0  # [s] for a message that must not come
# Where the clamps sit in the system's frame: inside the workspaces ([-6, 6] cm and [-5, 5] cm on each axis) with a
# rotation of no symmetry, and outside the 3-coil workspace along x.
CLAMP_XYZ = (0.004, -0.006, 0.005)
CLAMP_RPY = (0.3, -0.2, 0.7)
OUTSIDE_XYZ = (0.08, 0.0, 0.0)
# The tips' distance as written (every digit) against the one recomputed here from the tips as written.
DISTANCE_TOLERANCE = 1e-6  # [m]
# The backward model's currents make the field asked for to 1e-12 T; printed with every digit.
FIELD_TOLERANCE = 1e-10  # [T]
# The uniform tip against ~predict's for the field it reports: the same planar solve of the same field, to rounding.
TIP_TOLERANCE = 1e-9  # [m]
# The node's tips against the tool's for the same currents and clamp: the same solver on inputs equal to rounding
# (the clamp's rotation from tf's quaternion here, from roll, pitch and yaw there).
TOOL_TOLERANCE = 1e-9  # [m]


def status_name(node):
    return node.lstrip('/') + ': uniform field'


class UniformNode(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node('uniform_node_test', anonymous=True)
        cls.diagnostics = Collected('/diagnostics', DiagnosticArray)
        cls.commands = {node: Collected(node + '/field_command', FieldCommand) for node in SYSTEM_NODES + (IDEAL,)}
        cls.currents = {node: Collected(node + '/coil_currents', CoilCurrents) for node in SYSTEM_NODES}
        cls.tool = executable('mscr')
        cls.broadcaster = place_clamps([(STRICT, CLAMP_XYZ, CLAMP_RPY), (LENIENT, CLAMP_XYZ, CLAMP_RPY),
                                        (OUTSIDE, OUTSIDE_XYZ, (0.0, 0.0, 0.0)), (EIGHT, CLAMP_XYZ, CLAMP_RPY)])
        for node in SYSTEM_NODES + (IDEAL,):
            for service in ('reach', 'contact', 'predict'):
                rospy.wait_for_service(node + '/' + service, timeout=STARTUP_TIMEOUT)
        # A target the rod reaches: the tip of the step-1 equilibrium at 20 mT, 150 degrees.
        tip = rospy.ServiceProxy(IDEAL + '/predict', Predict)(field_strength=0.020, field_angle=math.radians(150.0)).tip
        cls.target = (tip.x, tip.y, tip.z)
        # Connected to the four publishers of /diagnostics before anything is commanded (the topic is not latched).
        deadline = time.time() + STARTUP_TIMEOUT
        while cls.diagnostics.sub.get_num_connections() < len(SYSTEM_NODES) and time.time() < deadline:
            time.sleep(0.05)
        for c in list(cls.commands.values()) + list(cls.currents.values()):
            while c.sub.get_num_connections() < 1 and time.time() < deadline:
                time.sleep(0.05)
        cls.figures = []

    @classmethod
    def tearDownClass(cls):
        for line in cls.figures:
            sys.stderr.write(line + '\n')

    def reach(self, node):
        request = ReachRequest()
        request.target.point.x, request.target.point.y, request.target.point.z = self.target
        # The clamp's static transform may still be on its way to the node's listener.
        deadline = time.time() + MESSAGE_TIMEOUT
        while True:
            r = rospy.ServiceProxy(node + '/reach', Reach)(request)
            if r.status != r.TRANSFORM_FAILED or time.time() > deadline:
                return r
            time.sleep(0.1)

    def commanded(self, node, call):
        """Call (a service call that commands a field) on node: its answer, its FieldCommand and the status of its
        check."""
        diagnostics, commands = self.diagnostics.count(), self.commands[node].count()
        answer = call()
        self.assertTrue(answer.success, answer.message)
        command, status = self.wait_checked(node, diagnostics, commands)
        return answer, command, status

    def wait_checked(self, node, diagnostics, commands):
        """The FieldCommand after the first commands ones, and its status among the diagnostics after the first
        diagnostics ones."""
        name = status_name(node)
        command = self.commands[node].wait_beyond(commands, MESSAGE_TIMEOUT)
        self.assertIsNotNone(command, node + ': no FieldCommand')
        array = self.diagnostics.wait_for(
            diagnostics, lambda a: any(s.name == name for s in a.status) and a.header.stamp == command.header.stamp,
            MESSAGE_TIMEOUT)
        self.assertIsNotNone(array, '%s: no status %r stamped as the FieldCommand' % (node, name))
        self.assertEqual(array.header.frame_id, command.header.frame_id, 'the positions are in the clamp frame')
        status = [s for s in array.status if s.name == name]
        self.assertEqual(len(status), 1)
        return command, status[0]

    def check(self, node, status, command, tolerance, inside, hardware_id):
        """The status's promises: the error is the tips' distance, the level follows it and the workspace, the field
        at the clamp is the commanded one. Returns the values."""
        values = {kv.key: kv.value for kv in status.values}
        for key in ('uniform_error_m', 'tip_x_m', 'tip_y_m', 'tip_z_m', 'uniform_tip_x_m', 'uniform_tip_y_m',
                    'uniform_tip_z_m', 'field_x_T', 'field_y_T', 'field_z_T', 'in_workspace', 'uniform_tolerance_m'):
            self.assertIn(key, values, status)
        number = {k: float(v) for k, v in values.items() if k not in ('in_workspace', 'stable')}
        tip = [number['tip_%s_m' % a] for a in 'xyz']
        uniform = [number['uniform_tip_%s_m' % a] for a in 'xyz']
        error = number['uniform_error_m']
        self.assertAlmostEqual(error, math.sqrt(sum((a - b) ** 2 for a, b in zip(tip, uniform))),
                               delta=DISTANCE_TOLERANCE, msg=status)
        self.assertEqual(number['uniform_tolerance_m'], tolerance)
        self.assertEqual(values['in_workspace'], 'true' if inside else 'false', status)
        self.assertEqual(status.hardware_id, hardware_id)
        self.assertIn(values.get('stable'), ('true', 'false', 'not computed'), status)
        if not inside:
            self.assertEqual(status.level, DiagnosticStatus.WARN, status)
            self.assertIn('outside the workspace', status.message)
        elif error > tolerance:
            self.assertEqual(status.level, DiagnosticStatus.WARN, status)
            self.assertIn('beyond ~uniform_tolerance', status.message)
        else:
            self.assertEqual(status.level, DiagnosticStatus.OK, status)
            self.assertNotIn('outside the workspace', status.message)
        for axis, b in zip('xyz', (command.field.x, command.field.y, command.field.z)):
            self.assertAlmostEqual(number['field_%s_T' % axis], b, delta=FIELD_TOLERANCE, msg=status)
        # An inextensible rod's tip lies within its length (and the advance) of the clamp.
        self.assertLess(math.sqrt(sum(x * x for x in tip)), 0.03 + number['advance_m'] + 1e-12)
        self.figures.append('%s: uniform_error_m %.4g (tolerance %g m, level %d, in_workspace %s, stable %s), 3-D solve '
                            '%.3g ms, %.4g T at the clamp' % (
                                node, error, tolerance, status.level, values['in_workspace'], values['stable'],
                                1e3 * number['solve_time_s'],
                                math.sqrt(sum(number['field_%s_T' % a] ** 2 for a in 'xyz'))))
        return number

    def check_reach(self, node, tolerance, inside, hardware_id, rpy=None):
        r, command, status = self.commanded(node, lambda: self.reach(node))
        number = self.check(node, status, command, tolerance, inside, hardware_id)
        # The node's uniform answer for the field at the clamp: ~predict of the ideal node (the same design).
        b = [number['field_%s_T' % a] for a in 'xyz']
        predicted = rospy.ServiceProxy(IDEAL + '/predict', Predict)(
            field_strength=math.sqrt(sum(x * x for x in b)), field_angle=math.atan2(math.hypot(b[1], b[2]), b[0]),
            field_azimuth=math.atan2(b[2], b[1]), advance=number['advance_m'])
        self.assertTrue(predicted.success, predicted.message)
        for axis, x in zip('xyz', (predicted.tip.x, predicted.tip.y, predicted.tip.z)):
            self.assertAlmostEqual(number['uniform_tip_%s_m' % axis], x, delta=TIP_TOLERANCE,
                                   msg='the uniform tip is ~predict\'s of the field at the clamp: %s' % status)
        if getattr(r, 'model', '') == 'rod3':
            # The 3-D reach answers with the same two models: its tips and their distance are the status's.
            for axis in 'xyz':
                self.assertAlmostEqual(number['tip_%s_m' % axis], getattr(r.tip, axis), delta=TOOL_TOLERANCE)
                self.assertAlmostEqual(number['uniform_tip_%s_m' % axis], getattr(r.uniform_tip, axis),
                                       delta=TOOL_TOLERANCE)
            self.assertAlmostEqual(number['uniform_error_m'], r.uniform_error, delta=TOOL_TOLERANCE)
        if rpy is not None:
            self.check_against_tool(node, command, number, rpy)
        return number, status

    def check_against_tool(self, node, command, number, rpy):
        """`mscr shape --system` of the currents published beside command, at the node's clamp: the same tips and
        distance."""
        currents = self.currents[node].wait_for(0, lambda m: m.header.stamp == command.header.stamp, MESSAGE_TIMEOUT)
        self.assertIsNotNone(currents, node + ': no CoilCurrents beside the FieldCommand')
        flags = ['shape', '--design-file', DEFAULT_DESIGN,
                 '--system', rospy.get_param(node + '/system_calibration'),
                 '--clamp-at-m', ','.join(repr(v) for v in CLAMP_XYZ),
                 '--clamp-rpy-deg', ','.join(repr(math.degrees(a)) for a in rpy),
                 '--currents-A', ','.join(repr(i) for i in currents.currents)]
        tool = tool_json(self.tool, flags, timeout=60)
        for k, axis in enumerate('xyz'):
            self.assertAlmostEqual(number['tip_%s_m' % axis], tool['tip_%s_m' % axis], delta=TOOL_TOLERANCE)
            self.assertAlmostEqual(number['uniform_tip_%s_m' % axis], tool['uniform_tip_m'][k], delta=TOOL_TOLERANCE)
        self.assertAlmostEqual(number['uniform_error_m'], tool['uniform_error_m'], delta=TOOL_TOLERANCE)

    def test_strict_tolerance_warns(self):
        number, status = self.check_reach(STRICT, 1e-6, True, 'three_coils_example', CLAMP_RPY)
        self.assertGreater(number['uniform_error_m'], 1e-6, 'a field that changes along the rod moves its tip')
        self.assertEqual(status.level, DiagnosticStatus.WARN)

    def test_lenient_tolerance_ok(self):
        number, status = self.check_reach(LENIENT, 0.1, True, 'three_coils_example')
        self.assertEqual(status.level, DiagnosticStatus.OK)
        # The same command at the same clamp as the strict node's: the same error, whatever the tolerance.
        strict, _ = self.check_reach(STRICT, 1e-6, True, 'three_coils_example')
        self.assertEqual(strict['uniform_error_m'], number['uniform_error_m'])

    def test_outside_the_workspace_warns(self):
        number, status = self.check_reach(OUTSIDE, 0.1, False, 'three_coils_example')
        self.assertLess(number['uniform_error_m'], 0.1, 'the warning is the workspace\'s alone')

    def test_eight_coils_default_tolerance(self):
        self.check_reach(EIGHT, DEFAULT_TOLERANCE, True, 'eight_coils_example', CLAMP_RPY)

    def test_eight_coils_contact(self):
        """~contact commands B2 with its currents (coils without limits: a force of the band is within them):
        checked likewise, the free rod in B2. A contact the node refuses commands nothing and is not checked: the test
        then says so and is skipped, with the node's reason."""
        self.check_reach(EIGHT, DEFAULT_TOLERANCE, True, 'eight_coils_example')
        diagnostics, commands = self.diagnostics.count(), self.commands[EIGHT].count()
        c = rospy.ServiceProxy(EIGHT + '/contact', Contact)(force=0.1, from_last_reach=True)
        if not c.success:
            self.assertIsNone(self.commands[EIGHT].wait_beyond(commands, QUIET_TIME))
            self.assertIsNone(self.diagnostics.wait_for(
                diagnostics, lambda a: any(s.name == status_name(EIGHT) for s in a.status), 0.0))
            self.skipTest('~contact refused: ' + c.message)
        command, status = self.wait_checked(EIGHT, diagnostics, commands)
        self.check(EIGHT + ' (~contact)', status, command, DEFAULT_TOLERANCE, True, 'eight_coils_example')

    def test_eight_coils_stream(self):
        """~plan with execute streams the path on ~field_command with currents: the checks keep up with the newest
        command (some ticks skipped), the last command of the stream is checked, and each status is of a command of
        the stream. A plan the node refuses streams nothing: skipped, with the node's reason."""
        # Wait for any earlier command's check to be published first.
        time.sleep(QUIET_TIME)
        diagnostics, commands = self.diagnostics.count(), self.commands[EIGHT].count()
        request = PlanRequest()
        request.target.point.x, request.target.point.y, request.target.point.z = self.target
        request.execute = True
        p = rospy.ServiceProxy(EIGHT + '/plan', Plan)(request)
        if not p.success:
            self.skipTest('~plan refused: ' + p.message)
        # The stream ends when no command has come for a while (its duration is the plan's).
        deadline = time.time() + p.duration + STARTUP_TIMEOUT
        seen = commands
        while time.time() < deadline:
            time.sleep(QUIET_TIME)
            now = self.commands[EIGHT].count()
            if now == seen and now > commands:
                break
            seen = now
        with self.commands[EIGHT].lock:
            stream = self.commands[EIGHT].messages[commands:]
        self.assertGreater(len(stream), 2, 'the plan was streamed')
        last = stream[-1]
        name = status_name(EIGHT)
        array = self.diagnostics.wait_for(
            diagnostics, lambda a: a.header.stamp == last.header.stamp and any(s.name == name for s in a.status),
            MESSAGE_TIMEOUT)
        self.assertIsNotNone(array, 'the last command of the stream is checked')
        status = [s for s in array.status if s.name == name][0]
        self.check(EIGHT + ' (~execute, last)', status, last, DEFAULT_TOLERANCE, True, 'eight_coils_example')
        stamps = set(m.header.stamp for m in stream)
        with self.diagnostics.lock:
            checked = [a for a in self.diagnostics.messages[diagnostics:] if any(s.name == name for s in a.status)]
        self.assertLessEqual(len(checked), len(stream))
        self.assertEqual(len(set(a.header.stamp for a in checked)), len(checked), 'each command checked once at most')
        for a in checked:
            self.assertIn(a.header.stamp, stamps, 'a status of a command of the stream')

    def test_ideal_publishes_no_diagnostics(self):
        master = rosgraph.Master('/uniform_node_test')
        publishers = dict((t, nodes) for t, nodes in master.getSystemState()[0])
        self.assertNotIn(IDEAL, publishers.get('/diagnostics', []))
        for node in SYSTEM_NODES:
            self.assertIn(node, publishers.get('/diagnostics', []))
        before = self.diagnostics.count()
        r = self.reach(IDEAL)
        self.assertTrue(r.success, r.message)
        self.assertIsNone(self.diagnostics.wait_for(before, lambda a: any(s.name == status_name(IDEAL)
                                                                          for s in a.status), QUIET_TIME))


if __name__ == '__main__':
    rostest.rosrun(PKG, 'uniform_node', UniformNode)
