#!/usr/bin/python3
"""A bad parameter file stops mscr_planner_node at startup with one clear line on stderr and a non-zero exit,
and `mscr --design-file` refuses the same files. A design file written by `mscr design --out` loads into the node
unchanged. A node stopped by SIGINT while its workspace map is still being computed cancels it and exits cleanly.

Each file in test/ros/config/bad_*.yaml is loaded as the private parameters of a fresh node name (as planner.launch
does with <rosparam command="load">), the node is started, and its exit status and stderr are checked. The default
design file, loaded the same way, must start a node that serves, so that a refusal is due to the bad value.
"""
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rosgraph
import rosparam
import rospy
import rosservice
import rostest
from mscr_planner.srv import Predict, Workspace

from rig import executable

PKG = 'mscr_planner'
HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, 'config')
DEFAULT = os.path.join(os.path.dirname(os.path.dirname(HERE)), 'config', 'default.yaml')
STARTUP_TIMEOUT = 60.0  # [s] a node must exit (bad file) or serve (good file) within this
SHUTDOWN_BUDGET = 0.2  # [s] from SIGINT to exit while the map is computed
SHUTDOWN_LIMIT = 2.0  # [s] what the test enforces: ten times the budget, a fifth of the map's time

# File, and a word the error line must contain: the parameter or value at fault.
CASES = [
    ('bad_negative_length.yaml', 'length'),
    ('bad_length_not_number.yaml', 'length'),
    ('bad_nan_diameter.yaml', 'diameter'),
    ('bad_phi_not_allowed.yaml', '0.5'),
    ('bad_design_not_list.yaml', 'design'),
    ('bad_empty_design.yaml', 'design'),
    ('bad_elements_not_multiple.yaml', 'elements'),
    ('bad_elements_not_integer.yaml', 'elements'),
    ('bad_force_band_inverted.yaml', 'force_min'),
    ('bad_max_field_zero.yaml', 'max_field'),
    ('bad_unknown_key.yaml', 'lenght'),
    ('bad_missing_design.yaml', 'design'),
    ('bad_shaft_diameter_negative.yaml', 'shaft_diameter'),
]
# The node's own keys, which a design file for `mscr` does not have (the file loader refuses them as unknown keys, so
# they are not part of the loader's agreement below).
NODE_CASES = [
    ('bad_workspace_field_step_negative.yaml', 'workspace_field_step'),
    ('bad_workspace_angle_step_too_large.yaml', 'workspace_angle_step'),
    ('bad_workspace_grid_too_fine.yaml', '1000000'),
    ('bad_workspace_map_not_bool.yaml', 'workspace_map'),
    ('bad_advance_range_inverted.yaml', 'advance_max'),
    ('bad_transform_timeout_negative.yaml', 'transform_timeout'),
    ('bad_click_press_force_out_of_band.yaml', 'click_press_force'),
    ('bad_max_field_rate_zero.yaml', 'max_field_rate'),
    ('bad_max_turn_rate_negative.yaml', 'max_turn_rate'),
    ('bad_max_advance_rate_nan.yaml', 'max_advance_rate'),
    ('bad_uniform_tolerance_zero.yaml', 'uniform_tolerance'),
    # Work bounds: a rod of more than MSCR_ELEMENTS_MAX elements, a map of more than MSCR_WORKSPACE_MAP_WORK_MAX.
    ('bad_advance_max_too_long.yaml', '2000'),
    ('bad_workspace_map_work_too_large.yaml', 'workspace map'),
]
# Good files: the default, and the same values written with exponents and integers.
GOOD = [DEFAULT, os.path.join(CONFIG, 'exponent_numbers.yaml')]


def load_params(path, namespace):
    for params, ns in rosparam.load_file(path, default_namespace=namespace):
        rosparam.upload_params(ns, params)


class BadParameters(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node('bad_parameters_test', anonymous=True)
        cls.node = executable('mscr_planner_node')
        cls.tool = executable('mscr')

    def start(self, path, name, extra=None):
        load_params(path, '/' + name)
        for key, value in (extra or {}).items():
            rospy.set_param('/%s/%s' % (name, key), value)
        # rostest gives this test its master on the command line; the node started here must use the same one.
        env = dict(os.environ, ROS_MASTER_URI=rosgraph.get_master_uri())
        return subprocess.Popen([self.node, '__name:=' + name], stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, env=env)

    def test_good_files_serve(self):
        failures = []
        for i, path in enumerate(GOOD):
            name = 'good_planner_%d' % i
            proc = self.start(path, name)
            deadline = time.time() + STARTUP_TIMEOUT
            served = False
            while time.time() < deadline and proc.poll() is None and not served:
                served = '/%s/reach' % name in (rosservice.get_service_list() or [])
                time.sleep(0.1)
            if proc.poll() is None:
                proc.terminate()
            _, err = proc.communicate(timeout=STARTUP_TIMEOUT)
            if not served:
                failures.append('%s: the node did not serve ~reach (exit %s): %s' % (path, proc.returncode, err))
        self.assertEqual(failures, [], '\n'.join(failures))

    def test_design_tool_output_loads_unchanged(self):
        """A design file written by `mscr design --out` starts a node whose ~predict is the tool's own shape of it."""
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, 'designed.yaml')
            run = subprocess.run([self.tool, 'design', '--population', '20', '--elites', '2', '--crossover', '16',
                                  '--mutants', '2', '--generations-max', '3', '--seed', '5', '--quiet',
                                  '--out', path], stdin=subprocess.DEVNULL, capture_output=True, text=True,
                                 timeout=STARTUP_TIMEOUT)
            self.assertIn(run.returncode, (0, 1), run.stderr)
            self.assertTrue(os.path.exists(path), run.stderr)
            shape = subprocess.run([self.tool, 'shape', '--design-file', path, '--field-mT', '40', '--angle-deg',
                                    '150', '--json'], stdin=subprocess.DEVNULL, capture_output=True, text=True,
                                   timeout=STARTUP_TIMEOUT)
            self.assertEqual(shape.returncode, 0, shape.stderr)
            expected = json.loads(shape.stdout)
            name = 'designed_planner'
            proc = self.start(path, name, {'workspace_map': False})
            try:
                rospy.wait_for_service('/%s/predict' % name, timeout=STARTUP_TIMEOUT)
                answer = rospy.ServiceProxy('/%s/predict' % name, Predict)(field_strength=0.040,
                                                                           field_angle=math.radians(150.0))
            finally:
                proc.send_signal(signal.SIGINT)
                proc.communicate(timeout=STARTUP_TIMEOUT)
            self.assertTrue(answer.success, answer.message)
            self.assertAlmostEqual(answer.tip.x, expected['tip_x_m'], delta=1e-12)
            self.assertAlmostEqual(answer.tip.y, expected['tip_y_m'], delta=1e-12)
            self.assertAlmostEqual(answer.tip_angle, math.radians(expected['tip_angle_deg']), delta=1e-12)

    def test_the_file_loader_agrees(self):
        """`mscr --design-file` refuses the same files (exit 2) and accepts the good ones."""
        failures = []
        for path, expected in [(os.path.join(CONFIG, f), 2) for f, _ in CASES] + [(g, 0) for g in GOOD]:
            run = subprocess.run([self.tool, 'shape', '--design-file', path, '--field-mT', '10', '--angle-deg', '90'],
                                 stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=STARTUP_TIMEOUT)
            if run.returncode != expected:
                failures.append('%s: mscr exit %d, expected %d: %s' % (path, run.returncode, expected, run.stderr))
        self.assertEqual(failures, [], '\n'.join(failures))

    def test_bad_files_stop_the_node(self):
        failures = []
        for i, (filename, word) in enumerate(CASES + NODE_CASES):
            proc = self.start(os.path.join(CONFIG, filename), 'bad_planner_%d' % i)
            try:
                _, err = proc.communicate(timeout=STARTUP_TIMEOUT)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.communicate()
                failures.append('%s: the node kept running' % filename)
                continue
            lines = [line for line in err.splitlines() if line.strip()]
            if proc.returncode == 0:
                failures.append('%s: exit status 0' % filename)
            elif len(lines) != 1:
                failures.append('%s: expected one line on stderr, got %r' % (filename, lines))
            elif word not in lines[0] or 'mscr_planner' not in lines[0]:
                failures.append('%s: %r does not name %r' % (filename, lines[0], word))
        self.assertEqual(failures, [], '\n'.join(failures))

    def test_shutdown_while_the_map_is_computed(self):
        """SIGINT while the workspace map is still being computed: the node cancels the map and exits with status 0
        long before the map could have finished. A grid of 0.25 mT x 0.25 deg (about ten seconds on one core) is still
        being computed when the signal is sent. The time from SIGINT to exit is printed against the budget of 0.2 s
        (bench/ros_bench.py measures it over many nodes, with and without a map: roscpp's own shutdown, which polls
        at 0.1 s, takes most of it); the test fails beyond SHUTDOWN_LIMIT, which a node that waited for its map
        exceeds many times over, so that the load of a shared machine does not decide it."""
        name = 'shutdown_planner'
        proc = self.start(DEFAULT, name, {'workspace_field_step': 0.00025, 'workspace_angle_step': math.pi / 720})
        try:
            rospy.wait_for_service('/%s/workspace' % name, timeout=STARTUP_TIMEOUT)
            answer = rospy.ServiceProxy('/%s/workspace' % name, Workspace)()
        except Exception:
            proc.kill()
            proc.communicate()
            raise
        if answer.status != answer.NOT_READY:
            proc.kill()
            proc.communicate()
            self.fail('the map was finished before the signal could be sent: %s' % answer.message)
        start = time.time()
        proc.send_signal(signal.SIGINT)
        try:
            _, err = proc.communicate(timeout=STARTUP_TIMEOUT)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.communicate()
            self.fail('the node did not exit within %g s of SIGINT' % STARTUP_TIMEOUT)
        elapsed = time.time() - start
        print('exit %d %.3f s after SIGINT (budget %g s)' % (proc.returncode, elapsed, SHUTDOWN_BUDGET))
        self.assertEqual(proc.returncode, 0, err)
        self.assertNotIn('terminate', err)
        self.assertLess(elapsed, SHUTDOWN_LIMIT, 'the node waited for its map instead of cancelling it')


if __name__ == '__main__':
    rostest.rosrun(PKG, 'bad_parameters', BadParameters, sys.argv)
