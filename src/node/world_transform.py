#!/usr/bin/python3
"""Publish one static transform from a parent frame (the world) to a child frame (the clamp's frame).

Debian's ROS packages ship the tf2_ros library but not its static_transform_publisher, so planner.launch starts this
instead. Usage: world_transform.py PARENT CHILD "X Y Z" "ROLL PITCH YAW" (metres; radians, fixed axes x, y, z:
R = Rz(yaw) Ry(pitch) Rx(roll), as tf does). The child's origin is at (X, Y, Z) in the parent."""
import math
import sys

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped


def numbers(text, what):
    values = text.split()
    try:
        out = [float(v) for v in values]
    except ValueError:
        out = []
    if len(out) != 3 or not all(math.isfinite(v) for v in out):
        sys.exit("world_transform: %s must be three finite numbers separated by spaces (got '%s')" % (what, text))
    return out


def quaternion(roll, pitch, yaw):
    """(x, y, z, w) of Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr = math.cos(0.5 * roll), math.sin(0.5 * roll)
    cp, sp = math.cos(0.5 * pitch), math.sin(0.5 * pitch)
    cy, sy = math.cos(0.5 * yaw), math.sin(0.5 * yaw)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def main():
    argv = rospy.myargv(sys.argv)
    if len(argv) != 5:
        sys.exit('usage: world_transform.py PARENT CHILD "X Y Z" "ROLL PITCH YAW"')
    parent, child = argv[1], argv[2]
    xyz, rpy = numbers(argv[3], "xyz"), numbers(argv[4], "rpy")
    if not parent or not child or parent == child:
        sys.exit("world_transform: the parent and child frames must be two different names (got '%s', '%s')" %
                 (parent, child))
    rospy.init_node("world_transform")
    t = TransformStamped()
    t.header.stamp = rospy.Time.now()
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = xyz
    q = quaternion(*rpy)
    t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w = q
    broadcaster = tf2_ros.StaticTransformBroadcaster()
    broadcaster.sendTransform(t)
    rospy.loginfo("world_transform: %s -> %s at (%g, %g, %g) m, rpy (%g, %g, %g) rad", parent, child, *(xyz + rpy))
    rospy.spin()


if __name__ == "__main__":
    main()
