<!-- Monitoring of a search on the robot (docs/monitoring.md): search_monitor (text markers: query, answer,
     reasoning, step, node labels) and, with rviz:=true, rviz with rviz/fetch.rviz (the Fetch's model from
     robot_description).  Run it beside fetch_nav.launch, retrieval.launch, detection.launch and
     search_executive.launch (sim_demo.launch starts its own search_monitor):
       roslaunch osmag_llm monitor.launch map_file:=/path/building.osm rviz:=true -->
<launch>
  <arg name="map_file"/>
  <arg name="labels" default="current_room"/>      <!-- ~labels: current_room | all | none -->
  <arg name="rviz" default="false"/>
  <arg name="rviz_config" default="$(find osmag_llm)/rviz/fetch.rviz"/>
  <arg name="output" default="screen"/>

  <node pkg="osmag_llm" type="search_monitor" name="search_monitor" output="$(arg output)">
    <param name="osmag_file" value="$(arg map_file)"/>
    <param name="labels" value="$(arg labels)"/>
    <param name="robot_body" value="false"/>        <!-- the Fetch has its model (robot_description) -->
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
