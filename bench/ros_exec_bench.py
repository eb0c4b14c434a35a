#!/usr/bin/python3
"""~execute's stream and its cancel, through ROS on loopback.

Starts its own master (on a free port) and `roslaunch mscr_planner planner.launch workspace_map:=false`, then:
  1. streaming: --runs times, the turn through the rod's axis (the commanded state 50 mT at 150 deg reported on
     ~field_state, ~plan to the tip of 50 mT at -150 deg, about 2.7 s) executed at ~command_rate (100 Hz); for every
     command received on ~field_command, the deviation of its interval from the period (its stamp, taken by the node
     when it publishes, against the one before) and of its stamp from its deadline on the stream's schedule (the
     first stamp plus k periods), and the same for the times the bench received them (loopback transport included):
     median, 99th percentile and largest;
  2. cancel: --cancels times, the same trajectory cancelled after a seeded random 0.3 to 1.5 s: from the cancel
     (the bench's clock just before it sends it) to the held command (the last one published) and to the last
     streamed command before it, and to the result.
Run it after scripts/build.sh, with the devel space sourced:
    source build/devel/setup.bash && python3 bench/ros_exec_bench.py [--runs 10] [--cancels 30] [--seed 1]
"""
import argparse
import math
import random
import statistics
import sys
import threading
import time

import actionlib
import rospy
from mscr_planner.msg import ExecuteFieldTrajectoryAction, ExecuteFieldTrajectoryGoal, FieldCommand
from mscr_planner.srv import Plan, PlanRequest
from ros_bench_common import launch_planner, own_master, stop, wait_for

NODE = '/mscr_planner'
RATE = 100.0  # [Hz] ~command_rate's default
PERIOD = 1.0 / RATE
FIELD = 0.05  # [T]
DEG = math.pi / 180.0
TIP_MINUS_150 = (-0.00878091, -0.0236442, 0.0)  # [m] the tip of 50 mT at -150 deg


def percentile(values, q):
    s = sorted(values)
    return s[min(len(s) - 1, int(q * len(s)))]


def summary(name, values_s):
    ms = [1e3 * v for v in values_s]
    print('%-58s n %5d  median %7.3f ms  p99 %7.3f ms  max %7.3f ms' %
          (name, len(ms), statistics.median(ms), percentile(ms, 0.99), max(ms)))


class Bench(object):
    def __init__(self):
        self.lock = threading.Lock()
        self.commands = []  # (received, message)
        self.command_sub = rospy.Subscriber(NODE + '/field_command', FieldCommand, self.take, queue_size=10000)
        self.states = []
        rospy.Subscriber(NODE + '/current_state', FieldCommand, self.take_state, queue_size=100)
        self.field_state = rospy.Publisher(NODE + '/field_state', FieldCommand, queue_size=1, latch=True)
        rospy.wait_for_service(NODE + '/plan', 60)
        self.plan_srv = rospy.ServiceProxy(NODE + '/plan', Plan, persistent=True)
        self.client = actionlib.SimpleActionClient(NODE + '/execute', ExecuteFieldTrajectoryAction)
        if not self.client.wait_for_server(rospy.Duration(60)):
            sys.exit('ros_exec_bench: ~execute never appeared')
        wait_for('the ~field_state subscription', lambda: self.field_state.get_num_connections() > 0, 30, 0.05)
        wait_for('~field_command', lambda: self.command_sub.get_num_connections() > 0, 30, 0.05)

    def take(self, m):
        received = time.time()
        with self.lock:
            self.commands.append((received, m))

    def take_state(self, m):
        with self.lock:
            self.states.append(m)

    def since(self, start):
        with self.lock:
            return [(r, m) for (r, m) in self.commands if r >= start]

    def trajectory(self):
        """The commanded state 50 mT at 150 deg, then ~plan's turn through the axis from it."""
        m = FieldCommand()
        m.field.x, m.field.y = FIELD * math.cos(150.0 * DEG), FIELD * math.sin(150.0 * DEG)
        m.strength, m.angle = FIELD, 150.0 * DEG
        with self.lock:
            self.states = []
        self.field_state.publish(m)
        wait_for('~current_state', lambda: any(abs(s.field.y - m.field.y) < 1e-12 and abs(s.field.x - m.field.x) < 1e-12
                                               for s in list(self.states)), 10, 0.005)
        r = PlanRequest()
        r.target.header.frame_id = 'mscr_base'
        r.target.point.x, r.target.point.y, r.target.point.z = TIP_MINUS_150
        r.fix_advance = True
        answer = self.plan_srv(r)
        if not answer.success:
            sys.exit('ros_exec_bench: ~plan failed: %s' % answer.message)
        return answer.trajectory


def streaming(bench, runs):
    intervals, schedule, received_intervals, received_schedule, miscounted = [], [], [], [], []
    for _ in range(runs):
        trajectory = bench.trajectory()
        start = time.time()
        goal = ExecuteFieldTrajectoryGoal()
        goal.trajectory = trajectory
        bench.client.send_goal(goal)
        bench.client.wait_for_result(rospy.Duration(30))
        result = bench.client.get_result()
        if result is None or result.error_code != result.SUCCESSFUL or not result.message.startswith('played'):
            sys.exit('ros_exec_bench: the execution failed: %s' % (result.message if result else 'no result'))
        time.sleep(0.1)
        got = bench.since(start)
        stamps = [m.header.stamp.to_sec() for (_, m) in got]
        received = [r for (r, _) in got]
        duration = trajectory.waypoints[-1].time_from_start.to_sec()
        # The regular ticks (the last command, at the end, falls off the period unless the end is on a tick).
        ticks = int(math.floor(duration * RATE)) + 1
        expected = ticks + (1 if (ticks - 1) / RATE < duration else 0)
        if len(got) != expected:
            miscounted.append(len(got) - expected)
            continue
        for series, deltas, offsets in ((stamps, intervals, schedule), (received, received_intervals,
                                                                      received_schedule)):
            for k in range(1, ticks):
                deltas.append(abs(series[k] - series[k - 1] - PERIOD))
                offsets.append(abs(series[k] - series[0] - k * PERIOD))
    if miscounted:
        print('runs whose command count was off (left out): %s' % miscounted)
    print('streaming at %g Hz: %d runs of %d commands (%.3g s)' % (RATE, runs, ticks, duration))
    summary('|interval - period|, node stamps', intervals)
    summary('|stamp - deadline| on the schedule, node stamps', schedule)
    summary('|interval - period|, received', received_intervals)
    summary('|received - deadline| on the schedule', received_schedule)
    within = sum(1 for d in intervals if d <= 0.002) / float(len(intervals))
    print('intervals within 2 ms of the period (node stamps): %.2f %%' % (100.0 * within))


def cancels(bench, count, rng):
    to_hold, to_last, to_result = [], [], []
    for _ in range(count):
        trajectory = bench.trajectory()
        start = time.time()
        goal = ExecuteFieldTrajectoryGoal()
        goal.trajectory = trajectory
        bench.client.send_goal(goal)
        time.sleep(rng.uniform(0.3, 1.5))
        cancelled = rospy.Time.now().to_sec()
        bench.client.cancel_goal()
        bench.client.wait_for_result(rospy.Duration(30))
        to_result.append(rospy.Time.now().to_sec() - cancelled)
        time.sleep(0.1)
        got = bench.since(start)
        held, last = got[-1][1], got[-2][1]
        to_hold.append(held.header.stamp.to_sec() - cancelled)
        to_last.append(last.header.stamp.to_sec() - cancelled)
    print('cancel: %d cancels' % count)
    summary('cancel to the held command (its stamp)', to_hold)
    summary('cancel to the last streamed command (negative: before)', to_last)
    summary('cancel to the result', to_result)
    print('held command within one period (%g ms) of the cancel: %d of %d' %
          (1e3 * PERIOD, sum(1 for d in to_hold if d <= PERIOD), count))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--runs', type=int, default=10, help='streamed trajectories (default 10)')
    parser.add_argument('--cancels', type=int, default=30, help='cancelled trajectories (default 30)')
    parser.add_argument('--seed', type=int, default=1, help='seed of the cancel times')
    args = parser.parse_args()
    with own_master('ros_exec_bench') as env:
        planner = launch_planner(env, 'workspace_map:=false')
        try:
            bench = Bench()
            streaming(bench, args.runs)
            cancels(bench, args.cancels, random.Random(args.seed))
        finally:
            stop(planner, 60)


if __name__ == '__main__':
    main()
