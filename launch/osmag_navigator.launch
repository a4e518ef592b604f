<!-- osmag_navigator: the move_base action served on the osmAG grid (docs/navigation.md).
       roslaunch osmag_llm osmag_navigator.launch                          # grid from osmag_map_server (osmag/map)
       roslaunch osmag_llm osmag_navigator.launch render_self:=true level:=1   # no map server: renders osmag_file
     The robot's tf tree map -> odom -> base_link and the static map -> osmag must exist (localization and the map
     server, or osmag_sim / osmag_kinematic_base in simulation). -->
<launch>
  <arg name="osmag_file" default="$(find osmag_llm)/maps/demo_building.osm"/>
  <arg name="level" default=""/>               <!-- '' = follow osmag/current_level -->
  <arg name="render_self" default="false"/>
  <arg name="action_server" default="true"/>   <!-- false when move_base serves the action -->
  <arg name="config_file" default="$(find osmag_llm)/config/osmag_navigator.yaml"/>
  <arg name="cmd_vel" default="cmd_vel"/>
  <arg name="output" default="screen"/>

  <node pkg="osmag_llm" type="osmag_navigator" name="osmag_navigator" output="$(arg output)">
    <rosparam command="load" file="$(arg config_file)"/>
    <param name="osmag_file" value="$(arg osmag_file)"/>
    <param name="level" type="str" value="$(arg level)"/>
    <param name="render_self" value="$(arg render_self)"/>
    <param name="action_server" value="$(arg action_server)"/>
    <param name="cmd_vel_topic" value="$(arg cmd_vel)"/>
  </node>
</launch>
