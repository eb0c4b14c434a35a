<?xml version="1.0"?>
<package format="3">
  <name>mscr_planner</name>
  <version>0.1.0</version>
  <description>
    Field planning for magnetic soft continuum robots: the hard-magnetic elastica with tip contact, the inverse
    problems behind reach and contact services, and the offline design optimizer.
  </description>
  <maintainer email="maintainers@mscr-planner.invalid">mscr_planner maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <!-- ~execute, the action that streams a trajectory -->
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <!-- /diagnostics: the uniform-field model's error with a navigation system -->
  <depend>diagnostic_msgs</depend>
  <!-- src/node/world_transform.py, which planner.launch starts to publish the world frame -->
  <exec_depend>rospy</exec_depend>
  <depend>gsl</depend>
  <!-- libyaml (Debian libyaml-dev): the navigation system's calibration and limits files -->
  <depend>yaml</depend>

  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
</package>
