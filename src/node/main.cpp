// mscr_planner_node: field planning services for a magnetic soft continuum robot.
#include <exception>

#include <gsl/gsl_errno.h>
#include <ros/ros.h>

#include "planner_node.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "mscr_planner");
  gsl_set_error_handler_off();  // the core reports GSL failures as statuses; GSL must not abort the node
  // Outlives the try block: destroying the last NodeHandle shuts ROS down, console output included.
  ros::NodeHandle private_nh("~");
  try {
    mscr_planner::PlannerNode node(private_nh);
    ros::spin();
  } catch (const std::exception& e) {  // a bad parameter (ParameterError) or no memory for the core objects
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
