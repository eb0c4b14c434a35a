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
#include <visualization_msgs/Marker.h>

#include "mscr/mscr_state.h"
#include "mscr/mscr_workspace_map.h"
#include "mscr_planner/FieldCommand.h"

namespace mscr_planner
{

// [T] B = strength (cos angle, sin angle, 0): the planar field of the core as a 3-D vector in frame_id.
geometry_msgs::Vector3 fieldVector(double strength, double angle);

// [N] the contact force that the wall applies to the tip of a (pinned) state.
geometry_msgs::Vector3 contactForceVector(const mscr_state& state);

// [m] the tip of a state, in the bending plane z = 0.
geometry_msgs::Point tipPoint(const mscr_state& state);

// A rotation by angle [rad] about +z.
geometry_msgs::Quaternion yawQuaternion(double angle);

// The K + 1 centreline points of a state, from the clamp to the tip, as a Path in header's frame. Each pose's
// orientation is the tangent of the element that ends at that point (the clamp's +x for the first one, the tip angle
// for the last). xy is scratch of 2 (K + 1) doubles, kept by the caller so that no call allocates it.
void centerlineToPath(const mscr_state& state, double ds, const std_msgs::Header& header, std::vector<double>& xy,
                      nav_msgs::Path& path);

FieldCommand fieldCommand(const std_msgs::Header& header, double strength, double angle);

// A sphere of the given diameter [m] at a target point, for rviz.
visualization_msgs::Marker targetMarker(const std_msgs::Header& header, const geometry_msgs::Point& target,
                                        double diameter);

// An arrow from the clamp along the field, length [m] proportional to the field strength, for rviz.
visualization_msgs::Marker fieldMarker(const std_msgs::Header& header, double strength, double angle, double length);

// [m] a closed polygon of the core (first vertex repeated as the last) as a geometry_msgs Polygon, whose last point
// connects to the first: the repeated vertex is left out. No points for an empty polygon.
geometry_msgs::Polygon polygonMsg(const mscr_polygon& polygon);

// A closed outline as a LINE_STRIP in header's frame (the first point repeated at the end, so that the strip closes),
// line width [m], colour r, g, b in [0, 1], for rviz.
visualization_msgs::Marker outlineMarker(const std_msgs::Header& header, const mscr_polygon& polygon,
                                         const std::string& ns, int id, double width, float r, float g, float b);

}  // namespace mscr_planner

#endif  // MSCR_PLANNER_NODE_CONVERTER_H
