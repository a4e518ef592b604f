<!-- The simulator alone (docs/simulator.md):
       roslaunch osmag_llm sim.launch
       roslaunch osmag_llm sim.launch world_file:=/path/to/world.yaml map_file:=/path/to/map.osm
     A kinematic robot on a semantic-osmAG map: cmd_vel -> odom + tf map -> odom -> base_link, a pan/tilt head
     (JointTrajectory on /head_controller/command -> /joint_states), head camera RGB + depth + camera_info, a
     planar laser (base_scan), and the visible_objects service (osmag_llm/VisibleObjects) from the world truth. -->
<launch>
  <arg name="world_file" default="$(find osmag_llm)/config/sim/worlds/demo_building.yaml"/>
  <arg name="map_file" default=""/>            <!-- '' = the world file's map -->
  <arg name="config_file" default="$(find osmag_llm)/config/sim/sim.yaml"/>
  <arg name="publish_map_to_osmag" default="true"/>  <!-- false when osmag_map_server publishes it -->
  <arg name="camera_rate" default="2.0"/>
  <arg name="output" default="screen"/>

  <node pkg="osmag_llm" type="osmag_sim" name="osmag_sim" output="$(arg output)" required="true">
    <rosparam command="load" file="$(arg config_file)"/>
    <param name="world_file" value="$(arg world_file)"/>
    <param name="osmag_file" value="$(arg map_file)"/>
    <param name="publish_map_to_osmag" value="$(arg publish_map_to_osmag)"/>
    <param name="camera/rate" value="$(arg camera_rate)"/>
  </node>
</launch>
