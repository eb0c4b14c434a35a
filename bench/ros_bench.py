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
     guesses instead of the map's nearest sample);
  5. in space, on a node with a range of advances of 20 mm (advance_max:=0.02, workspace_map:=false) and a world
     frame rotated and translated against its own: ~reach to 1000 tips of ~predict at seeded random fields up to
     50 mT, azimuths and advances, each sent in the world frame (so that tf transforms it); reach to press with
     0.2 N to the same targets; and the node's memory before and after 10,000 further calls (3-D reach, reach to
     press, contact from it, predict in turn);
  6. field paths, on a node as in part 5 (advance_max:=0.02, workspace_map:=false, the world frame): ~plan round
     trips on auto, each from where the last one ended: the turn through the rod's axis (50 mT from 150 deg to the
     ramp state of 50 mT at -150 deg and back, alternately), then to tips of ~predict at seeded random fields up to
     50 mT, azimuths and advances, sent in the world frame; the statuses, and the node's memory before and after
     --memory-calls / 10 further plans.
Run it after scripts/build.sh, with the devel space sourced:
    source build/devel/setup.bash && python3 bench/ros_bench.py [--calls 1000] [--memory-calls 10000] [--startups 5]
        [--space-only] [--paths-only] [--path-calls 300] [--reach-only]
"""
import argparse
import math
import random
import sys
import time
import xmlrpc.client

import rosgraph
import rosnode
import rospy
from mscr_planner.msg import FieldCommand
from mscr_planner.srv import (Contact, ContactRequest, Plan, PlanRequest, Predict, PredictRequest, Reach, ReachRequest,
                              Workspace, WorkspaceRequest)
from ros_bench_common import launch_planner, own_master, stop, wait_for

NODE = '/mscr_planner'
MAX_FIELD = 0.08  # [T] the default design file's max_field; the targets are drawn below it
FORCE_MIN, FORCE_MAX = 0.1, 0.4  # [N] the default design file's band
STARTUP_TARGET = (0.0192, 0.0212)  # [m] the paper's step-1 target
MAP_TIMEOUT = 120.0  # [s] the map must be finished within this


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
        self.proc = launch_planner(env, *launch_args)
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
        # rosnode caches the URI by name: the node of an earlier launch had the same name.
        uri = rosnode.get_api_uri(self.master, NODE, skip_cache=True)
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
        stop(self.proc, 60)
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


# The world frame of part 5: mscr_base at WORLD_XYZ [m], turned by WORLD_RPY [rad] (fixed axes x, y, z) in it.
WORLD_FRAME = 'bench_world'
WORLD_XYZ = (0.01, -0.02, 0.03)
WORLD_RPY = (0.3, -0.2, 0.7)
ADVANCE_MAX = 0.02  # [m]


def to_world(p):
    """p [m] in mscr_base as a point of WORLD_FRAME: Rz(yaw) Ry(pitch) Rx(roll) p + t."""
    (cr, sr), (cp, sp), (cy, sy) = [(math.cos(a), math.sin(a)) for a in WORLD_RPY]
    rows = ((cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
            (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
            (-sp, cp * sr, cp * cr))
    return tuple(sum(r[j] * p[j] for j in range(3)) + t for r, t in zip(rows, WORLD_XYZ))


def in_space(env, args):
    """Part 5: 3-D reaches over 20 mm of advance with a tf transform, reach to press, and memory."""
    launch = ['advance_max:=%g' % ADVANCE_MAX, 'workspace_map:=false', 'world_frame:=' + WORLD_FRAME,
              'xyz:=%g %g %g' % WORLD_XYZ, 'rpy:=%g %g %g' % WORLD_RPY]
    planner = Planner(env, launch)
    try:
        measure_in_space(planner, args)
    finally:
        planner.stop()


def measure_in_space(planner, args):
    rng = random.Random(args.seed)
    targets = []
    while len(targets) < args.calls:
        p = planner.predict(PredictRequest(field_strength=rng.uniform(0.0, 0.05), field_angle=rng.uniform(-math.pi, math.pi),
                                           field_azimuth=rng.uniform(-math.pi, math.pi),
                                           advance=rng.uniform(0.0, ADVANCE_MAX)))
        if p.success and p.stable:
            targets.append(to_world((p.tip.x, p.tip.y, p.tip.z)))

    def request(target, press=0.0):
        r = ReachRequest(press_force=press)
        r.target.header.frame_id = WORLD_FRAME
        r.target.point.x, r.target.point.y, r.target.point.z = target
        return r

    # The first call waits for the listener to hear the static transform; it is not timed.
    first = planner.reach(request(targets[0]))
    if first.status == first.TRANSFORM_FAILED:
        time.sleep(1.0)
    reach_s, reach_ok, press_s, press_ok, unattainable, advanced = [], 0, [], 0, 0, 0
    for t in targets:
        t0 = time.perf_counter()
        r = planner.reach(request(t))
        reach_s.append(time.perf_counter() - t0)
        reach_ok += r.success
        advanced += r.success and r.advance > 0.0
    for t in targets:
        t0 = time.perf_counter()
        r = planner.reach(request(t, 0.2))
        press_s.append(time.perf_counter() - t0)
        press_ok += r.success
        unattainable += r.status == r.FORCE_UNATTAINABLE
    summary('~reach in space + tf', reach_s, reach_ok)
    print('  %d of the %d answers advance the catheter' % (advanced, reach_ok))
    summary('~reach to press 0.2 N', press_s, press_ok)
    print('  %d FORCE_UNATTAINABLE (reached, but no answer presses with 0.2 N within max_field)' % unattainable)

    pid = planner.pid()
    rss0 = node_rss_kib(pid)
    for i in range(args.memory_calls):
        t = targets[i % len(targets)]
        kind = i % 4
        if kind == 0:
            planner.reach(request(t))
        elif kind == 1:
            planner.reach(request(t, 0.2))
        elif kind == 2:
            planner.contact(ContactRequest(force=0.2, from_last_reach=True))
        else:
            planner.predict(PredictRequest(field_strength=0.03, field_angle=2.0, field_azimuth=0.5, advance=0.01))
    rss1 = node_rss_kib(pid)
    print('node RSS in space: %d KiB after the timed calls, %d KiB after %d more calls (%+d KiB)'
          % (rss0, rss1, args.memory_calls, rss1 - rss0))


def paths(env, args):
    """Part 6: ~plan round trips on auto through the axis and to random targets, with tf, and memory."""
    launch = ['advance_max:=%g' % ADVANCE_MAX, 'workspace_map:=false', 'world_frame:=' + WORLD_FRAME,
              'xyz:=%g %g %g' % WORLD_XYZ, 'rpy:=%g %g %g' % WORLD_RPY]
    planner = Planner(env, launch)
    plan = rospy.ServiceProxy(NODE + '/plan', Plan, persistent=True)
    try:
        measure_paths(planner, plan, args)
    finally:
        plan.close()
        planner.stop()


def measure_paths(planner, plan, args):
    rng = random.Random(args.seed)

    def request(target, frame=WORLD_FRAME):
        r = PlanRequest()
        r.target.header.frame_id = frame
        r.target.point.x, r.target.point.y, r.target.point.z = target
        return r

    # The start: 50 mT at 150 deg, as the field controller reports it; then the goals alternate across the axis.
    state = rospy.Publisher(NODE + '/field_state', FieldCommand, queue_size=1, latch=True)
    wait_for('the node to subscribe to ~field_state', lambda: state.get_num_connections() > 0, 30, poll=0.01)
    b = 0.05
    applied = FieldCommand(strength=b, angle=math.radians(150))
    applied.field.x, applied.field.y = b * math.cos(applied.angle), b * math.sin(applied.angle)
    state.publish(applied)
    time.sleep(0.5)
    ends = []
    for psi in (math.radians(-150), math.radians(150)):
        p = planner.predict(PredictRequest(field_strength=b, field_angle=psi))
        ends.append(to_world((p.tip.x, p.tip.y, p.tip.z)))
    # The first call waits for the listener to hear the static transform; it is not timed.
    first = plan(request(ends[0]))
    if first.status == first.TRANSFORM_FAILED:
        time.sleep(1.0)
    axis_s, axis_ok, routes = [], 0, {}
    for i in range(args.path_calls):
        t0 = time.perf_counter()
        r = plan(request(ends[(i + 1) % 2]))
        axis_s.append(time.perf_counter() - t0)
        axis_ok += r.success
        routes[r.route] = routes.get(r.route, 0) + 1
    summary('~plan through the axis', axis_s, axis_ok)
    print('  routes: %s' % ', '.join('%s %d' % kv for kv in sorted(routes.items())))

    targets = []
    while len(targets) < args.path_calls:
        p = planner.predict(PredictRequest(field_strength=rng.uniform(0.0, 0.05),
                                           field_angle=rng.uniform(-math.pi, math.pi),
                                           field_azimuth=rng.uniform(-math.pi, math.pi),
                                           advance=rng.uniform(0.0, ADVANCE_MAX)))
        if p.success and p.stable:
            targets.append(to_world((p.tip.x, p.tip.y, p.tip.z)))
    random_s, statuses, routes = [], {}, {}
    for t in targets:
        t0 = time.perf_counter()
        r = plan(request(t))
        random_s.append(time.perf_counter() - t0)
        statuses[r.status] = statuses.get(r.status, 0) + 1
        if r.success:
            routes[r.route] = routes.get(r.route, 0) + 1
    summary('~plan random + tf', random_s, statuses.get(0, 0))
    print('  statuses: %s; safe routes: %s' % (', '.join('%d: %d' % kv for kv in sorted(statuses.items())),
                                               ', '.join('%s %d' % kv for kv in sorted(routes.items()))))

    pid = planner.pid()
    rss0 = node_rss_kib(pid)
    extra = max(1, args.memory_calls // 10)
    for i in range(extra):
        plan(request(targets[i % len(targets)] if i % 2 else ends[i // 2 % 2]))
    rss1 = node_rss_kib(pid)
    print('node RSS with paths: %d KiB after the timed plans, %d KiB after %d more (%+d KiB)'
          % (rss0, rss1, extra, rss1 - rss0))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--calls', type=int, default=1000, help='timed reach and contact calls (default 1000)')
    parser.add_argument('--memory-calls', type=int, default=10000, help='calls between the RSS readings')
    parser.add_argument('--startups', type=int, default=5, help='fresh nodes whose first reach is timed (default 5)')
    parser.add_argument('--seed', type=int, default=1, help='seed of the random fields and forces')
    parser.add_argument('--space-only', action='store_true', help='part 5 only (in space)')
    parser.add_argument('--paths-only', action='store_true', help='part 6 only (field paths)')
    parser.add_argument('--path-calls', type=int, default=300, help='timed ~plan calls of each kind (default 300)')
    parser.add_argument('--reach-only', action='store_true', help='part 2 only (reach and contact with the map)')
    args = parser.parse_args()

    with own_master('ros_bench') as env:
        bench_all(env, args)


def bench_all(env, args):
    planner = None
    try:
        if args.space_only:
            in_space(env, args)
            return
        if args.paths_only:
            paths(env, args)
            return
        if args.reach_only:
            planner = Planner(env)
            with_map(planner, args)
            return
        startup(env, args.startups)
        startup(env, args.startups, ['workspace_map:=false'])
        planner = Planner(env)
        targets = with_map(planner, args)
        planner.stop()
        planner = Planner(env, ['workspace_map:=false'])
        seconds, ok = timed_reaches(planner, targets)
        summary('~reach (no map)', seconds, ok)
        planner.stop()
        planner = None
        in_space(env, args)
        paths(env, args)
    finally:
        if planner is not None:
            stop(planner.proc, 60)


if __name__ == '__main__':
    main()
