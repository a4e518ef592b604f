<!-- The whole search in simulation (docs/simulator.md, docs/executive.md):
       roslaunch osmag_llm sim_demo.launch                 # then: rosrun osmag_llm run_sim_demo - -no-launch
       roslaunch osmag_llm sim_demo.launch rviz:=true
     osmag_sim (world truth, robot, head, camera, visible_objects) + osmag_map_server + osmag_navigator (move_base)
     + retrieval_server (offline) + detection_server (ground-truth detector and verifier) + search_executive
     (find_object).  map_server:=false / navigator:=false leave those out (when they are not built; something
     else must then serve move_base).  scripts/run_sim_demo starts this headless and sends the queries. -->
<launch>
  <arg name="map_file" default="$(find osmag_llm)/maps/demo_building.osm"/>
  <arg name="world_file" default="$(find osmag_llm)/config/sim/worlds/demo_building.yaml"/>
  <arg name="map_server" default="true"/>
  <arg name="navigator" default="true"/>
  <arg name="rviz" default="false"/>
  <arg name="camera_rate" default="2.0"/>
  <arg name="level" default="1"/>
  <arg name="nav_max_vel" default="0.8"/>          <!-- m/s, osmag_navigator max_vel_x (its default: 0.5) -->
  <arg name="retrieval_backend" default="offline"/>
  <!-- search_executive ~skip_other_levels: false = other-level nodes through the elevator (change_level) -->
  <arg name="skip_other_levels" default="false"/>
  <arg name="retrieval_cache_dir" default=""/>     <!-- retrieval + sweep: '' = ~/.cache/osmag_llm; none = memory -->
  <arg name="output" default="screen"/>
  <arg name="monitor_labels" default="current_room"/>  <!-- search_monitor ~labels: current_room | all | none -->
  <!-- lifelong map (docs/executive.md, "Observations"): relative = under $ROS_HOME, never beside the maps -->
  <arg name="observations_file" default="osmag_llm/demo_building.observations.osm"/>
  <arg name="rviz_config" default="$(find osmag_llm)/rviz/osmag.rviz"/>

  <node pkg="osmag_llm" type="osmag_sim" name="osmag_sim" output="$(arg output)" required="true">
    <rosparam command="load" file="$(find osmag_llm)/config/sim/sim.yaml"/>
    <param name="world_file" value="$(arg world_file)"/>
    <param name="osmag_file" value="$(arg map_file)"/>
    <param name="level" value="$(arg level)"/>
    <param name="camera/rate" value="$(arg camera_rate)"/>
    <!-- map -> osmag: the map server publishes it when it runs (identity here: the sim's map frame is osmag's) -->
    <param name="publish_map_to_osmag" value="$(eval not arg('map_server'))"/>
    <rosparam param="map_to_osmag">{x: 0.0, y: 0.0, yaw: 0.0}</rosparam>
  </node>

  <node if="$(arg map_server)" pkg="osmag_llm" type="osmag_map_server" name="osmag_map_server"
        output="$(arg output)">
    <param name="osmag_file" value="$(arg map_file)"/>
    <param name="level" value="$(arg level)"/>
    <rosparam param="map_to_osmag">{x: 0.0, y: 0.0, yaw: 0.0}</rosparam>
  </node>

  <node if="$(arg navigator)" pkg="osmag_llm" type="osmag_navigator" name="osmag_navigator"
        output="$(arg output)">
    <rosparam command="load" file="$(find osmag_llm)/config/osmag_navigator.yaml"/>
    <param name="osmag_file" value="$(arg map_file)"/>
    <!-- with the map server: its grid and level; without: render the level here -->
    <param name="render_self" value="$(eval not arg('map_server'))"/>
    <param unless="$(arg map_server)" name="level" type="str" value="$(arg level)"/>
    <param name="max_vel_x" value="$(arg nav_max_vel)"/>
    <param name="max_rot_vel" value="1.2"/>
    <param name="observations_file" value="$(arg observations_file)"/>   <!-- follows osmag/map_version -->
    <rosparam param="cloud_topics">[]</rosparam>      <!-- the simulator has the laser (base_scan), no cloud -->
  </node>

  <node pkg="osmag_llm" type="retrieval_server" name="retrieval_server" output="$(arg output)" required="true">
    <rosparam command="load" file="$(find osmag_llm)/config/retrieval.yaml"/>
    <param name="osmag_file" value="$(arg map_file)"/>
    <param name="backend" value="$(arg retrieval_backend)"/>
    <param name="cache_dir" value="$(arg retrieval_cache_dir)"/>
    <param name="observations_file" value="$(arg observations_file)"/>
  </node>

  <node pkg="osmag_llm" type="detection_server" name="detection_server" output="$(arg output)" required="true">
    <rosparam command="load" file="$(find osmag_llm)/config/detection.yaml"/>
    <rosparam command="load" file="$(find osmag_llm)/config/sim/detection_sim.yaml"/>
  </node>

  <node pkg="osmag_llm" type="search_executive" name="search_executive" output="$(arg output)" required="true">
    <rosparam command="load" file="$(find osmag_llm)/config/executive.yaml"/>
    <param name="osmag_file" value="$(arg map_file)"/>
    <param name="observations_file" value="$(arg observations_file)"/>
    <param name="sweep_cache_dir" value="$(arg retrieval_cache_dir)"/>
    <param name="skip_other_levels" value="$(arg skip_other_levels)"/>
    <!-- without the map server nothing publishes osmag/current_level: the executive is told the level -->
    <param unless="$(arg map_server)" name="level" value="$(arg level)"/>
  </node>

  <!-- text markers of the search (query, answer, reasoning, step, labels) and the robot's body (docs/monitoring.md) -->
  <node pkg="osmag_llm" type="search_monitor" name="search_monitor" output="$(arg output)">
    <param name="osmag_file" value="$(arg map_file)"/>
    <param name="labels" value="$(arg monitor_labels)"/>
    <param name="robot_body" value="true"/>
    <param name="robot_radius" value="0.25"/>   <!-- config/sim/sim.yaml base/radius -->
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
