#!/usr/bin/python3
"""~reach and ~contact with a navigation system of coils (the 3-coil example of config/systems/): the answers are the
3-D rod's in the field the coils make along it. A target made by the 3-D tip of known currents (`mscr shape --system`,
the tool, another front end on the same core) is reached with those currents and its reply says model "rod3", with
the uniform model's tip for the answer's field at the clamp beside the tip; those tips, and how far the uniform
model's own answer misses, are what the tool answers for the same currents. The FieldCommand and CoilCurrents the node
publishes carry the answer's field and currents. With ~uniform_model true the node answers with the uniform model,
as `mscr reach --system ... --uniform` does. ~contact raises the reach's currents together until the pinned 3-D tip
presses with the force (as `mscr force --system` does), and refuses a force beyond the coils' limits with
CURRENT_LIMIT. A clamp outside the calibration's workspace gives a warning in the reply; bad requests are refused and
the node keeps serving. The ideal system answers as before: model "uniform", uniform_tip the tip, no error.
"""
import math
import os
import sys
import time
import unittest

import rospy
import rostest
from mscr_planner.msg import CoilCurrents, FieldCommand
from mscr_planner.srv import Contact, Reach, ReachRequest

from collected import Collected
from rig import executable, joined, place_clamps, rotation, tool_json

PKG = 'mscr_planner'
ROD3 = '/mscr_planner_rod3'  # the 3-coil example with its limits
UNIFORM = '/mscr_planner_rod3_uniform'  # the same, ~uniform_model true
STRONG = '/mscr_planner_rod3_strong'  # the 3-coil example with limits of 100 A per coil
OUTSIDE = '/mscr_planner_rod3_outside'  # the same, its clamp outside the workspace
EIGHT = '/mscr_planner_rod3_eight'  # the 8-coil example with its limits
NEAR = '/mscr_planner_rod3_near'  # the 3-coil example without limits, its clamp near a coil's source
IDEAL = '/mscr_planner_rod3_ideal'
NODES = (ROD3, UNIFORM, STRONG, OUTSIDE, EIGHT, NEAR, IDEAL)
HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(os.path.dirname(os.path.dirname(HERE)), 'config')
DESIGN = os.path.join(CONFIG, 'default.yaml')
CALIBRATION = os.path.join(CONFIG, 'systems', 'three_coils.yaml')
LIMITS = os.path.join(CONFIG, 'systems', 'three_coils_limits.yaml')
STRONG_LIMITS = os.path.join(HERE, 'config', 'three_coils_limits_100A.yaml')
EIGHT_CALIBRATION = os.path.join(CONFIG, 'systems', 'eight_coils.yaml')
EIGHT_LIMITS = os.path.join(CONFIG, 'systems', 'eight_coils_limits.yaml')
STARTUP_TIMEOUT = 60.0  # [s]
MESSAGE_TIMEOUT = 10.0  # [s]
# Where the clamps sit in the system's frame: inside the workspace ([-5, 5] cm on each axis) with a rotation of no
# symmetry, and outside it along x.
CLAMP_XYZ = (0.004, -0.006, 0.005)
CLAMP_RPY = (0.3, -0.2, 0.7)
OUTSIDE_XYZ = (0.08, 0.0, 0.0)
# 15 mm before the source of coil_2 along its x (unturned): the straight rod's middle passes 0.15 mm from the dipole.
NEAR_XYZ = (0.233395106624 - 0.015, 0.0, -0.0895919873863)
# The known answer: the currents of 15 mT at 120 degrees, azimuth -20 degrees at the clamp (clamp frame). A field of
# the smallest-field branch where the tip moves well with the field: there a tip within the reach's tolerance pins the
# currents to far better than CURRENT_TOLERANCE.
KNOWN_FIELD = (0.015, math.radians(120.0), math.radians(-20.0))
# The 8-coil example's: 8 mT at 100 degrees, azimuth 0.
EIGHT_FIELD = (0.008, math.radians(100.0), 0.0)
CURRENT_TOLERANCE = 1e-3  # [A]
REACH_TOLERANCE = 1e-6  # [m] the core's reach tolerance, the node's
# The node's tips against the tool's for the same currents and clamp: the same solver on inputs equal to rounding (the
# clamp's rotation from tf's quaternion here, from roll, pitch and yaw there).
TOOL_TOLERANCE = 1e-9  # [m]
# The uniform model's own answer's miss: its currents ramped again in the coils' field, here from zero (the tool) and
# in the core warm from the answer, two continuations that meet their tolerances.
MISS_TOLERANCE = 1e-7  # [m]
# Currents through the backward model and back, and the same answer printed by two front ends.
SAME_CURRENTS = 1e-9  # [A]
FORCE = 0.1  # [N] the design's force_min: 35 A fall short of it at the clamp, 100 A do not


def distance(p, q):
    return math.sqrt(sum((a - b) ** 2 for a, b in zip(p, q)))


def same_to_rounding(a, b):
    """a and b within a few roundings of b (the core and Python sum the squares in their own order)."""
    return abs(a - b) <= 4 * sys.float_info.epsilon * abs(b)


def xyz(point):
    return (point.x, point.y, point.z)


class Reach3Node(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node('reach3_node_test', anonymous=True)
        cls.tool_path = executable('mscr')
        cls.commands = {n: Collected(n + '/field_command', FieldCommand) for n in NODES}
        cls.currents = {n: Collected(n + '/coil_currents', CoilCurrents) for n in NODES}
        turned = [(n, CLAMP_XYZ, CLAMP_RPY) for n in (ROD3, UNIFORM, STRONG, EIGHT)]
        cls.broadcaster = place_clamps(turned + [(OUTSIDE, OUTSIDE_XYZ, CLAMP_RPY), (NEAR, NEAR_XYZ, (0.0, 0.0, 0.0))])
        for node in NODES:
            for service in ('reach', 'contact'):
                rospy.wait_for_service(node + '/' + service, timeout=STARTUP_TIMEOUT)
        deadline = time.time() + STARTUP_TIMEOUT
        # The ideal system advertises no ~coil_currents: its subscriber has no publisher to wait for.
        waited = list(cls.commands.values()) + [c for n, c in cls.currents.items() if n != IDEAL]
        for c in waited:
            while c.sub.get_num_connections() < 1 and time.time() < deadline:
                time.sleep(0.05)
        cls.known_currents, cls.known = cls.made_by(KNOWN_FIELD, CALIBRATION)
        cls.target = tuple(cls.known['tip_%s_m' % a] for a in 'xyz')

    @classmethod
    def in_system(cls, clamp_field):
        """A vector of the clamp's frame turned into the system's."""
        r = rotation(*CLAMP_RPY)
        return [sum(r[i][k] * clamp_field[k] for k in range(3)) for i in range(3)]

    @classmethod
    def made_by(cls, field, calibration):
        """The backward model's currents for the field (strength, angle, azimuth) at the clamp, and the tool's 3-D rod
        in their field."""
        b, psi, alpha = field
        clamp_field = (b * math.cos(psi), b * math.sin(psi) * math.cos(alpha), b * math.sin(psi) * math.sin(alpha))
        made = cls.tool('currents', '--system', calibration, '--at-m', joined(CLAMP_XYZ), '--field-mT',
                        joined(1e3 * v for v in cls.in_system(clamp_field)))
        return made['currents_A'], cls.shape(made['currents_A'], calibration=calibration)

    @classmethod
    def tool(cls, *flags):
        return tool_json(cls.tool_path, flags)

    @classmethod
    def clamp_flags(cls, at=CLAMP_XYZ):
        return ['--clamp-at-m', joined(at), '--clamp-rpy-deg', joined(math.degrees(a) for a in CLAMP_RPY)]

    @classmethod
    def shape(cls, currents, at=CLAMP_XYZ, calibration=CALIBRATION):
        """The tool's 3-D rod in the field of currents at the clamp, beside the uniform model of the field there."""
        return cls.tool('shape', '--design-file', DESIGN, '--system', calibration, '--currents-A', joined(currents),
                        *cls.clamp_flags(at))

    def reach(self, node, target=None):
        request = ReachRequest()
        request.target.point.x, request.target.point.y, request.target.point.z = target or self.target
        deadline = time.time() + MESSAGE_TIMEOUT
        while True:  # the clamp's static transform may still be on its way to the node's listener
            r = rospy.ServiceProxy(node + '/reach', Reach)(request)
            if r.status != r.TRANSFORM_FAILED or time.time() > deadline:
                return r
            time.sleep(0.1)

    def contact(self, node, **kwargs):
        return rospy.ServiceProxy(node + '/contact', Contact)(**kwargs)

    def check_published(self, node, commands, currents, reply, what):
        """The FieldCommand of the answer carries its field, and the CoilCurrents beside it (the same stamp) its
        currents. An earlier command's messages may still be on their way: the answer's are looked for."""
        def same_field(m):
            return all(abs(a - b) <= 1e-12 for a, b in zip(xyz(m.field), xyz(reply.field)))
        command = self.commands[node].wait_for(commands, same_field, MESSAGE_TIMEOUT)
        self.assertIsNotNone(command, what + ': no FieldCommand of the answer\'s field')
        published = self.currents[node].wait_for(currents, lambda m: m.header.stamp == command.header.stamp,
                                                 MESSAGE_TIMEOUT)
        self.assertIsNotNone(published, what + ': no CoilCurrents beside the FieldCommand')
        self.assertEqual(list(published.currents), list(reply.currents), what)
        self.assertEqual(list(published.coil_names), list(reply.coil_names), what)

    def test_1_reach_known_currents(self):
        commands, currents = self.commands[ROD3].count(), self.currents[ROD3].count()
        r = self.reach(ROD3)
        self.assertTrue(r.success, r.message)
        self.assertEqual(r.status, r.OK)
        self.assertEqual(r.model, 'rod3')
        self.assertNotIn('warning', r.message)
        self.assertEqual(len(r.currents), 3)
        for got, want in zip(r.currents, self.known_currents):
            self.assertAlmostEqual(got, want, delta=CURRENT_TOLERANCE, msg='%r against %r' % (r.currents,
                                                                                              self.known_currents))
        self.assertLessEqual(distance(xyz(r.tip), self.target), REACH_TOLERANCE)
        self.assertAlmostEqual(r.distance, distance(xyz(r.tip), self.target), delta=1e-12)
        self.assertTrue(same_to_rounding(r.uniform_error, distance(xyz(r.uniform_tip), xyz(r.tip))))
        # The answer's currents in the tool: the same 3-D tip, uniform tip and error.
        tool = self.shape(r.currents)
        for k, a in enumerate('xyz'):
            self.assertAlmostEqual(xyz(r.tip)[k], tool['tip_%s_m' % a], delta=TOOL_TOLERANCE)
            self.assertAlmostEqual(xyz(r.uniform_tip)[k], tool['uniform_tip_m'][k], delta=TOOL_TOLERANCE)
            self.assertAlmostEqual(1e3 * xyz(r.field)[k], tool['field_vector_mT'][k], delta=1e-9)
        self.assertAlmostEqual(r.uniform_error, tool['uniform_error_m'], delta=TOOL_TOLERANCE)
        # A field that changes along the rod moves its tip by millimetres here (docs/node.md).
        self.assertGreater(r.uniform_error, 1e-4)
        # The uniform model's own answer (the tool's --uniform reach) lands uniform_miss from the target.
        u = self.tool('reach', '--design-file', DESIGN, '--system', CALIBRATION, '--limits', LIMITS, '--uniform',
                      '--target-m', joined(self.target), *self.clamp_flags())
        self.assertTrue(u['reachable'], u)
        landed = self.shape(u['currents_A'])
        miss = distance([landed['tip_%s_m' % a] for a in 'xyz'], self.target)
        self.assertAlmostEqual(r.uniform_miss, miss, delta=MISS_TOLERANCE)
        self.assertGreater(r.uniform_miss, 1e-4)
        # The centreline of the 3-D state, from the clamp to the tip.
        poses = r.centerline.poses
        self.assertEqual(len(poses), 101)
        self.assertEqual(xyz(poses[0].pose.position), (0.0, 0.0, 0.0))
        self.assertAlmostEqual(distance(xyz(poses[-1].pose.position), xyz(r.tip)), 0.0, delta=1e-15)
        self.assertEqual(r.centerline.header.frame_id, rospy.get_param(ROD3 + '/frame_id'))
        self.assertTrue(math.isfinite(r.tip_angle))
        self.check_published(ROD3, commands, currents, r, '~reach')

    def test_2_uniform_model_answers_as_before(self):
        r = self.reach(UNIFORM)
        self.assertTrue(r.success, r.message)
        self.assertEqual(r.model, 'uniform')
        self.assertEqual(xyz(r.uniform_tip), xyz(r.tip))
        self.assertEqual((r.uniform_error, r.uniform_miss), (0.0, 0.0))
        u = self.tool('reach', '--design-file', DESIGN, '--system', CALIBRATION, '--limits', LIMITS, '--uniform',
                      '--target-m', joined(self.target), *self.clamp_flags())
        self.assertAlmostEqual(1e3 * r.field_strength, u['field_mT'], delta=1e-9)
        for k, a in enumerate('xyz'):
            self.assertAlmostEqual(xyz(r.tip)[k], u['tip_%s_m' % a], delta=TOOL_TOLERANCE)
            self.assertAlmostEqual(1e3 * xyz(r.field)[k], u['field_vector_mT'][k], delta=1e-9)
        for got, want in zip(r.currents, u['currents_A']):
            self.assertAlmostEqual(got, want, delta=SAME_CURRENTS)
        # Its currents in the coils' real field miss the target by what the 3-D node calls uniform_miss.
        rod3 = self.reach(ROD3)
        self.assertTrue(rod3.success, rod3.message)
        landed = self.shape(r.currents)
        self.assertAlmostEqual(distance([landed['tip_%s_m' % a] for a in 'xyz'], self.target), rod3.uniform_miss,
                               delta=MISS_TOLERANCE)
        c = self.contact(UNIFORM, force=FORCE, from_last_reach=True)
        self.assertEqual(c.model, 'uniform')
        self.assertEqual(xyz(c.uniform_tip), xyz(c.tip))
        self.assertEqual(c.uniform_error, 0.0)

    def test_3_contact_raises_the_currents(self):
        r = self.reach(STRONG)
        self.assertTrue(r.success, r.message)
        commands, currents = self.commands[STRONG].count(), self.currents[STRONG].count()
        c = self.contact(STRONG, force=FORCE, from_last_reach=True)
        self.assertTrue(c.success, c.message)
        self.assertEqual(c.model, 'rod3')
        self.assertAlmostEqual(c.force, FORCE, delta=1e-9 * FORCE)
        self.assertAlmostEqual(math.sqrt(sum(f * f for f in xyz(c.contact_force))), c.force, delta=1e-15)
        # B2 is the reach's currents risen together: one factor c > 1 for every coil.
        scale = c.currents[0] / r.currents[0]
        self.assertGreater(scale, 1.0)
        for got, step1 in zip(c.currents, r.currents):
            self.assertAlmostEqual(got, scale * step1, delta=1e-9 * abs(scale * step1) + 1e-12)
        self.assertAlmostEqual(c.step1_field_strength, r.field_strength, delta=1e-12)
        self.assertAlmostEqual(distance(xyz(c.tip), xyz(r.tip)), 0.0, delta=1e-9)
        self.assertTrue(same_to_rounding(c.uniform_error, distance(xyz(c.uniform_tip), xyz(c.tip))))
        # As the tool presses from the same step-1 currents.
        tool = self.tool('force', '--design-file', DESIGN, '--system', CALIBRATION, '--limits', STRONG_LIMITS,
                         '--currents-A', joined(r.currents), '--force-N', repr(FORCE), *self.clamp_flags())
        self.assertTrue(tool['attainable'], tool)
        self.assertAlmostEqual(scale, tool['press_scale'], delta=1e-9 * scale)
        for got, want in zip(c.currents, tool['currents_A']):
            self.assertAlmostEqual(got, want, delta=1e-9 * abs(want) + 1e-12)
        for k, a in enumerate('xyz'):
            self.assertAlmostEqual(xyz(c.contact_force)[k], tool['force_%s_N' % a], delta=1e-9 * FORCE)
            self.assertAlmostEqual(xyz(c.uniform_tip)[k], tool['uniform_tip_m'][k], delta=TOOL_TOLERANCE)
        self.check_published(STRONG, commands, currents, c, '~contact')
        # From a step-1 field given at the clamp: the same press from the currents of that field.
        b, psi, alpha = KNOWN_FIELD
        own = self.contact(STRONG, force=FORCE, from_last_reach=False, field_strength=b, field_angle=psi,
                           field_azimuth=alpha)
        self.assertTrue(own.success, own.message)
        self.assertEqual(own.model, 'rod3')
        self.assertAlmostEqual(own.force, FORCE, delta=1e-9 * FORCE)
        self.assertAlmostEqual(own.step1_field_strength, b, delta=1e-12)
        for k, a in enumerate('xyz'):
            self.assertAlmostEqual(xyz(own.tip)[k], self.known['tip_%s_m' % a], delta=TOOL_TOLERANCE)

    def test_4_refusals_keep_serving(self):
        # The 3-coil example's limits fall short of the force at this clamp: CURRENT_LIMIT, nothing commanded.
        before = self.commands[ROD3].count()
        r = self.reach(ROD3)
        self.assertTrue(r.success, r.message)
        # The answer's own command first (it may come after the reply), then nothing more from the refusals.
        self.assertIsNotNone(self.commands[ROD3].wait_beyond(before, 5.0), 'the reach commanded no field')
        commands = self.commands[ROD3].count()
        c = self.contact(ROD3, force=FORCE, from_last_reach=True)
        self.assertFalse(c.success)
        self.assertEqual(c.status, c.CURRENT_LIMIT, c.message)
        self.assertIn('beyond the coils', c.message)
        self.assertEqual(c.model, 'rod3')
        for bad in (float('nan'), float('inf')):
            self.assertEqual(self.reach(ROD3, (bad, 0.0, 0.0)).status, r.INVALID_REQUEST)
        self.assertEqual(self.contact(ROD3, force=float('nan'), from_last_reach=True).status, c.INVALID_REQUEST)
        self.assertEqual(self.contact(ROD3, force=50.0, from_last_reach=True).status, c.FORCE_OUT_OF_BAND)
        # A target beyond the rod's length: the nearest tip, nothing commanded.
        far = self.reach(ROD3, (0.0, 0.05, 0.0))
        self.assertFalse(far.success)
        self.assertIn(far.status, (far.UNREACHABLE, far.CURRENT_LIMIT), far.message)
        self.assertEqual(far.model, 'rod3')
        self.assertIsNone(self.commands[ROD3].wait_beyond(commands, 1.0), 'a refusal commanded a field')
        again = self.reach(ROD3)
        self.assertTrue(again.success, again.message)
        self.assertEqual(list(again.currents), list(r.currents), 'the same answer after the refusals')

    def test_5_outside_the_workspace_warns(self):
        r = self.reach(OUTSIDE)
        self.assertEqual(r.model, 'rod3')
        self.assertIn('outside the workspace', r.message)
        self.assertIn('warning', r.message)
        if r.success:
            tool = self.shape(r.currents, OUTSIDE_XYZ)
            for k, a in enumerate('xyz'):
                self.assertAlmostEqual(xyz(r.tip)[k], tool['tip_%s_m' % a], delta=TOOL_TOLERANCE)

    def test_7_eight_coils_least_norm(self):
        """More coils than field components: the answer's currents are the backward model's least-norm currents of
        its field at the clamp, and the target made by known currents is reached with them."""
        known_currents, known = self.made_by(EIGHT_FIELD, EIGHT_CALIBRATION)
        target = tuple(known['tip_%s_m' % a] for a in 'xyz')
        r = self.reach(EIGHT, target)
        self.assertTrue(r.success, r.message)
        self.assertEqual(r.model, 'rod3')
        self.assertEqual(len(r.currents), 8)
        self.assertLessEqual(distance(xyz(r.tip), target), REACH_TOLERANCE)
        for got, want in zip(r.currents, known_currents):
            self.assertAlmostEqual(got, want, delta=CURRENT_TOLERANCE, msg='%r against %r' % (r.currents,
                                                                                              known_currents))
        field_mT = [1e3 * v for v in self.in_system(xyz(r.field))]
        made = self.tool('currents', '--system', EIGHT_CALIBRATION, '--limits', EIGHT_LIMITS, '--at-m',
                         joined(CLAMP_XYZ), '--field-mT', joined(field_mT))
        for got, want in zip(r.currents, made['currents_A']):
            self.assertAlmostEqual(got, want, delta=SAME_CURRENTS)
        tool = self.shape(r.currents, calibration=EIGHT_CALIBRATION)
        for k, a in enumerate('xyz'):
            self.assertAlmostEqual(xyz(r.tip)[k], tool['tip_%s_m' % a], delta=TOOL_TOLERANCE)
            self.assertAlmostEqual(xyz(r.uniform_tip)[k], tool['uniform_tip_m'][k], delta=TOOL_TOLERANCE)
        self.assertTrue(same_to_rounding(r.uniform_error, distance(xyz(r.uniform_tip), xyz(r.tip))))

    def test_8_near_a_coil_keeps_serving(self):
        """A clamp whose rod passes a coil's source: no equilibrium, a refusal that says so, and the node serves on."""
        for _ in range(2):
            r = self.reach(NEAR, (0.02, 0.01, 0.0))
            self.assertFalse(r.success)
            self.assertEqual(r.model, 'rod3')
            self.assertNotEqual(r.status, r.TRANSFORM_FAILED, r.message)
            self.assertIn('3-D rod', r.message)
        c = self.contact(NEAR, force=FORCE, from_last_reach=True)
        self.assertEqual(c.status, c.NO_REACH_STATE, c.message)

    def test_6_ideal_answers_as_before(self):
        r = self.reach(IDEAL)
        self.assertTrue(r.success, r.message)
        self.assertEqual(r.model, 'uniform')
        self.assertEqual(xyz(r.uniform_tip), xyz(r.tip))
        self.assertEqual((r.uniform_error, r.uniform_miss), (0.0, 0.0))
        self.assertEqual(list(r.currents), [])
        tool = self.tool('reach', '--design-file', DESIGN, '--target-m', joined(self.target))
        self.assertAlmostEqual(1e3 * r.field_strength, tool['field_mT'], delta=1e-9)
        c = self.contact(IDEAL, force=FORCE, from_last_reach=True)
        self.assertTrue(c.success, c.message)
        self.assertEqual(c.model, 'uniform')
        self.assertEqual(xyz(c.uniform_tip), xyz(c.tip))
        self.assertEqual(c.uniform_error, 0.0)


if __name__ == '__main__':
    rostest.rosrun(PKG, 'reach3_node', Reach3Node, sys.argv)
