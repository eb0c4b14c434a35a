"""What the rostest nodes share beside the topic collector: the package's programs, the tool's JSON answers, and the
clamps placed by tf."""
import json
import math
import subprocess

import roslib.packages
import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped

PKG = 'mscr_planner'


def executable(name):
    """The path of the package's program `name`, as built."""
    found = roslib.packages.find_node(PKG, name)
    if not found:
        raise RuntimeError('%s not found: build the package first' % name)
    return found[0]


def joined(values):
    """Numbers as one value of a tool flag, 'x,y,z', each to its last digit."""
    return ','.join(repr(float(v)) for v in values)


def tool_json(path, flags, exits=(0,), timeout=120):
    """The answer of `mscr FLAGS --json` (the tool at path); AssertionError for an exit status not in exits."""
    run = subprocess.run([path] + list(flags) + ['--json'], stdin=subprocess.DEVNULL, capture_output=True, text=True,
                         timeout=timeout)
    if run.returncode not in exits:
        raise AssertionError('mscr %s: exit %d: %s %s' % (' '.join(flags), run.returncode, run.stdout, run.stderr))
    return json.loads(run.stdout)


def field_vector(strength, angle, azimuth=0.0):
    """[T] B = strength (cos angle, sin angle cos azimuth, sin angle sin azimuth) in the clamp's frame."""
    return (strength * math.cos(angle), strength * math.sin(angle) * math.cos(azimuth),
            strength * math.sin(angle) * math.sin(azimuth))


def quaternion(roll, pitch, yaw):
    """(x, y, z, w) of Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr = math.cos(0.5 * roll), math.sin(0.5 * roll)
    cp, sp = math.cos(0.5 * pitch), math.sin(0.5 * pitch)
    cy, sy = math.cos(0.5 * yaw), math.sin(0.5 * yaw)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def rotation(roll, pitch, yaw):
    """Rz(yaw) Ry(pitch) Rx(roll) as rows (a vector of the turned frame into the fixed one), written from the
    elementary rotations, not from the quaternion."""
    def mul(a, b):
        return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    c, s = math.cos, math.sin
    rx = [[1, 0, 0], [0, c(roll), -s(roll)], [0, s(roll), c(roll)]]
    ry = [[c(pitch), 0, s(pitch)], [0, 1, 0], [-s(pitch), 0, c(pitch)]]
    rz = [[c(yaw), -s(yaw), 0], [s(yaw), c(yaw), 0], [0, 0, 1]]
    return mul(rz, mul(ry, rx))


def transform(parent, child, xyz, q):
    """child placed in parent at xyz [m], turned by the quaternion q (x, y, z, w), stamped now."""
    t = TransformStamped()
    t.header.stamp = rospy.Time.now()
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = xyz
    t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w = q
    return t


def place_clamps(clamps, parent='mns'):
    """Each (node, xyz, rpy): the node's ~frame_id placed in parent, all in one latched /tf_static message (it holds
    only the last one sent). The broadcaster, which the caller keeps."""
    broadcaster = tf2_ros.StaticTransformBroadcaster()
    broadcaster.sendTransform([transform(parent, rospy.get_param(node + '/frame_id'), xyz, quaternion(*rpy))
                               for node, xyz, rpy in clamps])
    return broadcaster
