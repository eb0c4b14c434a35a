// mscr_sim_node's ROS side: it reads and checks its parameters, takes the FieldCommands, moves the simulated
// catheter (SimCatheter) and publishes what a tip tracker would measure, late by ~latency and with ~tip_noise. It
// converts and calls; the simulation is sim_catheter.h's, the physics the core's.
#ifndef MSCR_PLANNER_SIM_SIM_NODE_H
#define MSCR_PLANNER_SIM_SIM_NODE_H

#include <memory>
#include <string>
#include <vector>

#include <geometry_msgs/PointStamped.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include "measurement.h"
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
  void publishMeasurement(const ros::TimerEvent& event);
  // The current state into the delay line, as of time.
  void record(const ros::Time& time);

  ros::NodeHandle nh_;
  SimParameters parameters_;
  SimCatheter sim_;
  TipNoise noise_;
  DelayLine<Sample> delay_;
  std::vector<double> xyz_;  // centreline scratch
  ros::Publisher tip_pub_, centerline_pub_, snap_pub_;
  ros::Subscriber command_sub_;
  ros::Timer timer_;
  tf2_ros::TransformBroadcaster tf_;
};

}  // namespace mscr_sim

#endif  // MSCR_PLANNER_SIM_SIM_NODE_H
