#include "converter.h"

#include <cmath>

namespace mscr_planner
{

geometry_msgs::Vector3 fieldVector(double strength, double angle)
{
  geometry_msgs::Vector3 v;
  v.x = strength * std::cos(angle);
  v.y = strength * std::sin(angle);
  v.z = 0.0;
  return v;
}

geometry_msgs::Vector3 contactForceVector(const mscr_state& state)
{
  geometry_msgs::Vector3 v;
  v.x = state.force_x;
  v.y = state.force_y;
  v.z = 0.0;
  return v;
}

geometry_msgs::Point tipPoint(const mscr_state& state)
{
  geometry_msgs::Point p;
  p.x = state.tip_x;
  p.y = state.tip_y;
  p.z = 0.0;
  return p;
}

geometry_msgs::Quaternion yawQuaternion(double angle)
{
  geometry_msgs::Quaternion q;
  q.x = 0.0;
  q.y = 0.0;
  q.z = std::sin(0.5 * angle);
  q.w = std::cos(0.5 * angle);
  return q;
}

void centerlineToPath(const mscr_state& state, double ds, const std_msgs::Header& header, std::vector<double>& xy,
                      nav_msgs::Path& path)
{
  const size_t points = state.n_elements + 1;
  xy.resize(2 * points);
  mscr_state_centerline(&state, ds, xy.data());
  path.header = header;
  path.poses.resize(points);
  for (size_t j = 0; j < points; ++j) {
    geometry_msgs::PoseStamped& pose = path.poses[j];
    pose.header = header;
    pose.pose.position.x = xy[2 * j];
    pose.pose.position.y = xy[2 * j + 1];
    pose.pose.position.z = 0.0;
    // Point j ends element j - 1 (0-based); the clamp holds the rod along +x.
    pose.pose.orientation = yawQuaternion(j == 0 ? 0.0 : state.theta[j - 1]);
  }
}

FieldCommand fieldCommand(const std_msgs::Header& header, double strength, double angle)
{
  FieldCommand command;
  command.header = header;
  command.field = fieldVector(strength, angle);
  command.strength = strength;
  command.angle = angle;
  return command;
}

visualization_msgs::Marker targetMarker(const std_msgs::Header& header, const geometry_msgs::Point& target,
                                        double diameter)
{
  visualization_msgs::Marker m;
  m.header = header;
  m.ns = "target";
  m.id = 0;
  m.type = visualization_msgs::Marker::SPHERE;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.position = target;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = diameter;
  m.color.r = 1.0f;
  m.color.g = 0.3f;
  m.color.b = 0.1f;
  m.color.a = 1.0f;
  return m;
}

visualization_msgs::Marker fieldMarker(const std_msgs::Header& header, double strength, double angle, double length)
{
  visualization_msgs::Marker m;
  m.header = header;
  m.ns = "field";
  m.id = 0;
  m.type = visualization_msgs::Marker::ARROW;
  m.action = strength > 0.0 ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;
  m.pose.orientation = yawQuaternion(angle);
  m.scale.x = length;         // shaft length [m]
  m.scale.y = 0.05 * length;  // shaft and head widths in proportion to the length
  m.scale.z = 0.1 * length;
  m.color.r = 0.2f;
  m.color.g = 0.5f;
  m.color.b = 1.0f;
  m.color.a = 0.8f;
  return m;
}

geometry_msgs::Polygon polygonMsg(const mscr_polygon& polygon)
{
  geometry_msgs::Polygon msg;
  if (polygon.n_points == 0) return msg;
  size_t n = polygon.n_points;
  const double* xy = polygon.xy;
  if (n > 1 && xy[0] == xy[2 * (n - 1)] && xy[1] == xy[2 * (n - 1) + 1]) --n;
  msg.points.resize(n);
  for (size_t i = 0; i < n; ++i) {
    msg.points[i].x = static_cast<float>(xy[2 * i]);
    msg.points[i].y = static_cast<float>(xy[2 * i + 1]);
    msg.points[i].z = 0.0f;
  }
  return msg;
}

visualization_msgs::Marker outlineMarker(const std_msgs::Header& header, const mscr_polygon& polygon,
                                         const std::string& ns, int id, double width, float r, float g, float b)
{
  visualization_msgs::Marker m;
  m.header = header;
  m.ns = ns;
  m.id = id;
  m.type = visualization_msgs::Marker::LINE_STRIP;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = width;
  m.color.r = r;
  m.color.g = g;
  m.color.b = b;
  m.color.a = 1.0f;
  m.points.resize(polygon.n_points);
  for (size_t i = 0; i < polygon.n_points; ++i) {
    m.points[i].x = polygon.xy[2 * i];
    m.points[i].y = polygon.xy[2 * i + 1];
    m.points[i].z = 0.0;
  }
  return m;
}

}  // namespace mscr_planner
