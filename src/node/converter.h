// The one place where core structs meet ROS messages. Pure conversions: no physics, no state, no parameters.
#ifndef MSCR_PLANNER_NODE_CONVERTER_H
#define MSCR_PLANNER_NODE_CONVERTER_H

#include <string>
#include <vector>

#include <geometry_msgs/Point.h>
#include <geometry_msgs/Polygon.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/Vector3.h>
#include <nav_msgs/Path.h>
#include <std_msgs/Header.h>

#include "mscr/mscr_path.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_rod3.h"
#include "mscr/mscr_state.h"
#include "mscr/mscr_workspace_map.h"
#include "mscr_planner/FieldCommand.h"
#include "mscr_planner/FieldTrajectory.h"

namespace mscr_planner
{

// The message of a core 3-vector (x, y, z), in the units it has.
geometry_msgs::Vector3 vector3Msg(const double v[3]);
geometry_msgs::Point pointMsg(const double p[3]);

// [T] B = strength (cos angle, sin angle cos azimuth, sin angle sin azimuth) in frame_id (mscr_space_field_vector).
geometry_msgs::Vector3 fieldVector(double strength, double angle, double azimuth);

// [N] the contact force that the wall applies to the tip of a (pinned) state, rotated into the bending plane of
// azimuth [rad].
geometry_msgs::Vector3 contactForceVector(const mscr_state& state, double azimuth);

// The orientation of a centreline point whose tangent makes the angle theta [rad] with +x in the bending plane of
// azimuth [rad]: a rotation by azimuth about +x, then by theta about the rotated +z (for azimuth 0, a yaw by theta).
geometry_msgs::Quaternion tangentQuaternion(double theta, double azimuth);

// The centreline of a state of rod (mscr_space_centerline: from the clamp through the shaft to the tip) in the bending
// plane of azimuth [rad], as a Path in header's frame. Each pose's orientation is the tangent of the element that ends
// at that point (the clamp's +x for the clamp and for the base of a rigid shaft's magnetic portion). xyz is scratch
// kept by the caller, resized here.
void centerlineToPath(const mscr_rod& rod, const mscr_state& state, double azimuth, const std_msgs::Header& header,
                      std::vector<double>& xyz, nav_msgs::Path& path);

// The centreline of a 3-D state (mscr_rod3.h: the clamp, the base of a rigid shaft's magnetic portion when advanced,
// then the end of every element) as a Path in header's frame. Each pose's orientation is the rotation of the element
// that ends at that point (the clamp's axes for the clamp and for the base of the magnetic portion).
void centerline3ToPath(const mscr_state3& state, const std_msgs::Header& header, nav_msgs::Path& path);

FieldCommand fieldCommand(const std_msgs::Header& header, double strength, double angle, double azimuth,
                          double advance);

// The waypoints of a track as a FieldTrajectory in header's frame: time_from_start, field vector [T], advance [m].
FieldTrajectory fieldTrajectory(const std_msgs::Header& header, const mscr_path_track& track);

// The tip at each waypoint of a track as a Path in header's frame, each pose stamped header.stamp + its time and
// oriented along the tip's tangent (in the waypoint's bending plane).
nav_msgs::Path tipTrack(const std_msgs::Header& header, const mscr_path_track& track);

// [m] a closed polygon of the core (first vertex repeated as the last) as a geometry_msgs Polygon, whose last point
// connects to the first: the repeated vertex is left out. No points for an empty polygon.
geometry_msgs::Polygon polygonMsg(const mscr_polygon& polygon);

}  // namespace mscr_planner

#endif  // MSCR_PLANNER_NODE_CONVERTER_H
