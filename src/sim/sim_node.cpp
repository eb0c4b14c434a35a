#include "sim_node.h"

#include <algorithm>
#include <cmath>

#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Vector3Stamped.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include "converter.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_space.h"
#include "mscr_planner/SimSnap.h"
#include "system.h"

namespace mscr_sim
{

namespace
{

// One call for the whole namespace: the master answers with the mapping of every parameter below it (none: invalid).
XmlRpc::XmlRpcValue readValues(ros::NodeHandle& nh)
{
  XmlRpc::XmlRpcValue values;
  if (!nh.getParam(nh.getNamespace(), values)) values = XmlRpc::XmlRpcValue();
  return values;
}

// Commands waiting while one is followed: a second of a 100 Hz stream.
const uint32_t kCommandQueue = 100;
// [s] The longest wait for the clamp's transform in the system's frame.
const double kTransformTimeout = 0.2;

}  // namespace

SimNode::SimNode(ros::NodeHandle& private_nh)
    : nh_(private_nh),
      parameters_(checkSimParameters(readValues(nh_))),
      sim_(*parameters_.design.rod, parameters_.design.path, parameters_.design.params, parameters_.model,
           parameters_.design.advance_min, parameters_.design.advance_max, parameters_.design.design->max_field),
      noise_(parameters_.tip_noise, parameters_.seed),
      delay_(parameters_.latency)
{
  tip_pub_ = nh_.advertise<geometry_msgs::PointStamped>("tip", 10);
  centerline_pub_ = nh_.advertise<nav_msgs::Path>("centerline", 1);
  snap_pub_ = nh_.advertise<mscr_planner::SimSnap>("snap", 10, true);
  // The straight rod at the start has been there for as long as the tracker looks back.
  record(ros::Time::now().toSec() - parameters_.latency);
  advance_ = parameters_.design.advance_min;
  if (!parameters_.design.system_calibration.empty()) {
    try {
      system_ = mscr_planner::loadSystem(parameters_.design);
    } catch (const mscr_planner::ParameterError& e) {
      throw mscr_planner::ParameterError(forSim(e.what()));
    }
    tf_buffer_.reset(new tf2_ros::Buffer);
    tf_listener_.reset(new tf2_ros::TransformListener(*tf_buffer_));
    currents_sub_ = nh_.subscribe("coil_currents", kCommandQueue, &SimNode::serveCurrents, this);
  }
  command_sub_ = nh_.subscribe("field_command", kCommandQueue, &SimNode::serveCommand, this);
  timer_ = nh_.createTimer(ros::Duration(1.0 / parameters_.publish_rate), &SimNode::publishMeasurement, this);
  const SimModel& m = parameters_.model;
  const mscr_rod& rod = sim_.plainRod();
  ROS_INFO("mscr_sim: %zu voxels, K = %zu (%s scheme), stiffness x %g, magnetization x %g, field offset (%g, %g, %g) "
           "T, tip noise %g m, latency %g s, seed %lu, advances [%g, %g] m, tip at %g Hz in '%s' as tf frame '%s', "
           "the field %s",
           rod.n_voxels, rod.n_elements, mscr_scheme_name(rod.scheme), m.stiffness_scale, m.magnetization_scale,
           m.field_offset[0], m.field_offset[1], m.field_offset[2], parameters_.tip_noise, parameters_.latency,
           parameters_.seed, parameters_.design.advance_min, parameters_.design.advance_max, parameters_.publish_rate,
           parameters_.design.frame_id.c_str(), parameters_.tip_frame_id.c_str(),
           system_ ? ("of the coil currents of '" + std::string(mscr_system_name(system_.get())) + "' at the clamp in '" +
                      parameters_.design.system_frame + "'").c_str()
                   : "commanded");
}

void SimNode::record(double time)
{
  Sample s;
  for (int k = 0; k < 3; ++k)
    s.tip[k] = sim_.tip()[k];
  s.tip_angle = sim_.shape().tip_angle;
  s.azimuth = sim_.state().at.azimuth;
  std_msgs::Header header;
  header.frame_id = parameters_.design.frame_id;
  mscr_planner::centerlineToPath(sim_.rod(), sim_.shape(), s.azimuth, header, xyz_, s.centerline);
  delay_.push(time, s);
}

void SimNode::serveCommand(const mscr_planner::FieldCommand::ConstPtr& command)
{
  const std::string& frame = parameters_.design.frame_id;
  if (!command->header.frame_id.empty() && command->header.frame_id != frame) {
    ROS_WARN("mscr_sim: a field command in frame '%s' ignored: the simulator takes fields in the clamp's frame '%s'",
             command->header.frame_id.c_str(), frame.c_str());
    return;
  }
  if (system_) {
    // The coils make the field: a command moves the advance alone, at the field the last currents made.
    if (command->advance != advance_) carryOut(commanded_, command->advance);
    return;
  }
  const double field[3] = {command->field.x, command->field.y, command->field.z};
  carryOut(field, command->advance);
}

void SimNode::serveCurrents(const mscr_planner::CoilCurrents::ConstPtr& currents)
{
  const mscr_system* s = system_.get();
  const size_t n = mscr_system_coil_count(s);
  bool same = currents->coil_names.size() == n && currents->currents.size() == n;
  for (size_t k = 0; same && k < n; ++k)
    same = currents->coil_names[k] == mscr_system_coil_name(s, k);
  if (!same) {
    ROS_WARN("mscr_sim: coil currents ignored: they must name the %zu coils of '%s' in the calibration's order", n,
             mscr_system_name(s));
    return;
  }
  const std::string& frame = parameters_.design.frame_id;
  const std::string& system_frame = parameters_.design.system_frame;
  geometry_msgs::Vector3Stamped in_system, in_clamp;
  double clamp[3];
  try {
    const geometry_msgs::TransformStamped placed =
        tf_buffer_->lookupTransform(system_frame, frame, ros::Time(0), ros::Duration(kTransformTimeout));
    clamp[0] = placed.transform.translation.x;
    clamp[1] = placed.transform.translation.y;
    clamp[2] = placed.transform.translation.z;
    double b[3];
    mscr_system_field(s, clamp, currents->currents.data(), b, nullptr);
    in_system.vector = mscr_planner::vector3Msg(b);
    // Only the rotation turns a vector: the clamp's axes in the system's frame, inverted.
    geometry_msgs::TransformStamped back = tf_buffer_->lookupTransform(frame, system_frame, ros::Time(0));
    tf2::doTransform(in_system, in_clamp, back);
  } catch (const tf2::TransformException& e) {
    ROS_WARN("mscr_sim: coil currents ignored: no transform from '%s' to '%s': %s", frame.c_str(),
             system_frame.c_str(), e.what());
    return;
  }
  const double field[3] = {in_clamp.vector.x, in_clamp.vector.y, in_clamp.vector.z};
  carryOut(field, advance_);
}

void SimNode::carryOut(const double field[3], double advance)
{
  const std::string& frame = parameters_.design.frame_id;
  std::vector<SnapEvent> snaps;
  const std::string refused = sim_.command(field, advance, &snaps);
  if (refused.empty()) {
    for (int k = 0; k < 3; ++k)
      commanded_[k] = field[k];
    advance_ = advance;
  }
  const ros::Time applied = ros::Time::now();
  unsigned count = sim_.snapCount() - static_cast<unsigned>(snaps.size());
  for (const SnapEvent& e : snaps) {
    mscr_planner::SimSnap msg;
    msg.header.stamp = applied;
    msg.header.frame_id = frame;
    msg.kind = mscr_snap_kind_name(e.kind);
    msg.field = mscr_planner::vector3Msg(e.field_vector);
    msg.azimuth = e.at.azimuth;
    msg.advance = e.at.advance;
    msg.tip_before = mscr_planner::pointMsg(e.tip_before);
    msg.tip_angle_before = e.tip_angle_before;
    msg.tip_after = mscr_planner::pointMsg(e.tip_after);
    msg.tip_angle_after = e.tip_angle_after;
    msg.ramp_fallback = e.ramp_fallback;
    msg.count = ++count;
    snap_pub_.publish(msg);
    ROS_WARN("mscr_sim: the catheter snapped (%s) at the field (%g, %g, %g) T: its tip jumped from (%g, %g, %g) m to "
             "(%g, %g, %g) m%s",
             msg.kind.c_str(), e.field_vector[0], e.field_vector[1], e.field_vector[2], e.tip_before[0],
             e.tip_before[1], e.tip_before[2], e.tip_after[0], e.tip_after[1], e.tip_after[2],
             e.ramp_fallback ? " (no stable state found there: the field's ramp state taken)" : "");
  }
  if (!refused.empty()) ROS_WARN("mscr_sim: a field command not carried out: %s", refused.c_str());
  if (refused.empty() || !snaps.empty()) record(applied.toSec());
}

void SimNode::publishMeasurement(const ros::TimerEvent&)
{
  const ros::Time now = ros::Time::now();
  const Sample* s = delay_.due(now.toSec());
  if (!s) return;
  // Stamped when the measured state was seen: latency before it is published.
  const ros::Time seen(std::max(0.0, now.toSec() - parameters_.latency));
  double tip[3] = {s->tip[0], s->tip[1], s->tip[2]};
  noise_.add(tip);
  geometry_msgs::PointStamped measured;
  measured.header.stamp = seen;
  measured.header.frame_id = parameters_.design.frame_id;
  measured.point = mscr_planner::pointMsg(tip);
  tip_pub_.publish(measured);
  geometry_msgs::TransformStamped t;
  t.header = measured.header;
  t.child_frame_id = parameters_.tip_frame_id;
  t.transform.translation.x = tip[0];
  t.transform.translation.y = tip[1];
  t.transform.translation.z = tip[2];
  t.transform.rotation = mscr_planner::tangentQuaternion(s->tip_angle, s->azimuth);
  tf_.sendTransform(t);
  if (centerline_pub_.getNumSubscribers() > 0) {
    nav_msgs::Path path = s->centerline;
    path.header.stamp = seen;
    for (auto& pose : path.poses)
      pose.header.stamp = seen;
    centerline_pub_.publish(path);
  }
}

}  // namespace mscr_sim
