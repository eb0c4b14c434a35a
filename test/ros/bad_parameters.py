#!/usr/bin/python3
"""A bad parameter file stops mscr_planner_node at startup with one clear line on stderr and a non-zero exit,
and `mscr --design-file` refuses the same files.

Each file in test/ros/config/bad_*.yaml is loaded as the private parameters of a fresh node name (as planner.launch
does with <rosparam command="load">), the node is started, and its exit status and stderr are checked. The default
design file, loaded the same way, must start a node that serves, so that a refusal is due to the bad value.
"""
import os
import subprocess
import sys
import time
import unittest

import roslib.packages
import rosgraph
import rosparam
import rospy
import rosservice
import rostest

PKG = 'mscr_planner'
HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, 'config')
DEFAULT = os.path.join(os.path.dirname(os.path.dirname(HERE)), 'config', 'default.yaml')
STARTUP_TIMEOUT = 60.0  # [s] a node must exit (bad file) or serve (good file) within this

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
]
# Good files: the default, and the same values written with exponents and integers.
GOOD = [DEFAULT, os.path.join(CONFIG, 'exponent_numbers.yaml')]


def executable(name):
    found = roslib.packages.find_node(PKG, name)
    if not found:
        raise RuntimeError('%s not found: build the package first' % name)
    return found[0]


def load_params(path, namespace):
    for params, ns in rosparam.load_file(path, default_namespace=namespace):
        rosparam.upload_params(ns, params)


class BadParameters(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node('bad_parameters_test', anonymous=True)
        cls.node = executable('mscr_planner_node')
        cls.tool = executable('mscr')

    def start(self, path, name):
        load_params(path, '/' + name)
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
        for i, (filename, word) in enumerate(CASES):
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


if __name__ == '__main__':
    rostest.rosrun(PKG, 'bad_parameters', BadParameters, sys.argv)
