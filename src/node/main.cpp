// mscr_planner_node: field planning services for a magnetic soft continuum robot.
#include <exception>

#include <gsl/gsl_errno.h>
#include <ros/ros.h>

#include "planner_node.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "mscr_planner");
  gsl_set_error_handler_off();  // the core reports GSL failures as statuses; GSL must not abort the node
  try {
    mscr_planner::PlannerNode node(ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {  // a bad parameter (ParameterError) or no memory for the core objects
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
