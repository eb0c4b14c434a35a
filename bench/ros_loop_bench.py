#!/usr/bin/python3
"""The closed loop (~reach_target) on the simulator of a different catheter, through ROS on loopback.

Starts its own master (on a free port) and `roslaunch mscr_planner planner.launch workspace_map:=false sim:=true` with
the simulated catheter of the figures: EI x 1.2, A M x 0.9, a 1 mT field offset along y, 0.1 mm of tip noise, 20 ms
of latency. Then, for --targets seeded random reachable targets (the model's own tips at a field of 8 to 40 mT, at 0.3
to 2.6 rad from the axis, in a plane at any azimuth: the true catheter reaches them below 55 mT of the 80 mT allowed),
one after the other from where the last one ended, a ~reach_target goal of tolerance --tolerance and at most 5
corrections; with --reset (the default) each goal starts from the model as designed, so that its first move is the
open loop. Prints:
  - the open-loop error (the first move's) and the error after each correction (median, worst, over the targets that
    got that far; a target reached earlier keeps its last error),
  - the true error at the end (the simulator's own tip, without noise, from its ~centerline),
  - the goals' statuses and the corrections they took,
  - the time per correction: the node's planning and estimate update (feedback compute_time), and the wall time per
    move (planning, execution at the rate limits, the settled measurement).
Run it after scripts/build.sh, with the devel space sourced:
    source build/devel/setup.bash && python3 bench/ros_loop_bench.py [--targets 50] [--seed 1] [--no-reset] [--svg F]
With --svg F it also draws the measured error against the moves (each target a thin line, the median and the worst
bold, the tolerance dashed) into F, the README's figure (docs/loop_errors.svg).
"""
import argparse
import collections
import math
import random
import statistics
import sys
import time

import actionlib
import rospy
from mscr_planner.msg import ReachTargetAction, ReachTargetGoal, ReachTargetResult
from mscr_planner.srv import Predict
from nav_msgs.msg import Path
from ros_bench_common import launch_planner, own_master, stop

NODE = '/mscr_planner'
FRAME = 'mscr_base'
CORRECTIONS = 5
STATUS = {v: k for k, v in vars(ReachTargetResult).items() if k.isupper() and isinstance(v, int)}


def mm(values):
    return 'median %7.4f mm  worst %7.4f mm' % (1e3 * statistics.median(values), 1e3 * max(values))


def run(args):
    rng = random.Random(args.seed)
    client = actionlib.SimpleActionClient(NODE + '/reach_target', ReachTargetAction)
    if not client.wait_for_server(rospy.Duration(60)):
        sys.exit('ros_loop_bench: no ~reach_target')
    rospy.wait_for_service(NODE + '/predict', 60)
    predict = rospy.ServiceProxy(NODE + '/predict', Predict)
    truth = []
    rospy.Subscriber('/mscr_sim/centerline', Path, lambda m: truth.append(m.poses[-1].pose.position), queue_size=1)
    rows = []
    for i in range(args.targets):
        strength = rng.uniform(0.008, 0.040)
        angle = rng.uniform(0.3, 2.6)
        azimuth = rng.uniform(-math.pi, math.pi)
        p = predict(field_strength=strength, field_angle=angle, field_azimuth=azimuth, advance=0.0)
        if not p.success:
            print('target %d: the model has no tip at %g T, %g rad: %s' % (i, strength, angle, p.message))
            continue
        g = ReachTargetGoal()
        g.target.header.frame_id = FRAME
        g.target.point = p.tip
        g.tolerance = args.tolerance
        g.max_corrections = CORRECTIONS
        g.reset_estimate = args.reset
        feedback = []
        started = time.time()
        client.send_goal(g, feedback_cb=feedback.append)
        client.wait_for_result(rospy.Duration(120))
        wall = time.time() - started
        r = client.get_result()
        time.sleep(0.05)  # the last feedback may come after the result
        t = truth[-1] if truth else None
        true_error = math.sqrt((t.x - p.tip.x) ** 2 + (t.y - p.tip.y) ** 2 + (t.z - p.tip.z) ** 2) if t else math.nan
        rows.append((r, list(feedback), wall, true_error))
        print('target %2d: %-15s %d corrections, errors %s mm (true %.4f mm)' %
              (i, STATUS.get(r.status, r.status), r.corrections, ' '.join('%.4f' % (1e3 * e) for e in r.errors),
               1e3 * true_error))
        sys.stdout.flush()
    print()
    print('%d targets, tolerance %g mm, at most %d corrections, %s' %
          (len(rows), 1e3 * args.tolerance, CORRECTIONS,
           'each from the model as designed' if args.reset else 'the estimate kept from goal to goal'))
    measured = [r for r, _, _, _ in rows if r.errors]
    print('open loop (first move)         %s' % mm([r.errors[0] for r in measured]))
    for k in range(1, CORRECTIONS + 1):
        after = [r.errors[min(k, len(r.errors) - 1)] for r in measured]
        print('after correction %d             %s   (%d of %d still correcting)' %
              (k, mm(after), sum(1 for r in measured if len(r.errors) > k), len(measured)))
    true_errors = [e for _, _, _, e in rows if not math.isnan(e)]
    if true_errors:
        print('true error at the end           %s   (the simulator\'s tip without noise)' % mm(true_errors))
    statuses = collections.Counter(STATUS.get(r.status, r.status) for r, _, _, _ in rows)
    print('statuses: %s' % ', '.join('%s %d' % kv for kv in sorted(statuses.items())))
    reached = [r for r, _, _, _ in rows if r.status == ReachTargetResult.REACHED]
    if reached:
        print('corrections to reach: median %g, largest %d' %
              (statistics.median([r.corrections for r in reached]), max(r.corrections for r in reached)))
    compute = [f.compute_time for _, fb, _, _ in rows for f in fb if f.correction > 0]
    if compute:
        print('planning + estimate per correction: median %.2f ms, 90th %.2f ms, largest %.2f ms (n %d)' %
              (1e3 * statistics.median(compute), 1e3 * sorted(compute)[int(0.9 * len(compute))],
               1e3 * max(compute), len(compute)))
    moves = sum(len(r.errors) for r, _, _, _ in rows)
    if moves:
        print('wall time per move (planning, execution, measurement): mean %.3f s' %
              (sum(w for _, _, w, _ in rows) / moves))
    if args.svg:
        write_svg(args.svg, rows, args.tolerance)


def write_svg(path, rows, tolerance):
    """The measured error after each move, log scale: a thin line per target, the median and the worst over the
    targets bold (a target reached earlier keeps its last error), the tolerance dashed."""
    series = [[1e3 * e for e in r.errors] for r, _, _, _ in rows if r.errors]
    if not series:
        return
    moves = max(len(e) for e in series)
    padded = [e + [e[-1]] * (moves - len(e)) for e in series]
    lo, hi = -2.0, 1.0  # log10 of mm: 0.01 to 10 mm
    w, h, left, right, top, bottom = 560, 340, 60, 20, 20, 50

    def x(k):
        return left + (w - left - right) * k / max(1, moves - 1)

    def y(mm_value):
        v = min(max(math.log10(max(mm_value, 10 ** lo)), lo), hi)
        return top + (h - top - bottom) * (hi - v) / (hi - lo)

    def line(values, style):
        pts = ' '.join('%.1f,%.1f' % (x(k), y(v)) for k, v in enumerate(values))
        return '<polyline fill="none" %s points="%s"/>' % (style, pts)

    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="12">'
           % (w, h), '<rect width="100%" height="100%" fill="white"/>']
    for d in range(int(lo), int(hi) + 1):
        out.append('<line x1="%d" x2="%d" y1="%.1f" y2="%.1f" stroke="#ddd"/>' % (left, w - right, y(10 ** d), y(10 ** d)))
        out.append('<text x="%d" y="%.1f" text-anchor="end">%g mm</text>' % (left - 6, y(10 ** d) + 4, 10 ** d))
    for k in range(moves):
        out.append('<text x="%.1f" y="%d" text-anchor="middle">%s</text>' %
                   (x(k), h - bottom + 18, 'open loop' if k == 0 else str(k)))
    out.append('<text x="%d" y="%d" text-anchor="middle">corrections</text>' % ((left + w - right) // 2, h - 10))
    out.append(line([1e3 * tolerance] * moves, 'stroke="#c00" stroke-dasharray="6,4"'))
    for e in padded:
        out.append(line(e, 'stroke="#9ab" stroke-width="0.8"'))
    out.append(line([statistics.median(e[k] for e in padded) for k in range(moves)], 'stroke="#036" stroke-width="3"'))
    out.append(line([max(e[k] for e in padded) for k in range(moves)], 'stroke="#036" stroke-width="2" '
                    'stroke-dasharray="2,3"'))
    out.append('<text x="%d" y="%d">%d targets: median (bold), worst (dotted), tolerance %g mm (red)</text>' %
               (left + 10, top + 14, len(padded), 1e3 * tolerance))
    out.append('</svg>')
    with open(path, 'w') as f:
        f.write('\n'.join(out) + '\n')
    print('wrote %s' % path)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--targets', type=int, default=50, help='random targets (default 50)')
    parser.add_argument('--seed', type=int, default=1, help='seed of the targets (default 1)')
    parser.add_argument('--tolerance', type=float, default=1e-4, help='[m] the goals\' tolerance (default 1e-4)')
    parser.add_argument('--no-reset', dest='reset', action='store_false',
                        help='keep the estimate from goal to goal (default: each goal from the model as designed)')
    parser.add_argument('--svg', help='also draw the errors against the moves into this SVG file')
    args = parser.parse_args()
    with own_master('ros_loop_bench') as env:
        planner = launch_planner(env, 'workspace_map:=false', 'world_frame:=', 'sim:=true', 'sim_stiffness_scale:=1.2',
                                 'sim_magnetization_scale:=0.9', 'sim_field_offset:=0 0.001 0',
                                 'sim_tip_noise:=0.0001', 'sim_latency:=0.02', 'sim_seed:=%d' % args.seed)
        try:
            run(args)
        finally:
            stop(planner, 60)


if __name__ == '__main__':
    main()
