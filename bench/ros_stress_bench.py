#!/usr/bin/python3
"""The node under stress, through ROS on loopback. Starts its own master (on a free port) and then:
  1. shutdown: --shutdowns fresh nodes with a 0.25 mT x 0.25 deg workspace map (about ten seconds on one core), each
     sent SIGINT --shutdown-delay s after its services appear, while the map is computed: the time from SIGINT to
     the exit of the process; then as many nodes without a map, for the part of that time that is roscpp's own;
  2. the property run of test/ros/node_properties.py with --requests seeded random valid, invalid and boundary
     requests (default 10,000) on a node with the default map: the same promises as the rostest, and the figures.
Run it after scripts/build.sh, with the devel space sourced:
    source build/devel/setup.bash && python3 bench/ros_stress_bench.py [--requests 10000] [--shutdowns 10]
The master restart is timed by test/ros/master_restart.py itself (it prints its figures); see docs/node.md.
"""
import argparse
import math
import os
import signal
import socket
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
DESIGN = os.path.join(ROOT, 'config', 'default.yaml')
SHUTDOWN_BUDGET = 0.2  # [s]


def free_port():
    with socket.socket() as s:
        s.bind(('localhost', 0))
        return s.getsockname()[1]


def wait_for(what, predicate, seconds, poll=0.01):
    deadline = time.time() + seconds
    while time.time() < deadline:
        try:
            if predicate():
                return
        except Exception:  # not up yet
            pass
        time.sleep(poll)
    sys.exit('ros_stress_bench: %s did not come up within %g s' % (what, seconds))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--requests', type=int, default=10000, help='random requests of the property run')
    parser.add_argument('--seed', type=int, default=1, help='seed of the property run')
    parser.add_argument('--shutdowns', type=int, default=10, help='nodes stopped while their map is computed')
    parser.add_argument('--shutdown-delay', type=float, default=0.3, help='[s] from the services to SIGINT')
    args = parser.parse_args()

    port = free_port()
    os.environ.update(ROS_MASTER_URI='http://localhost:%d' % port, ROS_HOSTNAME='localhost')
    import rosgraph
    import roslib.packages
    import rosparam
    import rospy
    from mscr_planner.srv import Workspace
    sys.path.insert(0, os.path.join(ROOT, 'test', 'ros'))
    import node_properties

    node_executable = roslib.packages.find_node('mscr_planner', 'mscr_planner_node')[0]
    master = subprocess.Popen(['rosmaster', '--core', '-p', str(port)], stdin=subprocess.DEVNULL,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    running = []

    def start(name, extra):
        for params, ns in rosparam.load_file(DESIGN, default_namespace='/' + name):
            rosparam.upload_params(ns, params)
        for key, value in extra.items():
            rospy.set_param('/%s/%s' % (name, key), value)
        proc = subprocess.Popen([node_executable, '__name:=' + name], stdin=subprocess.DEVNULL,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        running.append(proc)
        lookup = rosgraph.Master('/ros_stress_bench')
        wait_for(name, lambda: lookup.lookupService('/%s/workspace' % name), 60)
        return proc

    try:
        wait_for('the ROS master', lambda: rosgraph.Master('/ros_stress_bench').is_online(), 30)
        rospy.init_node('ros_stress_bench', anonymous=True, disable_signals=True)

        fine = {'workspace_field_step': 0.00025, 'workspace_angle_step': math.pi / 720}
        for label, extra in (('map computing', fine), ('no map', dict(fine, workspace_map=False))):
            seconds, still_computing = [], 0
            for i in range(args.shutdowns):
                name = 'stress_shutdown_%d_%d' % (len(extra), i)
                proc = start(name, extra)
                time.sleep(args.shutdown_delay)
                w = rospy.ServiceProxy('/%s/workspace' % name, Workspace)()
                still_computing += w.status == w.NOT_READY and 'being computed' in w.message
                t0 = time.perf_counter()
                proc.send_signal(signal.SIGINT)
                proc.wait(timeout=60)
                seconds.append(time.perf_counter() - t0)
                if proc.returncode != 0:
                    sys.exit('ros_stress_bench: %s exited with status %d' % (name, proc.returncode))
            ms = sorted(1e3 * s for s in seconds)
            print('shutdown, %-13s %2d nodes (%d with the map still computing): SIGINT to exit median %.0f ms, '
                  'max %.0f ms, %d of %d within %.0f ms'
                  % (label + ':', len(ms), still_computing, statistics.median(ms), ms[-1],
                     sum(m <= 1e3 * SHUTDOWN_BUDGET for m in ms), len(ms), 1e3 * SHUTDOWN_BUDGET))

        start('mscr_planner', {})
        node_properties.run(args.requests, seed=args.seed, warmup=node_properties.TEST_WARMUP, log=print)
        print('property run: every promise held over %d requests' % (args.requests + node_properties.TEST_WARMUP))
    finally:
        for proc in running:
            if proc.poll() is None:
                proc.send_signal(signal.SIGINT)
                proc.wait(timeout=60)
        master.send_signal(signal.SIGINT)
        master.wait(timeout=30)


if __name__ == '__main__':
    main()
