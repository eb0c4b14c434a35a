<launch>
  <!-- The field planner of a magnetic soft continuum robot, with its design and material from a design file. -->
  <arg name="design" default="$(find mscr_planner)/config/default.yaml"
       doc="design file (YAML: design, length, diameter, matrix_shear_modulus, particle_magnetization, elements,
            max_field, force_min, force_max), e.g. one written by `mscr optimize`"/>
  <arg name="frame_id" default="mscr_base" doc="frame of the clamp: x along the clamped rod, bending in the x-y plane"/>
  <arg name="rviz" default="false" doc="also start rviz showing the centreline, the target, the field and the workspace map"/>
  <arg name="workspace_map" default="true"
       doc="compute the workspace map at startup in the background (~workspace, ~workspace_markers, first guesses of ~reach)"/>

  <node name="mscr_planner" pkg="mscr_planner" type="mscr_planner_node" output="screen" required="true">
    <rosparam command="load" file="$(arg design)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <param name="workspace_map" type="bool" value="$(arg workspace_map)"/>
  </node>

  <!-- rviz is optional (rviz:=true): it is not a dependency of the package, which runs without Qt and OGRE. -->
  <!-- catkin_lint: ignore_once launch_depend -->
  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(find mscr_planner)/rviz/mscr.rviz"/>
</launch>
