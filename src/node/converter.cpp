#include "converter.h"

#include <cmath>

#include "mscr/mscr_space.h"

namespace mscr_planner
{

namespace
{

template <class Message>
Message xyzMsg(const double v[3])
{
  Message out;
  out.x = v[0];
  out.y = v[1];
  out.z = v[2];
  return out;
}

}  // namespace

geometry_msgs::Vector3 vector3Msg(const double v[3]) { return xyzMsg<geometry_msgs::Vector3>(v); }

geometry_msgs::Point pointMsg(const double p[3]) { return xyzMsg<geometry_msgs::Point>(p); }

geometry_msgs::Vector3 fieldVector(double strength, double angle, double azimuth)
{
  double b[3];
  mscr_space_field_vector(strength, angle, azimuth, b);
  return vector3Msg(b);
}

geometry_msgs::Vector3 contactForceVector(const mscr_state& state, double azimuth)
{
  double f[3];
  mscr_space_from_plane(state.force_x, state.force_y, azimuth, f);
  return vector3Msg(f);
}

geometry_msgs::Quaternion tangentQuaternion(double theta, double azimuth)
{
  // q = q_x(azimuth) q_z(theta), written out; azimuth 0 gives the yaw quaternion exactly.
  const double cx = std::cos(0.5 * azimuth), sx = std::sin(0.5 * azimuth);
  const double cz = std::cos(0.5 * theta), sz = std::sin(0.5 * theta);
  geometry_msgs::Quaternion q;
  q.w = cx * cz;
  q.x = sx * cz;
  q.y = -sx * sz;
  q.z = cx * sz;
  return q;
}

void centerlineToPath(const mscr_rod& rod, const mscr_state& state, double azimuth, const std_msgs::Header& header,
                      std::vector<double>& xyz, nav_msgs::Path& path)
{
  const size_t points = mscr_space_centerline_points(&rod);
  // Points before the first element's end: the clamp, and the base of the magnetic portion behind a rigid shaft.
  const size_t lead = points - state.n_elements;
  xyz.resize(3 * points);
  mscr_space_centerline(&rod, &state, azimuth, xyz.data());
  path.header = header;
  path.poses.resize(points);
  for (size_t j = 0; j < points; ++j) {
    geometry_msgs::PoseStamped& pose = path.poses[j];
    pose.header = header;
    pose.pose.position.x = xyz[3 * j];
    pose.pose.position.y = xyz[3 * j + 1];
    pose.pose.position.z = xyz[3 * j + 2];
    // Point j ends element j - lead (0-based); the clamp holds the rod along +x.
    pose.pose.orientation = tangentQuaternion(j < lead ? 0.0 : state.theta[j - lead], azimuth);
  }
}

void centerline3ToPath(const mscr_state3& state, const std_msgs::Header& header, nav_msgs::Path& path)
{
  const size_t points = state.n_points;
  const size_t lead = points - state.n_elements;
  path.header = header;
  path.poses.resize(points);
  for (size_t j = 0; j < points; ++j) {
    geometry_msgs::PoseStamped& pose = path.poses[j];
    pose.header = header;
    pose.pose.position.x = state.point[3 * j];
    pose.pose.position.y = state.point[3 * j + 1];
    pose.pose.position.z = state.point[3 * j + 2];
    geometry_msgs::Quaternion& q = pose.pose.orientation;
    if (j < lead) {
      q.x = q.y = q.z = 0.0;
      q.w = 1.0;
      continue;
    }
    // The rotation matrix of element j - lead (row-major) as a unit quaternion, from its largest diagonal term.
    const double* r = state.rotation + 9 * (j - lead);
    const double trace = r[0] + r[4] + r[8];
    if (trace > 0.0) {
      const double s = 2.0 * std::sqrt(1.0 + trace);
      q.w = 0.25 * s;
      q.x = (r[7] - r[5]) / s;
      q.y = (r[2] - r[6]) / s;
      q.z = (r[3] - r[1]) / s;
    } else if (r[0] > r[4] && r[0] > r[8]) {
      const double s = 2.0 * std::sqrt(1.0 + r[0] - r[4] - r[8]);
      q.w = (r[7] - r[5]) / s;
      q.x = 0.25 * s;
      q.y = (r[1] + r[3]) / s;
      q.z = (r[2] + r[6]) / s;
    } else if (r[4] > r[8]) {
      const double s = 2.0 * std::sqrt(1.0 + r[4] - r[0] - r[8]);
      q.w = (r[2] - r[6]) / s;
      q.x = (r[1] + r[3]) / s;
      q.y = 0.25 * s;
      q.z = (r[5] + r[7]) / s;
    } else {
      const double s = 2.0 * std::sqrt(1.0 + r[8] - r[0] - r[4]);
      q.w = (r[3] - r[1]) / s;
      q.x = (r[2] + r[6]) / s;
      q.y = (r[5] + r[7]) / s;
      q.z = 0.25 * s;
    }
  }
}

FieldCommand fieldCommand(const std_msgs::Header& header, double strength, double angle, double azimuth,
                          double advance)
{
  FieldCommand command;
  command.header = header;
  command.field = fieldVector(strength, angle, azimuth);
  command.strength = strength;
  command.angle = angle;
  command.azimuth = azimuth;
  command.advance = advance;
  return command;
}

FieldTrajectory fieldTrajectory(const std_msgs::Header& header, const mscr_path_track& track)
{
  FieldTrajectory out;
  out.header = header;
  out.waypoints.resize(track.n_waypoints);
  for (size_t k = 0; k < track.n_waypoints; ++k) {
    const mscr_path_waypoint& w = track.waypoints[k];
    out.waypoints[k].time_from_start = ros::Duration(w.time);
    out.waypoints[k].field = vector3Msg(w.field_vector);
    out.waypoints[k].advance = w.at.advance;
    if (track.currents)
      out.waypoints[k].currents.assign(track.currents + k * track.n_coils, track.currents + (k + 1) * track.n_coils);
  }
  return out;
}

nav_msgs::Path tipTrack(const std_msgs::Header& header, const mscr_path_track& track)
{
  nav_msgs::Path out;
  out.header = header;
  out.poses.resize(track.n_waypoints);
  for (size_t k = 0; k < track.n_waypoints; ++k) {
    const mscr_path_waypoint& w = track.waypoints[k];
    geometry_msgs::PoseStamped& pose = out.poses[k];
    pose.header = header;
    pose.header.stamp = header.stamp + ros::Duration(w.time);
    pose.pose.position = pointMsg(w.tip);
    pose.pose.orientation = tangentQuaternion(w.tip_angle, w.at.azimuth);
  }
  return out;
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

}  // namespace mscr_planner
