#!/usr/bin/python3
"""The node's promises over random requests through ROS (seeded): valid, invalid and boundary values for ~reach,
~contact, ~predict and ~workspace, in random order. After every response:
  - status OK if and only if success, and a non-empty message;
  - a successful ~contact was asked a force inside [force_min, force_max], and answers that force (1e-6 N) at a B2 no
    higher than max_field;
  - a successful ~reach or ~predict answers a field no higher than max_field, and a request whose field is above
    max_field (or NaN, infinite or negative) is never a success;
and over the whole run:
  - no message on ~field_command has a strength (or a field vector) above max_field, no more messages arrive than
    successful ~reach and ~contact calls were made, and the last one is the field of the last of them;
  - the node's resident memory (VmRSS from /proc) after the run is within RSS_SLACK_KIB of its value after a warm-up.

As a rostest (property.test) it makes a reduced number of requests; bench/ros_property_bench.py imports run() for
10,000 and reports its figures.
"""
import math
import random
import sys
import time
import unittest
import xmlrpc.client

import rosgraph
import rosnode
import rospy
from mscr_planner.msg import FieldCommand
from mscr_planner.srv import Contact, ContactRequest, Predict, PredictRequest, Reach, ReachRequest, Workspace

PKG = 'mscr_planner'
NODE = '/mscr_planner'
MAX_FIELD = 0.08  # [T] config/default.yaml
FORCE_MIN, FORCE_MAX = 0.1, 0.4  # [N] config/default.yaml
LENGTH = 0.03  # [m] config/default.yaml
FORCE_TOLERANCE = 1e-6  # [N] mscr_force locates B2 to 1e-9 N
RSS_SLACK_KIB = 1024  # the allocator may keep a page or two more; a leak per request grows without bound
TEST_REQUESTS = 1000
TEST_WARMUP = 100


def node_rss_kib(pid):
    with open('/proc/%d/status' % pid) as f:
        for line in f:
            if line.startswith('VmRSS:'):
                return int(line.split()[1])
    raise RuntimeError('no VmRSS for pid %d' % pid)


def node_pid(name):
    uri = rosnode.get_api_uri(rosgraph.Master('/node_properties'), name)
    return xmlrpc.client.ServerProxy(uri).getPid('/node_properties')[2]


class Requests:
    """Seeded random requests: half of them valid in every value, the others with each value drawn from its domain,
    its boundaries or outside it."""

    def __init__(self, seed):
        self.rng = random.Random(seed)
        self.tips = []  # tips of successful ~predict calls: reachable targets

    def pick(self, *choices):
        return self.rng.choice(choices)

    def field(self):
        r = self.rng.random()
        if r < 0.6:
            return self.rng.uniform(0.0, MAX_FIELD)
        if r < 0.85:
            return self.pick(0.0, MAX_FIELD, math.nextafter(MAX_FIELD, 0.0), math.nextafter(MAX_FIELD, 1.0),
                             MAX_FIELD * (1.0 + 1e-9), 1e-12, 5e-324)
        return self.pick(float('nan'), float('inf'), -float('inf'), -1e-9, -0.01, 1e300, -0.0)

    def angle(self):
        r = self.rng.random()
        if r < 0.7:
            return self.rng.uniform(-math.pi, math.pi)
        if r < 0.9:
            return self.pick(0.0, math.pi, -math.pi, 2.0 * math.pi, 100.0, math.nextafter(math.pi, 4.0))
        return self.pick(float('nan'), float('inf'), -float('inf'))

    def force(self):
        r = self.rng.random()
        if r < 0.6:
            return self.rng.uniform(FORCE_MIN, FORCE_MAX)
        if r < 0.85:
            return self.pick(FORCE_MIN, FORCE_MAX, math.nextafter(FORCE_MIN, 0.0), math.nextafter(FORCE_MAX, 1.0),
                             math.nextafter(FORCE_MIN, 1.0), math.nextafter(FORCE_MAX, 0.0), 0.0, -0.2, 1.0)
        return self.pick(float('nan'), float('inf'), -float('inf'))

    def valid(self):
        return self.rng.random() < 0.5

    def reach(self):
        request = ReachRequest()
        p = request.target.point
        if self.tips and self.valid():
            p.x, p.y = self.rng.choice(self.tips)
            return request
        if self.tips and self.rng.random() < 0.5:
            p.x, p.y = self.rng.choice(self.tips)
        else:
            p.x, p.y = self.rng.uniform(-LENGTH, LENGTH), self.rng.uniform(-LENGTH, LENGTH)
        r = self.rng.random()
        if r < 0.1:
            p.z = self.pick(1e-3, -1e-3, 1e-7, float('nan'))
        elif r < 0.15:
            p.x = self.pick(float('nan'), float('inf'), 2.0 * LENGTH, LENGTH)
            p.y = 0.0 if p.x == LENGTH else p.y
        request.target.header.frame_id = self.pick('', '', '', 'mscr_base', 'world')
        return request

    def contact(self):
        if self.valid():  # a step-1 field that leaves room to press, or the last reach
            return ContactRequest(force=self.rng.uniform(FORCE_MIN, FORCE_MAX), from_last_reach=self.valid(),
                                  field_strength=self.rng.uniform(0.0, 0.5 * MAX_FIELD),
                                  field_angle=self.rng.uniform(-math.pi, math.pi))
        return ContactRequest(force=self.force(), from_last_reach=self.rng.random() < 0.5,
                              field_strength=self.field(), field_angle=self.angle())

    def predict(self):
        if self.valid():
            return PredictRequest(field_strength=self.rng.uniform(0.0, MAX_FIELD),
                                  field_angle=self.rng.uniform(-math.pi, math.pi))
        return PredictRequest(field_strength=self.field(), field_angle=self.angle())


def field_ok(b):
    return math.isfinite(b) and 0.0 <= b <= MAX_FIELD


def run(count, seed=1, warmup=TEST_WARMUP, node=NODE, log=None):
    """Makes count requests (after warmup more, not checked for memory) and returns the figures; raises
    AssertionError naming the request when a promise is broken."""
    commands = []
    sub = rospy.Subscriber(node + '/field_command', FieldCommand, commands.append, queue_size=100000)
    services = {name: rospy.ServiceProxy(node + '/' + name, kind, persistent=True)
                for name, kind in (('reach', Reach), ('contact', Contact), ('predict', Predict),
                                   ('workspace', Workspace))}
    for name in services:
        rospy.wait_for_service(node + '/' + name, timeout=60)
    # The map's memory must be in place before the first reading.
    deadline = time.time() + 120.0
    while services['workspace']().status == Workspace._response_class.NOT_READY:
        assert time.time() < deadline, 'the workspace map was not finished within 120 s'
        time.sleep(0.1)
    pid = node_pid(node)
    time.sleep(0.5)  # a message latched before this run arrives first
    before = len(commands)
    requests = Requests(seed)
    tally = {name: [0, 0] for name in services}  # calls, successes
    last_field = None
    published = 0
    rss_after_warmup = None
    start = time.time()
    for i in range(warmup + count):
        if i == warmup:
            rss_after_warmup = node_rss_kib(pid)
        name = requests.pick('reach', 'contact', 'predict', 'predict', 'reach', 'contact', 'workspace')
        request = getattr(requests, name)() if name != 'workspace' else None
        response = services[name]() if request is None else services[name](request)
        what = '~%s #%d %s -> %s' % (name, i, request, response.message)
        assert (response.status == 0) == response.success, 'status and success disagree: ' + what
        assert response.message, 'no message: ' + what
        tally[name][0] += 1
        tally[name][1] += response.success
        if not response.success:
            continue
        if name == 'contact':
            assert FORCE_MIN <= request.force <= FORCE_MAX, 'success outside the force band: ' + what
            assert abs(response.force - request.force) <= FORCE_TOLERANCE, 'another force: ' + what
            assert field_ok(response.field_strength), 'B2 above max_field: ' + what
            if not request.from_last_reach:
                assert field_ok(request.field_strength), 'success from a bad step-1 field: ' + what
            last_field = response.field_strength
            published += 1
        elif name == 'reach':
            assert field_ok(response.field_strength), 'field above max_field: ' + what
            last_field = response.field_strength
            published += 1
        elif name == 'predict':
            assert field_ok(request.field_strength), 'success at a bad field: ' + what
            requests.tips.append((response.tip.x, response.tip.y))
    elapsed = time.time() - start
    rss_end = node_rss_kib(pid)
    deadline = time.time() + 5.0
    while published and (not commands or commands[-1].strength != last_field) and time.time() < deadline:
        time.sleep(0.05)  # the last field command may still be on its way
    sub.unregister()
    for proxy in services.values():
        proxy.close()
    for c in commands:
        assert field_ok(c.strength), 'a field command above max_field: %s' % c
        magnitude = math.sqrt(c.field.x ** 2 + c.field.y ** 2 + c.field.z ** 2)
        assert magnitude <= MAX_FIELD * (1.0 + 1e-12) and abs(magnitude - c.strength) <= 1e-12 * MAX_FIELD, c
    assert len(commands) - before <= published, '%d field commands for %d successful calls' % (
        len(commands) - before, published)
    if published:
        assert commands and commands[-1].strength == last_field, 'the last field command is not the last answer'
    figures = {'requests': warmup + count, 'seconds': elapsed, 'tally': tally, 'field_commands': len(commands) - before,
               'published': published, 'rss_after_warmup_kib': rss_after_warmup, 'rss_end_kib': rss_end}
    if log:
        log('%d requests in %.1f s (%.2f ms each); successes: %s; %d field commands received of %d published, none '
            'above %g T; node RSS %d KiB after %d requests, %d KiB at the end (%+d KiB)'
            % (figures['requests'], elapsed, 1e3 * elapsed / figures['requests'],
               ', '.join('%s %d/%d' % (k, v[1], v[0]) for k, v in sorted(tally.items())), len(commands) - before,
               published,
               MAX_FIELD, rss_after_warmup, warmup, rss_end, rss_end - rss_after_warmup))
    assert rss_end - rss_after_warmup <= RSS_SLACK_KIB, 'the node grew by %d KiB' % (rss_end - rss_after_warmup)
    return figures


class NodeProperties(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node('node_properties', anonymous=True)

    def test_random_requests_keep_the_promises(self):
        for seed in (1, 2):
            run(TEST_REQUESTS // 2, seed=seed, warmup=TEST_WARMUP // 2 if seed == 1 else 0, log=print)


if __name__ == '__main__':
    import rostest
    rostest.rosrun(PKG, 'node_properties', NodeProperties, sys.argv)
