#!/usr/bin/python3
"""Round trips of the planner's services through ROS on loopback, and the node's memory over many calls.

Starts its own master (on a free port) and `roslaunch mscr_planner planner.launch`, then:
  1. ~reach to 1000 varied reachable targets (tips of ~predict at seeded random fields), and 1000 ~contact calls from
     such reaches at seeded random forces that each can attain: median and 99th percentile round trip;
  2. the node's resident memory (VmRSS) before and after 10,000 further calls (reach, contact, predict in turn).
Run it after scripts/build.sh, with the devel space sourced:
    source build/devel/setup.bash && python3 bench/ros_bench.py [--calls 1000] [--memory-calls 10000]
"""
import argparse
import math
import os
import random
import signal
import socket
import subprocess
import sys
import time
import xmlrpc.client

import rosgraph
import rosnode
import rospy
from mscr_planner.srv import Contact, ContactRequest, Predict, PredictRequest, Reach, ReachRequest

NODE = '/mscr_planner'
MAX_FIELD = 0.08  # [T] the default design file's max_field; the targets are drawn below it
FORCE_MIN, FORCE_MAX = 0.1, 0.4  # [N] the default design file's band


def free_port():
    with socket.socket() as s:
        s.bind(('localhost', 0))
        return s.getsockname()[1]


def wait_for(what, predicate, seconds):
    deadline = time.time() + seconds
    while time.time() < deadline:
        try:
            if predicate():
                return
        except Exception:  # the master or the node is not up yet
            pass
        time.sleep(0.1)
    sys.exit('ros_bench: %s did not come up within %g s' % (what, seconds))


def node_rss_kib(pid):
    with open('/proc/%d/status' % pid) as f:
        for line in f:
            if line.startswith('VmRSS:'):
                return int(line.split()[1])
    raise RuntimeError('no VmRSS for pid %d' % pid)


def percentile(sorted_values, q):
    return sorted_values[min(len(sorted_values) - 1, int(q * len(sorted_values)))]


def summary(name, seconds, ok):
    ms = sorted(1e3 * s for s in seconds)
    print('%-8s %5d calls (%d succeeded): median %.3f ms, p99 %.3f ms, max %.3f ms'
          % (name, len(ms), ok, percentile(ms, 0.5), percentile(ms, 0.99), ms[-1]))


def run(args):
    rospy.init_node('ros_bench', anonymous=True, disable_signals=True)
    for name in ('reach', 'contact', 'predict'):
        rospy.wait_for_service(NODE + '/' + name, timeout=60.0)
    reach = rospy.ServiceProxy(NODE + '/reach', Reach, persistent=True)
    contact = rospy.ServiceProxy(NODE + '/contact', Contact, persistent=True)
    predict = rospy.ServiceProxy(NODE + '/predict', Predict, persistent=True)
    uri = rosnode.get_api_uri(rosgraph.Master('/ros_bench'), NODE)
    pid = xmlrpc.client.ServerProxy(uri).getPid('/ros_bench')[2]

    rng = random.Random(args.seed)

    def random_target():
        while True:
            p = predict(PredictRequest(field_strength=rng.uniform(0.0, 0.95 * MAX_FIELD),
                                       field_angle=rng.uniform(-math.pi, math.pi)))
            if p.success:
                return p.tip.x, p.tip.y

    def reach_request(x, y):
        request = ReachRequest()
        request.target.point.x, request.target.point.y = x, y
        return request

    # Reaches to varied targets; after each, a contact at a random force that this reach can attain (an untimed
    # probe at force_max tells the largest), so that the contact timings are of answers, not of refusals.
    targets, reach_s, contact_s, reach_ok, contact_ok, failed = [], [], [], 0, 0, []
    while len(reach_s) < args.calls or len(contact_s) < args.calls:
        x, y = random_target()
        t0 = time.perf_counter()
        r = reach(reach_request(x, y))
        elapsed = time.perf_counter() - t0
        if len(reach_s) < args.calls:
            reach_s.append(elapsed)
            reach_ok += r.success
        if not r.success:
            continue
        targets.append((x, y))
        if len(contact_s) >= args.calls:
            continue
        probe = contact(ContactRequest(force=FORCE_MAX))
        largest = FORCE_MAX if probe.success else probe.force
        if probe.status not in (probe.OK, probe.FORCE_UNATTAINABLE) or largest < FORCE_MIN:
            continue
        t0 = time.perf_counter()
        wanted = rng.uniform(FORCE_MIN, largest)
        c = contact(ContactRequest(force=wanted))
        contact_s.append(time.perf_counter() - t0)
        contact_ok += c.success
        if not c.success:
            failed.append('contact of %.9g N from (%.6g, %.6g) m: %s' % (wanted, x, y, c.message))
    summary('~reach', reach_s, reach_ok)
    summary('~contact', contact_s, contact_ok)
    for line in failed:
        print('  not served: ' + line)

    rss0 = node_rss_kib(pid)
    for i in range(args.memory_calls):
        x, y = targets[i % len(targets)]
        kind = i % 3
        if kind == 0:
            reach(reach_request(x, y))
        elif kind == 1:
            contact(ContactRequest(force=0.2))
        else:
            predict(PredictRequest(field_strength=0.045, field_angle=3.14159))
    rss1 = node_rss_kib(pid)
    print('node RSS: %d KiB after the timed calls, %d KiB after %d more calls (%+d KiB)'
          % (rss0, rss1, args.memory_calls, rss1 - rss0))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--calls', type=int, default=1000, help='timed reach and contact calls (default 1000)')
    parser.add_argument('--memory-calls', type=int, default=10000, help='calls between the RSS readings')
    parser.add_argument('--seed', type=int, default=1, help='seed of the random fields and forces')
    args = parser.parse_args()

    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port, ROS_HOSTNAME='localhost')
    os.environ.update(env)
    log = open(os.devnull, 'w')
    core = subprocess.Popen(['roscore', '-p', str(port)], stdin=subprocess.DEVNULL, stdout=log, stderr=log, env=env)
    launch = None
    try:
        wait_for('the ROS master', lambda: rosgraph.Master('/ros_bench').is_online(), 30)
        launch = subprocess.Popen(['roslaunch', 'mscr_planner', 'planner.launch'], stdin=subprocess.DEVNULL,
                                  stdout=log, stderr=log, env=env)
        run(args)
    finally:
        # SIGINT lets roslaunch and roscore stop their children; SIGKILL would leave them behind.
        for proc in (launch, core):
            if proc is not None and proc.poll() is None:
                proc.send_signal(signal.SIGINT)
                proc.wait(timeout=30)


if __name__ == '__main__':
    main()
