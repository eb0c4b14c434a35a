#!/usr/bin/python3
"""~reach round trips through ROS on loopback with a navigation system loaded: the 3-D rod in the coils' field.

Starts its own master (on a free port) and `roslaunch mscr_planner planner.launch` with the 3-coil example and its
limits (config/systems/three_coils*.yaml), the clamp placed in the system's frame (world_frame:=mns) at
(4, -6, 5) mm, turned by roll, pitch and yaw (0.3, -0.2, 0.7) rad, the workspace map off. The targets are the 3-D tips
of the backward model's currents for seeded random fields at the clamp (5 to 20 mT, 30 to 150 degrees, any azimuth),
computed with the mscr tool (`mscr currents`, then `mscr shape --system`); each is sent to ~reach once and timed.
Prints the median, the 90th percentile and the largest round trip, how many targets were reached, and the largest
distance between the answer's currents and those that made the target. With --uniform the node runs with
~uniform_model true (the uniform model of the field at the clamp, for comparison).
Run it after scripts/build.sh, with the devel space sourced:
    source build/devel/setup.bash && python3 bench/ros_reach3_bench.py [--targets 40] [--seed 1] [--uniform]
"""
import argparse
import json
import math
import os
import random
import subprocess
import sys
import time

import roslib.packages
import rosgraph
import rospy
from mscr_planner.srv import Reach, ReachRequest, ReachResponse
from ros_bench_common import launch_planner, own_master, stop, wait_for

NODE = '/mscr_planner'
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DESIGN = os.path.join(ROOT, 'config', 'default.yaml')
CALIBRATION = os.path.join(ROOT, 'config', 'systems', 'three_coils.yaml')
LIMITS = os.path.join(ROOT, 'config', 'systems', 'three_coils_limits.yaml')
CLAMP_XYZ = (0.004, -0.006, 0.005)  # [m] in the system's frame
CLAMP_RPY = (0.3, -0.2, 0.7)  # [rad]


def rotation(roll, pitch, yaw):
    """Rz(yaw) Ry(pitch) Rx(roll) as rows."""
    def mul(a, b):
        return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    c, s = math.cos, math.sin
    rx = [[1, 0, 0], [0, c(roll), -s(roll)], [0, s(roll), c(roll)]]
    ry = [[c(pitch), 0, s(pitch)], [0, 1, 0], [-s(pitch), 0, c(pitch)]]
    rz = [[c(yaw), -s(yaw), 0], [s(yaw), c(yaw), 0], [0, 0, 1]]
    return mul(rz, mul(ry, rx))


def joined(values):
    return ','.join(repr(float(v)) for v in values)


def tool(*flags):
    found = roslib.packages.find_node('mscr_planner', 'mscr')
    if not found:
        sys.exit('ros_reach3_bench: mscr not found: build the package first')
    run = subprocess.run([found[0]] + list(flags) + ['--json'], stdin=subprocess.DEVNULL, capture_output=True,
                         text=True, timeout=120)
    if run.returncode != 0:
        sys.exit('ros_reach3_bench: mscr %s: %s' % (flags[0], run.stderr.strip()))
    return json.loads(run.stdout)


def targets(count, seed):
    """(target, currents) pairs: the 3-D tips of the currents of seeded random fields at the clamp."""
    rng = random.Random(seed)
    r = rotation(*CLAMP_RPY)
    out = []
    while len(out) < count:
        b = rng.uniform(5.0, 20.0)  # [mT]
        psi, alpha = math.radians(rng.uniform(30.0, 150.0)), rng.uniform(-math.pi / 2, math.pi / 2)
        clamp_field = (b * math.cos(psi), b * math.sin(psi) * math.cos(alpha), b * math.sin(psi) * math.sin(alpha))
        in_system = [sum(r[i][k] * clamp_field[k] for k in range(3)) for i in range(3)]
        made = tool('currents', '--system', CALIBRATION, '--at-m', joined(CLAMP_XYZ), '--field-mT', joined(in_system))
        if not made['feasible']:
            continue
        shape = tool('shape', '--design-file', DESIGN, '--system', CALIBRATION, '--currents-A',
                     joined(made['currents_A']), '--clamp-at-m', joined(CLAMP_XYZ), '--clamp-rpy-deg',
                     joined(math.degrees(a) for a in CLAMP_RPY))
        if not shape.get('stable'):
            continue
        out.append((tuple(shape['tip_%s_m' % a] for a in 'xyz'), made['currents_A']))
    return out


def percentile(sorted_values, q):
    return sorted_values[min(len(sorted_values) - 1, int(round(q * (len(sorted_values) - 1))))]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--targets', type=int, default=40, help='timed ~reach calls, one per target (default 40)')
    parser.add_argument('--seed', type=int, default=1, help='seed of the random fields')
    parser.add_argument('--uniform', action='store_true', help='the node with ~uniform_model true')
    args = parser.parse_args()
    if args.targets < 1:
        sys.exit('ros_reach3_bench: --targets must be at least 1')
    cases = targets(args.targets, args.seed)
    with own_master('ros_reach3_bench') as env:
        rospy.set_param(NODE + '/uniform_model', bool(args.uniform))
        planner = launch_planner(env, 'system_calibration:=' + CALIBRATION, 'system_limits:=' + LIMITS,
                                 'world_frame:=mns', 'xyz:=' + ' '.join(repr(v) for v in CLAMP_XYZ),
                                 'rpy:=' + ' '.join(repr(v) for v in CLAMP_RPY), 'workspace_map:=false')
        try:
            master = rosgraph.Master('/ros_reach3_bench')
            wait_for('the node', lambda: master.lookupService(NODE + '/reach'), 60, poll=0.005)
            reach = rospy.ServiceProxy(NODE + '/reach', Reach, persistent=True)
            # The clamp's transform reaches the node's listener: a first reach that is not refused for it.
            request = ReachRequest()
            request.target.point.x, request.target.point.y, request.target.point.z = cases[0][0]
            wait_for('the clamp\'s transform', lambda: reach(request).status != ReachResponse.TRANSFORM_FAILED, 30)
            seconds, ok, worst_current, models = [], 0, 0.0, set()
            for target, currents in cases:
                request = ReachRequest()
                request.target.point.x, request.target.point.y, request.target.point.z = target
                t0 = time.perf_counter()
                r = reach(request)
                seconds.append(time.perf_counter() - t0)
                models.add(r.model)
                if r.success:
                    ok += 1
                    worst_current = max(worst_current, max(abs(a - b) for a, b in zip(r.currents, currents)))
            reach.close()
        finally:
            stop(planner, 60)
    ms = sorted(1e3 * s for s in seconds)
    print('~reach with the 3-coil example (model %s): %d targets (%d reached): median %.2f ms, p90 %.2f ms, max %.2f '
          'ms; answers within %.3g A of the currents that made the targets'
          % ('/'.join(sorted(models)), len(ms), ok, percentile(ms, 0.5), percentile(ms, 0.9), ms[-1], worst_current))


if __name__ == '__main__':
    main()
