#include "node_core.h"

#include <cmath>
#include <new>

#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include "converter.h"
#include "mscr_planner/FieldCommand.h"
#include "mscr_planner/Reach.h"

namespace mscr_planner
{

NodeCore::NodeCore(ros::NodeHandle& nh, Registry& registry, NodeParameters& p)
    : frame_id(p.frame_id),
      design(std::move(p.design)),
      rod(std::move(p.rod)),
      params(p.params),
      shaft(p.shaft),
      advance_min(p.advance_min),
      advance_max(p.advance_max),
      transform_timeout(p.transform_timeout),
      tracker(rod.get(), p.path, params, advance_min, advance_max, design->max_field),
      markers(nh, registry, frame_id, rod->length, design->max_field)
{
  mscr_reach_spec_default(&reach_spec);
  reach_spec.max_field = design->max_field;
  // The range was checked with the parameters: only memory can be missing.
  kit.reset(mscr_catheter_alloc(rod.get(), &shaft, advance_max));
  if (!kit || moveKit(advance_min) != MSCR_OK) throw std::bad_alloc();
  last_reach.state.reset(mscr_state_alloc(kit->rod->n_elements));
  if (!last_reach.state) throw std::bad_alloc();
  // The listener fills the buffer from its own thread, so that a request may wait for a transform.
  tf_listener_.reset(new tf2_ros::TransformListener(tf_buffer_));
  centerline_pub_ = registry.advertise<nav_msgs::Path>(nh, "centerline", 1, true);
  field_command_pub_ = registry.advertise<FieldCommand>(nh, "field_command", 1, true);
  current_state_pub = registry.advertise<FieldCommand>(nh, "current_state", 1, true);
  system.reset(new NavigationSystem(nh, registry, std::move(p.system), p.system_frame, frame_id, transform_timeout,
                                    tf_buffer_));
  // The status's name as diagnostic_updater writes it: the node's name without the leading '/', then the task.
  uniform_check.reset(new UniformCheck(nh, registry, *system, ros::this_node::getName().substr(1) + ": uniform field",
                                       *rod, shaft, advance_max, params, p.uniform_tolerance));
  if (!system->ideal() && !p.uniform_model) rod3.reset(new Reach3(*this));
}

std_msgs::Header NodeCore::header() const
{
  std_msgs::Header h;
  h.stamp = ros::Time::now();
  h.frame_id = frame_id;
  return h;
}

std::string NodeCore::checkAdvance(const char* what, double advance) const
{
  return mscr_planner::checkAdvance(what, advance, advance_min, advance_max);
}

mscr_status NodeCore::moveKit(double advance) { return mscr_catheter_set_advance(kit.get(), advance, nullptr, 0); }

std::string checkWhole(const char* field, const std::string& value)
{
  const size_t nul = value.find('\0');
  if (nul == std::string::npos) return "";
  return format("%s holds a NUL byte after '%s' (%zu bytes in all): a string is taken whole or refused", field,
                value.substr(0, nul).c_str(), value.size());
}

bool NodeCore::goalInFrame(const geometry_msgs::PointStamped& target, double press, bool fix_advance, double advance,
                           geometry_msgs::PointStamped* in_frame, uint8_t* status, std::string* why)
{
  *why = checkGoal(target, press, fix_advance, advance, status);
  if (!why->empty()) return false;
  *status = Reach::Response::TRANSFORM_FAILED;
  return targetInFrame(target, in_frame, why);
}

std::string NodeCore::checkGoal(const geometry_msgs::PointStamped& target, double press, bool fix_advance,
                                double advance, uint8_t* status) const
{
  *status = Reach::Response::INVALID_REQUEST;
  const geometry_msgs::Point& given = target.point;
  const std::string frame = checkWhole("target.header.frame_id", target.header.frame_id);
  if (!frame.empty()) return frame;
  if (!std::isfinite(given.x) || !std::isfinite(given.y) || !std::isfinite(given.z))
    return format("target must be finite (got %g, %g, %g m)", given.x, given.y, given.z);
  if (!std::isfinite(press) || press < 0.0)
    return format("press_force must be finite and not negative (got %g N; 0 means no press)", press);
  if (press > 0.0 && !(press >= design->force_min && press <= design->force_max)) {
    *status = Reach::Response::FORCE_OUT_OF_BAND;
    return format("press_force %g N is outside the safety band [%g, %g] N (perforation above, no lesion below; 0 "
                  "means no press)",
                  press, design->force_min, design->force_max);
  }
  if (fix_advance) return checkAdvance("advance", advance);
  return std::string();
}

bool NodeCore::targetInFrame(const geometry_msgs::PointStamped& target, geometry_msgs::PointStamped* out,
                             std::string* why)
{
  const std::string& frame = target.header.frame_id;
  if (frame.empty() || frame == frame_id) {
    *out = target;
    out->header.frame_id = frame_id;
    return true;
  }
  // tf2 waits for data at the stamp up to the timeout: a stamp farther ahead than that can never be had (a static
  // transform would be had at any stamp, which would hide a client's clock error). Compared in seconds: the
  // difference of two stamps may be outside what a ros::Duration holds (a stamp of 2^32 - 1 s).
  const double ahead = target.header.stamp.toSec() - ros::Time::now().toSec();
  if (!target.header.stamp.isZero() && ahead > transform_timeout) {
    *why = format("target is stamped %.6g s ahead of the node's clock, beyond ~transform_timeout %g s: no transform "
                  "from '%s' to '%s' can be had for it (stamp 0 means the latest)",
                  ahead, transform_timeout, frame.c_str(), frame_id.c_str());
    return false;
  }
  try {
    tf_buffer_.transform(target, *out, frame_id, ros::Duration(transform_timeout));
  } catch (const std::exception& e) {  // tf2's TransformException, or a time that ROS cannot represent
    std::string reason = e.what();
    for (char& c : reason)
      if (c == '\n') c = ' ';
    *why = format("no transform from '%s' to '%s' within ~transform_timeout %g s: %s", frame.c_str(),
                  frame_id.c_str(), transform_timeout, reason.c_str());
    return false;
  }
  const geometry_msgs::Point& p = out->point;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
    *why = format("the transform into '%s' gave a target that is not finite (%g, %g, %g m)", frame_id.c_str(), p.x,
                  p.y, p.z);
    return false;
  }
  return true;
}

void NodeCore::publishCenterline(const mscr_rod& rod, const mscr_state& state, double azimuth,
                                 const std_msgs::Header& header, nav_msgs::Path& path)
{
  centerlineToPath(rod, state, azimuth, header, scratch_xyz_, path);
  centerline_pub_.publish(path);
}

void NodeCore::publishCenterline3(const mscr_state3& state, const std_msgs::Header& header, nav_msgs::Path& path)
{
  centerline3ToPath(state, header, path);
  centerline_pub_.publish(path);
}

void NodeCore::publishField(const std_msgs::Header& header, double strength, double angle, double azimuth,
                            double advance, bool command, CoilCurrents* currents, const ClampPlacement* clamp)
{
  if (command) {
    if (stop_stream) stop_stream();
    field_command_pub_.publish(fieldCommand(header, strength, angle, azimuth, advance));
    if (currents) system->publish(header, *currents);
    if (currents && clamp) uniform_check->commanded(header, *clamp, *currents, advance);
  }
  markers.showField(header, strength, angle, azimuth);
}

void NodeCore::publishCommand(const FieldCommand& command, CoilCurrents* currents, const ClampPlacement* clamp)
{
  field_command_pub_.publish(command);
  if (currents) system->publish(command.header, *currents);
  if (currents && clamp) uniform_check->commanded(command.header, *clamp, *currents, command.advance);
}

bool NodeCore::fieldCurrents(const ClampPlacement& clamp, double strength, double angle, double azimuth,
                             CoilCurrents* currents, uint8_t* status, std::string* why, std::string* warning) const
{
  const geometry_msgs::Vector3 v = fieldVector(strength, angle, azimuth);
  const double b[3] = {v.x, v.y, v.z};
  return system->currents(clamp, b, currents, status, why, warning);
}

}  // namespace mscr_planner
