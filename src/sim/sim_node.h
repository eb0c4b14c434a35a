// mscr_sim_node's ROS side: it reads and checks its parameters, takes the FieldCommands (or, with a navigation
// system's calibration, the coil currents, whose field at the clamp the core's forward model gives), moves the
// simulated catheter (SimCatheter) and publishes what a tip tracker would measure, late by ~latency and with
// ~tip_noise. It converts and calls; the simulation is sim_catheter.h's, the physics the core's.
#ifndef MSCR_PLANNER_SIM_SIM_NODE_H
#define MSCR_PLANNER_SIM_SIM_NODE_H

#include <memory>
#include <string>
#include <vector>

#include <geometry_msgs/PointStamped.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include "measurement.h"
#include "mscr/mscr_system.h"
#include "mscr_planner/CoilCurrents.h"
#include "mscr_planner/FieldCommand.h"
#include "sim_catheter.h"
#include "sim_parameters.h"

namespace mscr_sim
{

class SimNode
{
public:
  // Throws mscr_planner::ParameterError for a bad parameter (its one line), std::bad_alloc without memory.
  explicit SimNode(ros::NodeHandle& private_nh);

private:
  // A state of the catheter as the tracker will see it: its tip, orientation and centreline (no noise yet).
  struct Sample {
    double tip[3];
    double tip_angle;  // [rad] in the plane of azimuth
    double azimuth;    // [rad]
    nav_msgs::Path centerline;
  };
  void serveCommand(const mscr_planner::FieldCommand::ConstPtr& command);
  // With a system of coils: the field their currents make at the clamp, placed by tf, turned into ~frame_id.
  void serveCurrents(const mscr_planner::CoilCurrents::ConstPtr& currents);
  // Move the catheter to the commanded field [T] (in ~frame_id) at advance [m], publish its snaps, record the state.
  void carryOut(const double field[3], double advance);
  void publishMeasurement(const ros::TimerEvent& event);
  // The current state into the delay line, as of time [s] (ROS time).
  void record(double time);

  ros::NodeHandle nh_;
  SimParameters parameters_;
  SimCatheter sim_;
  TipNoise noise_;
  DelayLine<Sample> delay_;
  std::vector<double> xyz_;  // centreline scratch
  ros::Publisher tip_pub_, centerline_pub_, snap_pub_;
  ros::Subscriber command_sub_, currents_sub_;
  mscr_planner::SystemPtr system_;  // the coils of ~system_calibration; null without one (the field commanded)
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  double commanded_[3] = {0.0, 0.0, 0.0};  // [T] the last field commanded (before the offset)
  double advance_ = 0.0;                   // [m] the last advance commanded
  ros::Timer timer_;
  tf2_ros::TransformBroadcaster tf_;
};

}  // namespace mscr_sim

#endif  // MSCR_PLANNER_SIM_SIM_NODE_H
