#!/usr/bin/python3
"""Round trips of the planner's services through ROS on loopback, and the node's memory over many calls.

Starts its own master (on a free port) and `roslaunch mscr_planner planner.launch`, then:
  1. startup, repeated --startups times with a fresh node: the round trip of the first ~reach made as soon as the
     services appear, while the workspace map is still being computed in the background (checked with ~workspace
     before and after the reach), and the map's computing time; then the same with fresh nodes started with
     workspace_map:=false, whose first reach pays the same connection set-up with no map computed beside it;
  2. with the map finished: ~reach to 1000 varied reachable targets (tips of ~predict at seeded random fields), and
     1000 ~contact calls from such reaches at seeded random forces that each can attain: median and 99th percentile;
  3. the node's resident memory (VmRSS) before and after 10,000 further calls (reach, contact, predict in turn);
  4. the same 1000 reach targets sent to a node started with workspace_map:=false (the core's built-in first
     guesses instead of the map's nearest sample).
Run it after scripts/build.sh, with the devel space sourced:
    source build/devel/setup.bash && python3 bench/ros_bench.py [--calls 1000] [--memory-calls 10000] [--startups 5]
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
from mscr_planner.srv import (Contact, ContactRequest, Predict, PredictRequest, Reach, ReachRequest, Workspace,
                              WorkspaceRequest)

NODE = '/mscr_planner'
MAX_FIELD = 0.08  # [T] the default design file's max_field; the targets are drawn below it
FORCE_MIN, FORCE_MAX = 0.1, 0.4  # [N] the default design file's band
STARTUP_TARGET = (0.0192, 0.0212)  # [m] the paper's step-1 target
MAP_TIMEOUT = 120.0  # [s] the map must be finished within this


def free_port():
    with socket.socket() as s:
        s.bind(('localhost', 0))
        return s.getsockname()[1]


def wait_for(what, predicate, seconds, poll=0.1):
    deadline = time.time() + seconds
    while time.time() < deadline:
        try:
            if predicate():
                return
        except Exception:  # the master or the node is not up yet
            pass
        time.sleep(poll)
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
    print('%-22s %5d calls (%d succeeded): median %.3f ms, p99 %.3f ms, max %.3f ms'
          % (name, len(ms), ok, percentile(ms, 0.5), percentile(ms, 0.99), ms[-1]))


def reach_request(x, y):
    request = ReachRequest()
    request.target.point.x, request.target.point.y = x, y
    return request


class Planner:
    """One roslaunch of planner.launch and persistent clients of its services."""

    def __init__(self, env, launch_args=()):
        self.proc = subprocess.Popen(['roslaunch', 'mscr_planner', 'planner.launch'] + list(launch_args),
                                     stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                     env=env)
        master = rosgraph.Master('/ros_bench')
        # Poll the master directly (not rospy.wait_for_service, which sleeps in steps) so that the first call goes
        # out as soon as the node has advertised its services.
        wait_for('the node', lambda: master.lookupService(NODE + '/workspace'), 60, poll=0.005)
        self.reach = rospy.ServiceProxy(NODE + '/reach', Reach, persistent=True)
        self.contact = rospy.ServiceProxy(NODE + '/contact', Contact, persistent=True)
        self.predict = rospy.ServiceProxy(NODE + '/predict', Predict, persistent=True)
        self.workspace = rospy.ServiceProxy(NODE + '/workspace', Workspace, persistent=True)
        self.master = master

    def pid(self):
        uri = rosnode.get_api_uri(self.master, NODE)
        return xmlrpc.client.ServerProxy(uri).getPid('/ros_bench')[2]

    def wait_for_map(self):
        deadline = time.time() + MAP_TIMEOUT
        while time.time() < deadline:
            w = self.workspace(WorkspaceRequest())
            if w.status != w.NOT_READY:
                return w
            time.sleep(0.05)
        sys.exit('ros_bench: the workspace map was not finished within %g s' % MAP_TIMEOUT)

    def stop(self):
        for proxy in (self.reach, self.contact, self.predict, self.workspace):
            proxy.close()
        # SIGINT lets roslaunch stop the node; SIGKILL would leave it behind.
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            self.proc.wait(timeout=60)
        # The next node takes the same name: wait until this one has left the master.
        wait_for('the old node to leave', lambda: not self.registered(), 30)

    def registered(self):
        try:
            return bool(self.master.lookupService(NODE + '/workspace'))
        except rosgraph.MasterError:
            return False


def startup(env, count, launch_args=()):
    """The first ~reach of fresh nodes, while their maps are computed (or without a map)."""
    first_s, overlapped, compute_s = [], 0, []
    for _ in range(count):
        planner = Planner(env, launch_args)
        before = planner.workspace(WorkspaceRequest())
        t0 = time.perf_counter()
        r = planner.reach(reach_request(*STARTUP_TARGET))
        elapsed = time.perf_counter() - t0
        after = planner.workspace(WorkspaceRequest())
        if not r.success:
            sys.exit('ros_bench: the first reach failed: %s' % r.message)
        first_s.append(elapsed)
        overlapped += before.status == before.NOT_READY and after.status == after.NOT_READY
        if launch_args:
            planner.stop()
            continue
        compute_s.append(planner.wait_for_map().compute_time)
        planner.stop()
    ms = ', '.join('%.2f' % (1e3 * s) for s in first_s)
    if launch_args:
        print('first ~reach after startup, no map: %s ms' % ms)
    else:
        # The reach must not wait for the map: its round trip as a share of the map's time (formerly asserted in
        # test/ros/test_workspace.cpp, which now checks only that the reach was answered while the map computed).
        share = max(f / c for f, c in zip(first_s, compute_s))
        print('first ~reach after startup: %s ms (%d of %d made while the map was computed; map %s s; '
              'at most %.1f %% of the map\'s time)'
              % (ms, overlapped, count, ', '.join('%.2f' % s for s in compute_s), 100.0 * share))


def timed_reaches(planner, targets):
    seconds, ok = [], 0
    for x, y in targets:
        t0 = time.perf_counter()
        r = planner.reach(reach_request(x, y))
        seconds.append(time.perf_counter() - t0)
        ok += r.success
    return seconds, ok


def with_map(planner, args):
    """Reach and contact round trips, and memory, with the map finished; returns the reach targets."""
    w = planner.wait_for_map()
    print('workspace map: %s' % w.message)
    rng = random.Random(args.seed)

    def random_target():
        while True:
            p = planner.predict(PredictRequest(field_strength=rng.uniform(0.0, 0.95 * MAX_FIELD),
                                               field_angle=rng.uniform(-math.pi, math.pi)))
            if p.success:
                return p.tip.x, p.tip.y

    # Reaches to varied targets; after each, a contact at a random force that this reach can attain (an untimed
    # probe at force_max tells the largest), so that the contact timings are of answers, not of refusals.
    reach_targets, targets, reach_s, contact_s, reach_ok, contact_ok, failed = [], [], [], [], 0, 0, []
    while len(reach_s) < args.calls or len(contact_s) < args.calls:
        x, y = random_target()
        t0 = time.perf_counter()
        r = planner.reach(reach_request(x, y))
        elapsed = time.perf_counter() - t0
        if len(reach_s) < args.calls:
            reach_targets.append((x, y))
            reach_s.append(elapsed)
            reach_ok += r.success
        if not r.success:
            continue
        targets.append((x, y))
        if len(contact_s) >= args.calls:
            continue
        probe = planner.contact(ContactRequest(force=FORCE_MAX, from_last_reach=True))
        largest = FORCE_MAX if probe.success else probe.force
        if probe.status not in (probe.OK, probe.FORCE_UNATTAINABLE) or largest < FORCE_MIN:
            continue
        t0 = time.perf_counter()
        wanted = rng.uniform(FORCE_MIN, largest)
        c = planner.contact(ContactRequest(force=wanted, from_last_reach=True))
        contact_s.append(time.perf_counter() - t0)
        contact_ok += c.success
        if not c.success:
            failed.append('contact of %.9g N from (%.6g, %.6g) m: %s' % (wanted, x, y, c.message))
    summary('~reach (map seeds)', reach_s, reach_ok)
    summary('~contact', contact_s, contact_ok)
    for line in failed:
        print('  not served: ' + line)

    pid = planner.pid()
    rss0 = node_rss_kib(pid)
    for i in range(args.memory_calls):
        x, y = targets[i % len(targets)]
        kind = i % 3
        if kind == 0:
            planner.reach(reach_request(x, y))
        elif kind == 1:
            planner.contact(ContactRequest(force=0.2, from_last_reach=True))
        else:
            planner.predict(PredictRequest(field_strength=0.045, field_angle=3.14159))
    rss1 = node_rss_kib(pid)
    print('node RSS: %d KiB after the timed calls, %d KiB after %d more calls (%+d KiB)'
          % (rss0, rss1, args.memory_calls, rss1 - rss0))
    return reach_targets


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--calls', type=int, default=1000, help='timed reach and contact calls (default 1000)')
    parser.add_argument('--memory-calls', type=int, default=10000, help='calls between the RSS readings')
    parser.add_argument('--startups', type=int, default=5, help='fresh nodes whose first reach is timed (default 5)')
    parser.add_argument('--seed', type=int, default=1, help='seed of the random fields and forces')
    args = parser.parse_args()

    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port, ROS_HOSTNAME='localhost')
    os.environ.update(env)
    log = open(os.devnull, 'w')
    core = subprocess.Popen(['roscore', '-p', str(port)], stdin=subprocess.DEVNULL, stdout=log, stderr=log, env=env)
    planner = None
    try:
        wait_for('the ROS master', lambda: rosgraph.Master('/ros_bench').is_online(), 30)
        rospy.init_node('ros_bench', anonymous=True, disable_signals=True)
        startup(env, args.startups)
        startup(env, args.startups, ['workspace_map:=false'])
        planner = Planner(env)
        targets = with_map(planner, args)
        planner.stop()
        planner = Planner(env, ['workspace_map:=false'])
        seconds, ok = timed_reaches(planner, targets)
        summary('~reach (no map)', seconds, ok)
    finally:
        if planner is not None and planner.proc.poll() is None:
            planner.proc.send_signal(signal.SIGINT)
            planner.proc.wait(timeout=60)
        if core.poll() is None:
            core.send_signal(signal.SIGINT)
            core.wait(timeout=30)


if __name__ == '__main__':
    main()
