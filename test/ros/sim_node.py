#!/usr/bin/python3
"""The simulator through ROS (sim.test): planner.launch sim:=true starts mscr_sim wired to the planner, and a second
simulator, mscr_sim_noisy, takes the same commands with tip noise, latency and a faster tracker.

- The tip mscr_sim publishes on the planner's ~tip_measurement is the core's solve of the commanded field, solved here
  by `mscr shape` (the tool on the same design file) and by the planner's ~predict for a field out of the x-y plane;
  a ~reach puts the simulated tip on the target through the planner's own ~field_command.
- The direct turn of 50 mT from 150 to -150 deg commanded in steps snaps out of the plane where the field crosses the
  axis (~snap), and the simulated tip ends on the goal field's ramp state.
- mscr_sim_noisy publishes a changed state no sooner than its latency after the command, stamped when the state was
  seen, and its tip's noise has the standard deviation asked for.
- A bad parameter stops the simulator at startup with one line that names it, and a non-zero exit.
- mscr_sim_coils, on the 8-coil example's calibration, takes the field from coil currents: the currents `mscr currents`
  gives for a field at the clamp (placed in the system's frame `mns` by a transform of no symmetry) put its tip where
  that field, turned into the clamp's frame, puts it.
"""
import json
import math
import os
import subprocess
import sys
import threading
import time
import unittest

import rosgraph
import rosparam
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PointStamped
from mscr_planner.msg import CoilCurrents, FieldCommand, SimSnap
from mscr_planner.srv import Predict, Reach, ReachRequest
from nav_msgs.msg import Path

from rig import executable, field_vector, rotation

PKG = 'mscr_planner'
HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT = os.path.join(os.path.dirname(os.path.dirname(HERE)), 'config', 'default.yaml')
STARTUP_TIMEOUT = 60.0  # [s]
MESSAGE_TIMEOUT = 5.0  # [s] for a message that must come
FRAME = 'mscr_base'
# [m] The simulator's follower and a fresh solve of one equilibrium agree to Newton's tolerance; the tool prints the
# shortest round-trip decimals.
SAME_STATE = 1e-9
ARRIVAL = 20e-6  # [m] the path planner's arrival check
NOISE = 1e-4  # [m] mscr_sim_noisy's tip_noise (sim.test)
LATENCY = 0.3  # [s] its latency
RATE = 200.0  # [Hz] its publish_rate
# [s] Beyond the latency, the measurement may wait for the next tick of the tracker, the follow of the command and the
# transport on loopback; a shared machine's scheduling is given 0.2 s more.
LATENCY_SLACK = 1.0 / RATE + 0.2
FIELD = 0.05  # [T] the turn of the README's `mscr path` example
SYSTEM = os.path.join(os.path.dirname(os.path.dirname(HERE)), 'config', 'systems', 'eight_coils.yaml')
# mscr_base in mns (sim.test's transform): the clamp's position [m] and roll, pitch, yaw [rad] about fixed axes.
CLAMP_XYZ = (0.004, -0.006, 0.005)
CLAMP_RPY = (0.3, -0.2, 0.7)


def distance(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def point(p):
    return (p.x, p.y, p.z)


class Latest(object):
    """Every message of a topic with its arrival time."""

    def __init__(self, topic, kind):
        self.lock = threading.Lock()
        self.messages = []
        self.sub = rospy.Subscriber(topic, kind, self.take, queue_size=1000)

    def take(self, msg):
        with self.lock:
            self.messages.append((time.time(), msg))

    def since(self, t):
        with self.lock:
            return [(at, m) for at, m in self.messages if at >= t]

    def last(self):
        with self.lock:
            return self.messages[-1] if self.messages else None


class Sim(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node('sim_test', anonymous=True)
        cls.design = sys.argv[1] if len(sys.argv) > 1 and sys.argv[1].endswith('.yaml') else DEFAULT
        cls.tool = executable('mscr')
        cls.node = executable('mscr_sim_node')
        cls.command_pub = rospy.Publisher('/mscr_planner/field_command', FieldCommand, queue_size=100)
        cls.tip = Latest('/mscr_planner/tip_measurement', PointStamped)
        cls.noisy = Latest('/mscr_sim_noisy/tip', PointStamped)
        cls.snaps = Latest('/mscr_sim/snap', SimSnap)
        cls.centerline = Latest('/mscr_sim/centerline', Path)
        rospy.wait_for_service('/mscr_planner/predict', timeout=STARTUP_TIMEOUT)
        deadline = time.time() + STARTUP_TIMEOUT
        while time.time() < deadline and (cls.tip.last() is None or cls.noisy.last() is None or
                                          cls.command_pub.get_num_connections() < 2):
            time.sleep(0.05)

    def command(self, strength, angle, azimuth=0.0):
        msg = FieldCommand()
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = FRAME
        msg.field.x, msg.field.y, msg.field.z = field_vector(strength, angle, azimuth)
        msg.strength, msg.angle, msg.azimuth = strength, angle, azimuth
        self.command_pub.publish(msg)

    def settle(self, strength, angle, azimuth=0.0):
        """Command the field from zero (so that the state reached is the field's ramp state) and return the first
        tip of mscr_sim measured after it."""
        self.command(0.0, 0.0)
        self.command(strength, angle, azimuth)
        return self.wait_tip(field_vector(strength, angle, azimuth))

    def wait_tip(self, expected_field=None, after=None):
        """The tip of mscr_sim once it stops changing: two measurements 0.1 s apart that agree."""
        start = time.time()
        previous = None
        while time.time() < start + MESSAGE_TIMEOUT:
            time.sleep(0.1)
            last = self.tip.last()
            if last is not None and previous is not None and distance(point(last[1].point), previous) == 0.0 \
                    and last[0] > start + 0.1:
                return point(last[1].point)
            previous = point(last[1].point) if last else None
        self.fail('mscr_sim\'s tip did not settle')

    def tool_tip(self, strength_mT, angle_deg):
        run = subprocess.run([self.tool, 'shape', '--design-file', self.design, '--field-mT', repr(strength_mT),
                              '--angle-deg', repr(angle_deg), '--json'], stdin=subprocess.DEVNULL,
                             capture_output=True, text=True, timeout=STARTUP_TIMEOUT)
        self.assertEqual(run.returncode, 0, run.stderr)
        out = json.loads(run.stdout)
        return (out['tip_x_m'], out['tip_y_m'], 0.0)

    def test_a_tip_is_the_cores_solve_of_the_commanded_field(self):
        for strength_mT, angle_deg in [(20.0, 90.0), (40.0, 150.0), (10.0, -60.0)]:
            measured = self.settle(strength_mT * 1e-3, math.radians(angle_deg))
            expected = self.tool_tip(strength_mT, angle_deg)
            self.assertLess(distance(measured, expected), SAME_STATE, (strength_mT, angle_deg, measured, expected))
            last = self.tip.last()[1]
            self.assertEqual(last.header.frame_id, FRAME)
        # Out of the x-y plane: the planner's ~predict is the core's solve of the same field.
        measured = self.settle(0.03, math.radians(120.0), 0.7)
        answer = rospy.ServiceProxy('/mscr_planner/predict', Predict)(field_strength=0.03,
                                                                     field_angle=math.radians(120.0),
                                                                     field_azimuth=0.7)
        self.assertTrue(answer.success, answer.message)
        self.assertLess(distance(measured, point(answer.tip)), SAME_STATE)
        self.assertGreater(abs(measured[2]), 1e-3)
        # The centreline ends at the tip.
        path = self.centerline.last()[1]
        self.assertEqual(path.header.frame_id, FRAME)
        self.assertLess(distance(point(path.poses[-1].pose.position), measured), 1e-12)
        self.assertLess(distance(point(path.poses[0].pose.position), (0.0, 0.0, 0.0)), 1e-15)
        # The tf frame of the tip: at the measured tip, oriented as the centreline's last pose (the tip's tangent).
        buffer = tf2_ros.Buffer()
        listener = tf2_ros.TransformListener(buffer)
        t = buffer.lookup_transform(FRAME, 'mscr_sim_tip', rospy.Time(0), rospy.Duration(MESSAGE_TIMEOUT)).transform
        self.assertLess(distance((t.translation.x, t.translation.y, t.translation.z), measured), 1e-12)
        q, e = t.rotation, path.poses[-1].pose.orientation
        self.assertLess(distance((q.x, q.y, q.z), (e.x, e.y, e.z)) + abs(q.w - e.w), 1e-12)
        # Its x axis is the tip's tangent: along the last element of the centreline.
        x_axis = (1 - 2 * (q.y * q.y + q.z * q.z), 2 * (q.x * q.y + q.w * q.z), 2 * (q.x * q.z - q.w * q.y))
        last = [a - b for a, b in zip(point(path.poses[-1].pose.position), point(path.poses[-2].pose.position))]
        norm = math.sqrt(sum(x * x for x in last))
        self.assertLess(distance(x_axis, [x / norm for x in last]), 1e-9)
        del listener

    def test_b_reach_through_the_planner_puts_the_simulated_tip_on_the_target(self):
        self.command(0.0, 0.0)
        self.wait_tip()
        target = PointStamped()
        target.header.frame_id = FRAME
        target.point.x, target.point.y, target.point.z = 0.0192, 0.0212, 0.0
        answer = rospy.ServiceProxy('/mscr_planner/reach', Reach)(ReachRequest(target=target))
        self.assertTrue(answer.success, answer.message)
        measured = self.wait_tip()
        # The planner's answer is reached by the ramp from zero; the simulator follows the line from zero to it.
        self.assertLess(distance(measured, point(answer.tip)), SAME_STATE, (measured, answer.tip))
        self.assertLess(distance(measured, point(target.point)), 2e-7)

    def test_c_the_direct_turn_through_the_axis_snaps(self):
        self.settle(FIELD, math.radians(150.0))
        before = len(self.snaps.since(0.0))
        start, goal = field_vector(FIELD, math.radians(150.0)), field_vector(FIELD, math.radians(-150.0))
        steps = 20
        for i in range(1, steps + 1):
            u = float(i) / steps
            msg = FieldCommand()
            msg.header.frame_id = FRAME
            msg.field.x, msg.field.y, msg.field.z = [a + u * (b - a) for a, b in zip(start, goal)]
            self.command_pub.publish(msg)
            time.sleep(0.01)
        measured = self.wait_tip()
        snaps = [m for _, m in self.snaps.since(0.0)][before:]
        self.assertEqual(len(snaps), 1, snaps)
        snap = snaps[0]
        self.assertEqual(snap.kind, 'out_of_plane')
        self.assertLess(abs(math.atan2(snap.field.y, -snap.field.x)), math.radians(1.0))
        self.assertGreater(snap.tip_before.y, 0.005)
        self.assertLess(snap.tip_after.y, -0.005)
        self.assertFalse(snap.ramp_fallback)
        self.assertEqual(snap.header.frame_id, FRAME)
        self.assertLess(distance(measured, self.tool_tip(FIELD * 1e3, -150.0)), ARRIVAL)

    def test_d_latency_and_stamp(self):
        self.settle(0.0, 0.0)
        time.sleep(LATENCY + 0.2)
        straight = self.noisy.last()[1]
        self.command(0.03, math.radians(90.0))
        sent = time.time()
        expected = self.tool_tip(30.0, 90.0)
        deadline = sent + LATENCY + 2.0
        arrived = None
        while time.time() < deadline and arrived is None:
            time.sleep(0.005)
            for at, m in self.noisy.since(sent):
                if distance(point(m.point), expected) < 10 * NOISE:
                    arrived = (at, m)
                    break
        self.assertIsNotNone(arrived, 'the noisy simulator never showed the commanded state')
        delay = arrived[0] - sent
        self.assertGreaterEqual(delay, LATENCY)
        self.assertLess(delay, LATENCY + LATENCY_SLACK)
        # Stamped when the state was seen: the latency before it was published (and received, on loopback).
        self.assertLess(abs(arrived[0] - LATENCY - arrived[1].header.stamp.to_sec()), LATENCY_SLACK)
        self.assertGreater(distance(point(straight.point), expected), 100 * NOISE)
        print('latency: the commanded state measured %.4f s after the command (latency %g s), stamped %.4f s before '
              'its arrival' % (delay, LATENCY, arrived[0] - arrived[1].header.stamp.to_sec()))

    def test_e_noise_deviation(self):
        self.settle(0.02, math.radians(60.0))
        expected = self.tool_tip(20.0, 60.0)
        time.sleep(LATENCY + 0.1)
        start = time.time()
        time.sleep(3.0)
        samples = [point(m.point) for _, m in self.noisy.since(start)]
        self.assertGreater(len(samples), 300)
        errors = [m - e for s in samples for m, e in zip(s, expected)]
        n = len(errors)
        mean = sum(errors) / n
        sd = math.sqrt(sum((x - mean) ** 2 for x in errors) / (n - 1))
        # The mean's standard error is NOISE / sqrt(n), the sample deviation's NOISE / sqrt(2 n): 5 of each.
        self.assertLess(abs(mean), 5 * NOISE / math.sqrt(n))
        self.assertLess(abs(sd - NOISE), 5 * NOISE / math.sqrt(2 * n), (sd, n))
        print('noise: %d samples, sd %.4g m (asked %.4g m), mean %.3g m' % (n, sd, NOISE, mean))

    def test_f_a_bad_parameter_stops_the_simulator(self):
        cases = [
            ({'tip_noise': -1e-4}, 'tip_noise'),
            ({'stiffness_scale': 0.0}, 'stiffness_scale'),
            ({'magnetization_scale': 'much'}, 'magnetization_scale'),
            ({'field_offset': '0.001 0'}, 'field_offset'),
            ({'field_offset': [0.0, 0.0, 1.0]}, 'field_offset'),
            ({'latency': 20.0}, 'latency'),
            ({'seed': -3}, 'seed'),
            ({'publish_rate': 0.0}, 'publish_rate'),
            ({'lenght': 0.03}, 'lenght'),
            ({'length': -0.03}, 'length'),
            ({'system_calibration': '/nonexistent/coils.yaml'}, 'system_calibration'),
        ]
        failures = []
        env = dict(os.environ, ROS_MASTER_URI=rosgraph.get_master_uri())
        for i, (extra, word) in enumerate(cases):
            name = 'bad_sim_%d' % i
            for params, ns in rosparam.load_file(self.design, default_namespace='/' + name):
                rosparam.upload_params(ns, params)
            for key, value in extra.items():
                rospy.set_param('/%s/%s' % (name, key), value)
            proc = subprocess.Popen([self.node, '__name:=' + name], stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, text=True, env=env)
            try:
                _, err = proc.communicate(timeout=STARTUP_TIMEOUT)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.communicate()
                failures.append('%s: the simulator kept running' % extra)
                continue
            lines = [line for line in err.splitlines() if line.strip()]
            if proc.returncode == 0:
                failures.append('%s: exit status 0' % extra)
            elif len(lines) != 1:
                failures.append('%s: expected one line on stderr, got %r' % (extra, lines))
            elif '~' + word not in lines[0] or 'mscr_sim' not in lines[0]:
                failures.append('%s: %r does not name %r' % (extra, lines[0], word))
        self.assertEqual(failures, [], '\n'.join(failures))

    def test_g_coil_currents_make_the_field(self):
        coils = Latest('/mscr_sim_coils/tip', PointStamped)
        pub = rospy.Publisher('/sim_test/coil_currents', CoilCurrents, queue_size=10)
        deadline = time.time() + STARTUP_TIMEOUT
        while time.time() < deadline and (pub.get_num_connections() < 1 or coils.last() is None):
            time.sleep(0.05)
        straight = point(coils.last()[1].point)
        wanted = field_vector(0.02, math.radians(90.0))  # in mscr_base
        r = rotation(*CLAMP_RPY)
        in_system = [sum(r[i][j] * wanted[j] for j in range(3)) for i in range(3)]
        run = subprocess.run([self.tool, 'currents', '--system', SYSTEM, '--at-m', ','.join(repr(x) for x in CLAMP_XYZ),
                              '--field-mT', ','.join(repr(1e3 * b) for b in in_system), '--json'],
                             stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=STARTUP_TIMEOUT)
        self.assertEqual(run.returncode, 0, run.stderr)
        out = json.loads(run.stdout)
        msg = CoilCurrents()
        msg.header.frame_id = FRAME
        msg.coil_names = out['coil_names']
        msg.currents = out['currents_A']
        # Currents that do not name the calibration's coils are ignored.
        wrong = CoilCurrents(coil_names=list(reversed(out['coil_names'])), currents=out['currents_A'])
        pub.publish(wrong)
        time.sleep(0.3)
        self.assertLess(distance(point(coils.last()[1].point), straight), 1e-15)
        pub.publish(msg)
        expected = self.tool_tip(20.0, 90.0)
        measured = None
        deadline = time.time() + MESSAGE_TIMEOUT
        while time.time() < deadline:
            time.sleep(0.1)
            measured = point(coils.last()[1].point)
            if distance(measured, expected) < SAME_STATE:
                break
        self.assertLess(distance(measured, expected), SAME_STATE, (measured, expected))


if __name__ == '__main__':
    rostest.rosrun(PKG, 'sim', Sim, sys.argv)
