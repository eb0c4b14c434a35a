// mscr_sim_node: the simulated catheter and tip tracker, the package's stand-in for the hardware.
#include <exception>

#include <gsl/gsl_errno.h>
#include <ros/ros.h>

#include "sim_node.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "mscr_sim");
  gsl_set_error_handler_off();  // the core reports GSL failures as statuses; GSL must not abort the simulator
  ros::NodeHandle private_nh("~");  // outlives the try block: the last NodeHandle's end shuts ROS down
  try {
    mscr_sim::SimNode node(private_nh);
    ros::spin();  // one thread: commands are followed in the order they come, between the measurements
  } catch (const std::exception& e) {  // a bad parameter (ParameterError) or no memory
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
