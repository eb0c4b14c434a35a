#!/usr/bin/python3
"""The node with a navigation system of coils (the 8-coil example of config/systems/): every field it commands on
~field_command comes with its coil currents on ~coil_currents, under the same header, and those currents make that
field at the clamp, placed in the system's frame by tf (checked with `mscr field`, the core's forward model, and the
rotation written out here). Without the clamp's transform the answer says so and nothing is commanded; a field beyond
the coils is refused with CURRENT_LIMIT and the largest feasible field; the node keeps serving after bad requests. The
replies of ~reach, ~contact and ~plan carry the currents of their fields (the plan's waypoints too), which make those
fields at the clamp. With the workspace map on, the node's map is the planar map cut at the coils' limit at the clamp
(its reachable area is `mscr workspace --system ... --clamp-at-m`'s, and at most the ideal map's), with no solid in
space; a map whose clamp's transform never comes fails with TRANSFORM_FAILED, and ~reach then works without it. The
ideal system (no calibration) publishes no currents and replies with none. A bad calibration or limits file stops the node at startup with
the file's error.
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import time
import unittest

import rosgraph
import rosparam
import rospy
import rostest
import tf2_ros
from mscr_planner.msg import CoilCurrents, FieldCommand
from mscr_planner.srv import Contact, ContactRequest, Plan, PlanRequest, Predict, Reach, ReachRequest, Workspace

from collected import Collected
from rig import executable, quaternion, rotation, transform

PKG = 'mscr_planner'
SYSTEM_NODE = '/mscr_planner_system'
IDEAL_NODE = '/mscr_planner_ideal'
MAP_NODE = '/mscr_planner_system_map'  # the workspace map on, its clamp placed at once
LATE_NODE = '/mscr_planner_system_late'  # the workspace map on, its clamp placed only after the map has failed
MAP_TIMEOUT = 240.0  # [s] for a map on a busy machine
# geometry_msgs/Polygon holds float32: a vertex of at most a few cm is rounded by less than this.
FLOAT32_ROUNDING = 1e-8  # [m]
HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT = os.path.join(os.path.dirname(os.path.dirname(HERE)), 'config', 'default.yaml')
STARTUP_TIMEOUT = 60.0  # [s]
MESSAGE_TIMEOUT = 5.0  # [s] for a message that must come
QUIET_TIME = 1.0  # [s] for a message that must not come
# Where the clamp sits in the system's frame: a translation inside the workspace and a rotation of no symmetry.
CLAMP_XYZ = (0.004, -0.006, 0.005)
CLAMP_RPY = (0.3, -0.2, 0.7)
# Far from every coil, where the coils make only a fraction of a millitesla.
FAR_XYZ = (0.0, 0.0, 2.0)
# The forward model agrees with the field asked for to 1e-12 T (the core's backward model), 1e-9 mT.
FIELD_TOLERANCE_MT = 1e-9


def request_plan_to(target):
    request = PlanRequest()
    request.target.point.x, request.target.point.y, request.target.point.z = target
    return request


class SystemNode(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node('system_node_test', anonymous=True)
        # The map node's clamp first: its map waits a bounded time for it. Every static transform sent is kept here
        # and all are sent together, since the latched /tf_static message holds only the last one sent.
        cls.static = {}
        cls.broadcaster = tf2_ros.StaticTransformBroadcaster()
        cls.send_static(rospy.get_param(MAP_NODE + '/system_frame', 'mns'), rospy.get_param(MAP_NODE + '/frame_id'),
                        CLAMP_XYZ, (0.0, 0.0, 0.0, 1.0))
        cls.tool = executable('mscr')
        cls.node = executable('mscr_planner_node')
        cls.calibration = rospy.get_param(SYSTEM_NODE + '/system_calibration')
        cls.limits = rospy.get_param(SYSTEM_NODE + '/system_limits')
        cls.frame_id = rospy.get_param(SYSTEM_NODE + '/frame_id', 'mscr_base')
        cls.system_frame = rospy.get_param(SYSTEM_NODE + '/system_frame', 'mns')
        for node in (SYSTEM_NODE, IDEAL_NODE):
            for service in ('reach', 'contact', 'predict'):
                rospy.wait_for_service(node + '/' + service, timeout=STARTUP_TIMEOUT)
        cls.reach = rospy.ServiceProxy(SYSTEM_NODE + '/reach', Reach)
        cls.contact = rospy.ServiceProxy(SYSTEM_NODE + '/contact', Contact)
        cls.predict = rospy.ServiceProxy(SYSTEM_NODE + '/predict', Predict)
        cls.plan = rospy.ServiceProxy(SYSTEM_NODE + '/plan', Plan)
        cls.commands = Collected(SYSTEM_NODE + '/field_command', FieldCommand)
        cls.currents = Collected(SYSTEM_NODE + '/coil_currents', CoilCurrents)
        # A target the rod reaches: the tip of the step-1 equilibrium at 20 mT, 150 degrees.
        tip = cls.predict(field_strength=0.020, field_angle=math.radians(150.0)).tip
        cls.target = (tip.x, tip.y, tip.z)

    @classmethod
    def send_static(cls, parent, child, xyz, q):
        cls.static[child] = transform(parent, child, xyz, q)
        cls.broadcaster.sendTransform(list(cls.static.values()))

    def place_clamp(self, xyz, rpy):
        self.send_static(self.system_frame, self.frame_id, xyz, quaternion(*rpy))

    def reach_target(self, x=None):
        request = ReachRequest()
        request.target.point.x, request.target.point.y, request.target.point.z = self.target
        if x is not None:
            request.target.point.x = x
        return self.reach(request)

    def field_of(self, names, currents, at):
        """`mscr field` of the currents at the point [m]: the field [mT] in the system's frame."""
        self.assertEqual(len(names), len(currents))
        run = subprocess.run([self.tool, 'field', '--system', self.calibration, '--currents-A',
                              ','.join(repr(c) for c in currents), '--at-m', ','.join(repr(v) for v in at),
                              '--json'], stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=60)
        self.assertEqual(run.returncode, 0, run.stderr)
        answer = json.loads(run.stdout)
        self.assertEqual(answer['coil_names'], list(names))
        return answer['field_vector_mT']

    def check_commanded(self, before_commands, before_currents, what):
        """The next FieldCommand and CoilCurrents: same header, and the currents make the command's field, turned
        into the system's frame, at the clamp."""
        command = self.commands.wait_beyond(before_commands, MESSAGE_TIMEOUT)
        currents = self.currents.wait_beyond(before_currents, MESSAGE_TIMEOUT)
        self.assertIsNotNone(command, what + ': no FieldCommand')
        self.assertIsNotNone(currents, what + ': no CoilCurrents beside the FieldCommand')
        self.assertEqual(currents.header.stamp, command.header.stamp, what)
        self.assertEqual(currents.header.frame_id, command.header.frame_id, what)
        self.assertEqual(len(currents.coil_names), 8, what)
        self.assertEqual(len(currents.currents), 8, what)
        r = rotation(*CLAMP_RPY)
        b = (command.field.x, command.field.y, command.field.z)
        wanted = [1000.0 * sum(r[i][k] * b[k] for k in range(3)) for i in range(3)]
        made = self.field_of(currents.coil_names, currents.currents, CLAMP_XYZ)
        for m, w in zip(made, wanted):
            self.assertAlmostEqual(m, w, delta=FIELD_TOLERANCE_MT, msg='%s: %r made, %r wanted' % (what, made, wanted))
        self.assertGreater(math.sqrt(sum(w * w for w in wanted)), 1.0, what + ': a field of some mT')
        return currents

    def test_1_no_transform_no_command(self):
        """Before the clamp is placed in the system's frame: the answer says so, and nothing is commanded."""
        commands, currents = self.commands.count(), self.currents.count()
        r = self.reach_target()
        self.assertFalse(r.success)
        self.assertEqual(r.status, r.TRANSFORM_FAILED, r.message)
        self.assertIn("'%s' to '%s'" % (self.frame_id, self.system_frame), r.message)
        c = self.contact(force=0.1, from_last_reach=False, field_strength=0.02, field_angle=math.radians(150.0))
        self.assertEqual(c.status, c.TRANSFORM_FAILED, c.message)
        self.assertIsNone(self.commands.wait_beyond(commands, QUIET_TIME), 'a field was commanded without currents')
        self.assertEqual(self.currents.count(), currents)

    def test_2_currents_beside_every_command(self):
        self.place_clamp(CLAMP_XYZ, CLAMP_RPY)
        commands, currents = self.commands.count(), self.currents.count()
        r = self.reach_target()
        self.assertTrue(r.success, r.message)
        self.check_commanded(commands, currents, '~reach')
        commands, currents = self.commands.count(), self.currents.count()
        c = self.contact(force=0.1, from_last_reach=True)
        self.assertTrue(c.success, c.message)
        self.check_commanded(commands, currents, '~contact from the last reach')

    def test_3_beyond_the_coils_and_bad_requests(self):
        """Far from the coils the field is beyond them: CURRENT_LIMIT with the largest feasible field, nothing
        commanded; bad requests are refused; then the node serves as before."""
        self.place_clamp(FAR_XYZ, CLAMP_RPY)
        # The static transform replaces the former one once the node's listener has it.
        deadline = time.time() + MESSAGE_TIMEOUT
        commands, currents = self.commands.count(), self.currents.count()
        while True:
            r = self.reach_target()
            if r.status != r.OK or time.time() > deadline:
                break
            time.sleep(0.1)
        self.assertFalse(r.success)
        self.assertEqual(r.status, r.CURRENT_LIMIT, r.message)
        self.assertIn('largest feasible field', r.message)
        self.assertGreater(r.field_strength, 0.0, 'the planned field is in the answer')
        c = self.contact(force=0.1, from_last_reach=False, field_strength=0.02, field_angle=math.radians(150.0))
        self.assertEqual(c.status, c.CURRENT_LIMIT, c.message)
        self.place_clamp(CLAMP_XYZ, CLAMP_RPY)
        time.sleep(0.5)
        for bad in (float('nan'), float('inf')):
            r = self.reach_target(x=bad)
            self.assertEqual(r.status, r.INVALID_REQUEST, r.message)
        c = self.contact(force=float('nan'), from_last_reach=True)
        self.assertEqual(c.status, c.INVALID_REQUEST, c.message)
        c = self.contact(force=50.0, from_last_reach=True)
        self.assertEqual(c.status, c.FORCE_OUT_OF_BAND, c.message)
        # Only the far reach before the transform came back may have been commanded.
        while self.commands.wait_beyond(commands, QUIET_TIME) is not None:
            commands += 1
        currents = self.currents.count()
        r = self.reach_target()
        self.assertTrue(r.success, r.message)
        self.check_commanded(commands, currents, '~reach after the bad requests')

    def test_4_ideal_publishes_no_currents(self):
        ideal_commands = Collected(IDEAL_NODE + '/field_command', FieldCommand)
        ideal_currents = Collected(IDEAL_NODE + '/coil_currents', CoilCurrents)
        time.sleep(0.5)
        before = ideal_commands.count()
        request = ReachRequest()
        request.target.point.x, request.target.point.y, request.target.point.z = self.target
        r = rospy.ServiceProxy(IDEAL_NODE + '/reach', Reach)(request)
        self.assertTrue(r.success, r.message)
        self.assertIsNotNone(ideal_commands.wait_beyond(before, MESSAGE_TIMEOUT), 'the ideal node commands its field')
        self.assertIsNone(ideal_currents.wait_beyond(0, QUIET_TIME), 'the ideal system published currents')
        published = [t for t, _ in rosgraph.Master('/system_node_test').getPublishedTopics('')]
        self.assertNotIn(IDEAL_NODE + '/coil_currents', published)
        self.assertIn(SYSTEM_NODE + '/coil_currents', published)

    def check_makes(self, names, currents, field, what):
        """The currents make the field (in the clamp's frame, [T]) at the clamp, turned into the system's frame."""
        self.assertEqual(len(names), 8, what)
        r = rotation(*CLAMP_RPY)
        b = (field.x, field.y, field.z)
        wanted = [1000.0 * sum(r[i][k] * b[k] for k in range(3)) for i in range(3)]
        made = self.field_of(names, currents, CLAMP_XYZ)
        for m, w in zip(made, wanted):
            self.assertAlmostEqual(m, w, delta=FIELD_TOLERANCE_MT, msg='%s: %r made, %r wanted' % (what, made, wanted))

    def test_6_replies_carry_currents(self):
        self.place_clamp(CLAMP_XYZ, CLAMP_RPY)
        time.sleep(0.5)
        currents = self.currents.count()
        r = self.reach_target()
        self.assertTrue(r.success, r.message)
        published = self.currents.wait_beyond(currents, MESSAGE_TIMEOUT)
        self.assertIsNotNone(published)
        self.assertEqual(list(r.coil_names), list(published.coil_names))
        self.assertEqual(list(r.currents), list(published.currents), 'the reply carries the published currents')
        self.check_makes(r.coil_names, r.currents, r.field, '~reach')
        c = self.contact(force=0.1, from_last_reach=True)
        self.assertTrue(c.success, c.message)
        self.check_makes(c.coil_names, c.currents, c.field, '~contact')
        p = self.plan(request_plan_to(self.target))
        self.assertTrue(p.success, p.message)
        self.check_makes(p.coil_names, p.goal_currents, p.goal_field, '~plan goal')
        waypoints = p.trajectory.waypoints
        self.assertGreater(len(waypoints), 2)
        for k in (0, len(waypoints) // 2, len(waypoints) - 1):
            self.check_makes(p.coil_names, waypoints[k].currents, waypoints[k].field, '~plan waypoint %d' % k)
        request = ReachRequest()
        request.target.point.x, request.target.point.y, request.target.point.z = self.target
        ideal = rospy.ServiceProxy(IDEAL_NODE + '/reach', Reach)(request)
        self.assertTrue(ideal.success, ideal.message)
        self.assertEqual((list(ideal.coil_names), list(ideal.currents)), ([], []), 'the ideal system has no currents')
        # Far from the coils the plan's goal lies beyond them: CURRENT_LIMIT, nothing planned.
        self.place_clamp(FAR_XYZ, CLAMP_RPY)
        deadline = time.time() + MESSAGE_TIMEOUT
        while True:
            p = self.plan(request_plan_to(self.target))
            if p.status != p.OK or time.time() > deadline:
                break
            time.sleep(0.1)
        self.assertEqual(p.status, p.CURRENT_LIMIT, p.message)
        self.assertIn('beyond the coils', p.message)
        self.place_clamp(CLAMP_XYZ, CLAMP_RPY)
        time.sleep(0.5)

    def first_map_answer(self, node):
        """The node's ~workspace once the map is no longer being computed."""
        rospy.wait_for_service(node + '/workspace', timeout=STARTUP_TIMEOUT)
        workspace = rospy.ServiceProxy(node + '/workspace', Workspace)
        deadline = time.time() + MAP_TIMEOUT
        while True:
            w = workspace()
            if w.status != w.NOT_READY or time.time() > deadline:
                return w
            time.sleep(0.2)

    def tool_map(self, *flags):
        run = subprocess.run([self.tool, 'workspace', '--design-file', DEFAULT, '--threads', '1', '--json'] +
                             list(flags), stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=MAP_TIMEOUT)
        self.assertEqual(run.returncode, 0, run.stderr)
        return json.loads(run.stdout)

    def test_7_workspace_map_cut_at_the_coils(self):
        """The map of a node with coils is the tool's map of the same clamp (identity rotation: the tool takes the
        clamp's axes as the system's), cut where the coils cannot make the field, so at most the ideal map; no solid
        in space."""
        w = self.first_map_answer(MAP_NODE)
        self.assertEqual(w.status, w.OK, w.message)
        self.assertTrue(w.success)
        tool = self.tool_map('--system', self.calibration, '--limits', self.limits, '--clamp-at-m',
                             ','.join(repr(v) for v in CLAMP_XYZ))
        ideal = self.tool_map()
        # The coils' limit cuts the grid somewhere (some 65 mT at most there, below the design's 80 mT), so the check
        # below compares two cut maps.
        self.assertGreater(tool['samples_beyond_limits'], 0)
        self.assertIn('(%d samples beyond it)' % tool['samples_beyond_limits'], w.message)
        area = 1e6 * w.reachable_area  # [mm^2]
        self.assertAlmostEqual(area, tool['reachable_area_mm2'], delta=1e-9 * tool['reachable_area_mm2'])
        self.assertAlmostEqual(1e6 * w.force_capable_area, tool['force_capable_area_mm2'],
                               delta=1e-9 * tool['force_capable_area_mm2'])
        boundary = tool['reachable_boundary']
        if len(boundary) > 1 and boundary[0] == boundary[-1]:
            boundary = boundary[:-1]  # the message does not repeat the first vertex at the end
        self.assertEqual(len(w.reachable_boundary.polygon.points), len(boundary))
        for got, want in zip(w.reachable_boundary.polygon.points, boundary):
            self.assertAlmostEqual(got.x, want[0], delta=FLOAT32_ROUNDING)
            self.assertAlmostEqual(got.y, want[1], delta=FLOAT32_ROUNDING)
        self.assertLessEqual(area, ideal['reachable_area_mm2'])
        self.assertLess(tool['reachable_area_mm2'], ideal['reachable_area_mm2'], 'the cut removes some area')
        self.assertIn('no solid in space', w.message)
        self.assertEqual((list(w.reachable_sections), list(w.force_capable_sections)), ([], []))
        for value in (w.reachable_section_area, w.force_capable_section_area, w.reachable_volume,
                      w.force_capable_volume):
            self.assertTrue(math.isnan(value), w)

    def test_8_workspace_map_without_the_clamp(self):
        """No transform of the clamp within the wait: the map fails with TRANSFORM_FAILED and says why; once the
        clamp is placed, ~reach serves with its built-in first guesses."""
        frame = rospy.get_param(LATE_NODE + '/frame_id')
        w = self.first_map_answer(LATE_NODE)
        self.assertFalse(w.success)
        self.assertEqual(w.status, w.TRANSFORM_FAILED, w.message)
        self.assertIn("'%s' to '%s'" % (frame, self.system_frame), w.message)
        self.send_static(self.system_frame, frame, CLAMP_XYZ, (0.0, 0.0, 0.0, 1.0))
        reach = rospy.ServiceProxy(LATE_NODE + '/reach', Reach)
        request = ReachRequest()
        request.target.point.x, request.target.point.y, request.target.point.z = self.target
        deadline = time.time() + MESSAGE_TIMEOUT
        while True:
            r = reach(request)
            if r.status != r.TRANSFORM_FAILED or time.time() > deadline:
                break
            time.sleep(0.1)
        self.assertTrue(r.success, r.message)
        self.assertIn('the workspace map failed', r.message)
        self.assertEqual(len(r.currents), 8)
        w = rospy.ServiceProxy(LATE_NODE + '/workspace', Workspace)()
        self.assertEqual(w.status, w.TRANSFORM_FAILED, 'the failed map stays failed')

    def start_node(self, name, params):
        for loaded, ns in rosparam.load_file(DEFAULT, default_namespace='/' + name):
            rosparam.upload_params(ns, loaded)
        rospy.set_param('/%s/workspace_map' % name, False)
        for key, value in params.items():
            rospy.set_param('/%s/%s' % (name, key), value)
        env = dict(os.environ, ROS_MASTER_URI=rosgraph.get_master_uri())
        return subprocess.Popen([self.node, '__name:=' + name], stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, env=env)

    def test_5_bad_files_stop_the_node(self):
        failures = []
        with tempfile.TemporaryDirectory() as tmp:
            both = os.path.join(tmp, 'both_coefficients.yaml')
            with open(self.calibration) as f:
                text = f.read()
            # Every source given both coefficients: the reader refuses the first.
            with open(both, 'w') as f:
                f.write(text.replace('A_Coeff: ~', 'A_Coeff:\n      - 1.0e-6'))
            short_limits = os.path.join(tmp, 'three_limits.yaml')
            with open(short_limits, 'w') as f:
                f.write('max_currents:\n  - 35\n  - 35\n  - 35\n')
            missing = os.path.join(tmp, 'missing.yaml')
            cases = [
                ({'system_calibration': missing}, ['system_calibration', 'missing.yaml']),
                ({'system_calibration': both}, ['system_calibration', 'both_coefficients.yaml']),
                ({'system_calibration': self.calibration, 'system_limits': short_limits},
                 ['system_limits', 'three_limits.yaml']),
                ({'system_calibration': self.calibration, 'system_limits': missing}, ['system_limits', 'missing.yaml']),
                ({'system_limits': self.limits}, ['system_limits', 'system_calibration']),
                ({'system_calibration': self.calibration, 'system_frame': '/mns'}, ['system_frame']),
                ({'system_calibration': 3}, ['system_calibration', 'string']),
            ]
            for i, (params, words) in enumerate(cases):
                proc = self.start_node('bad_system_%d' % i, params)
                try:
                    _, err = proc.communicate(timeout=STARTUP_TIMEOUT)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.communicate()
                    failures.append('%r: the node kept running' % params)
                    continue
                lines = [line for line in err.splitlines() if line.strip()]
                if proc.returncode == 0:
                    failures.append('%r: exit status 0' % params)
                elif len(lines) != 1:
                    failures.append('%r: expected one line on stderr, got %r' % (params, lines))
                elif not all(w in lines[0] for w in words + ['mscr_planner']):
                    failures.append('%r: %r does not name %r' % (params, lines[0], words))
        self.assertEqual(failures, [], '\n'.join(failures))


if __name__ == '__main__':
    rostest.rosrun(PKG, 'system_node', SystemNode, sys.argv)
