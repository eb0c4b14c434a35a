// mscr_planner_node: field planning services for a magnetic soft continuum robot.
#include <exception>

#include <gsl/gsl_errno.h>
#include <ros/ros.h>

#include "planner_node.h"

namespace
{
const uint32_t kSpinnerThreads = 4;
}

int main(int argc, char** argv)
{
  ros::init(argc, argv, "mscr_planner");
  gsl_set_error_handler_off();  // the core reports GSL failures as statuses; GSL must not abort the node
  // Outlives the try block: destroying the last NodeHandle shuts ROS down, console output included.
  ros::NodeHandle private_nh("~");
  try {
    mscr_planner::PlannerNode node(private_nh);
    // Several threads, so that ~workspace and the master watch answer while a long solve runs; the solves share the
    // core objects under one mutex. The spinner joins its threads before the node is destroyed.
    ros::MultiThreadedSpinner spinner(kSpinnerThreads);
    spinner.spin();
  } catch (const std::exception& e) {  // a bad parameter (ParameterError) or no memory for the core objects
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
