<launch>
  <!-- The field planner of a magnetic soft continuum robot, with its design and material from a design file. -->
  <arg name="design" default="$(find mscr_planner)/config/default.yaml"
       doc="design file (YAML: design, length, diameter, matrix_shear_modulus, particle_magnetization, elements,
            max_field, force_min, force_max, advance, shaft_*), e.g. one written by `mscr optimize`"/>
  <arg name="frame_id" default="mscr_base" doc="frame of the clamp: x along the clamped rod"/>
  <arg name="world_frame" default="world"
       doc="a frame of the navigation system; a static transform from it to frame_id is published (empty: none)"/>
  <arg name="xyz" default="0 0 0" doc="origin of frame_id in world_frame [m], 'X Y Z'"/>
  <arg name="rpy" default="0 0 0" doc="orientation of frame_id in world_frame [rad], 'ROLL PITCH YAW' (fixed axes)"/>
  <arg name="advance_min" default="" doc="sets ~advance_min [m] when given (default: the design's advance)"/>
  <arg name="advance_max" default="" doc="sets ~advance_max [m] when given (default: the design's advance)"/>
  <arg name="system_calibration" default=""
       doc="the navigation system's calibration file, e.g. the package's config/systems/eight_coils.yaml (its frame: ~system_frame, mns; world_frame:=mns places the clamp in it); empty: the ideal system"/>
  <arg name="system_limits" default="" doc="its limits file (empty: no limits)"/>
  <arg name="rviz" default="false" doc="also start rviz showing the centreline, the target, the field and the workspace"/>
  <arg name="workspace_map" default="true"
       doc="compute the workspace map at startup in the background (~workspace, ~workspace_markers, first guesses of ~reach)"/>
  <arg name="sim" default="false"
       doc="also start the simulated catheter mscr_sim (mscr_sim_node, docs/sim.md): it follows the planner's ~field_command and publishes its measured tip into the planner's ~tip_measurement"/>
  <arg name="sim_stiffness_scale" default="1.0" doc="the simulated catheter's EI over the design's"/>
  <arg name="sim_magnetization_scale" default="1.0" doc="the simulated catheter's A M over the design's"/>
  <arg name="sim_field_offset" default="0 0 0" doc="added to every commanded field by the simulator, 'X Y Z' [T] in frame_id"/>
  <arg name="sim_tip_noise" default="0.0" doc="sigma of the Gaussian noise on each coordinate of the simulated tip [m]"/>
  <arg name="sim_latency" default="0.0" doc="the simulated tip is published this long after the state it measures [s]"/>
  <arg name="sim_seed" default="0" doc="seed of the simulator's noise"/>

  <node name="mscr_planner" pkg="mscr_planner" type="mscr_planner_node" output="screen" required="true">
    <rosparam command="load" file="$(arg design)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <param name="workspace_map" type="bool" value="$(arg workspace_map)"/>
    <param if="$(eval advance_min != '')" name="advance_min" type="double" value="$(arg advance_min)"/>
    <param if="$(eval advance_max != '')" name="advance_max" type="double" value="$(arg advance_max)"/>
    <param if="$(eval system_calibration != '')" name="system_calibration" value="$(arg system_calibration)"/>
    <param if="$(eval system_limits != '')" name="system_limits" value="$(arg system_limits)"/>
  </node>

  <!-- The stand-in for the hardware: the same design, its own model parameters, wired to the planner. -->
  <node if="$(arg sim)" name="mscr_sim" pkg="mscr_planner" type="mscr_sim_node" output="screen" required="true">
    <rosparam command="load" file="$(arg design)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <param if="$(eval advance_min != '')" name="advance_min" type="double" value="$(arg advance_min)"/>
    <param if="$(eval advance_max != '')" name="advance_max" type="double" value="$(arg advance_max)"/>
    <param name="stiffness_scale" type="double" value="$(arg sim_stiffness_scale)"/>
    <param name="magnetization_scale" type="double" value="$(arg sim_magnetization_scale)"/>
    <param name="field_offset" type="str" value="$(arg sim_field_offset)"/>
    <param name="tip_noise" type="double" value="$(arg sim_tip_noise)"/>
    <param name="latency" type="double" value="$(arg sim_latency)"/>
    <param name="seed" type="int" value="$(arg sim_seed)"/>
    <!-- With a system of coils it feels the field their currents make at the clamp, as the planner publishes them. -->
    <param if="$(eval system_calibration != '')" name="system_calibration" value="$(arg system_calibration)"/>
    <remap from="~field_command" to="mscr_planner/field_command"/>
    <remap from="~coil_currents" to="mscr_planner/coil_currents"/>
    <remap from="~tip" to="mscr_planner/tip_measurement"/>
  </node>

  <node unless="$(eval world_frame == '')" name="world_transform" pkg="mscr_planner" type="world_transform.py"
        args="$(arg world_frame) $(arg frame_id) '$(arg xyz)' '$(arg rpy)'"/>

  <!-- rviz is optional (rviz:=true): it is not a dependency of the package, which runs without Qt and OGRE. -->
  <!-- catkin_lint: ignore_once launch_depend -->
  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(find mscr_planner)/rviz/mscr.rviz"/>
</launch>
