<!-- Navigation of the real Fetch on an osmAG map (docs/navigation.md). fetch_ros topics: /base_scan (laser),
     /head_camera/depth_downsample/points (depth cloud); frames map, odom, base_link (AMCL or any localization
     publishes map -> odom; osmag_map_server publishes the static map -> osmag from map_to_osmag).

       roslaunch osmag_llm fetch_nav.launch osmag_file:=/path/building.osm level:=2 map_to_osmag_yaw:=0.012
       roslaunch osmag_llm fetch_nav.launch ... use_move_base:=false    # without the navigation stack

     use_move_base:=true: move_base with the OsmagLayer costmap (config/fetch/costmap_global_osmag.yaml) and the
     osmag_llm/OsmagGlobalPlanner plugin (config/fetch/move_base_osmag.yaml); osmag_navigator runs alongside without
     the action server, for osmag/approach_pose and ~make_plan. use_move_base:=false: osmag_navigator serves
     move_base itself (pure pursuit, OctoMap overlay from the laser and the head camera).
     amcl:=true also starts fetch_navigation's AMCL on map_file (a map_server yaml). -->
<launch>
  <arg name="osmag_file"/>
  <arg name="level" default="1"/>
  <arg name="use_move_base" default="true"/>
  <arg name="fetch_depth_layer" default="true"/>  <!-- fetch_ros FetchDepthLayer in the global costmap -->
  <arg name="map_server" default="true"/>        <!-- osmag_map_server: osmag/map, osmag/current_level, tf -->
  <arg name="map_to_osmag_x" default="0.0"/>
  <arg name="map_to_osmag_y" default="0.0"/>
  <arg name="map_to_osmag_yaw" default="0.0"/>
  <arg name="map_to_osmag_scale" default="1.0"/>
  <arg name="amcl" default="false"/>
  <arg name="map_file" default=""/>              <!-- AMCL's map (map_server yaml), amcl:=true only -->
  <arg name="cloud_topic" default="/head_camera/depth_downsample/points"/>
  <arg name="scan_topic" default="/base_scan"/>
  <arg name="level_change_operator" default="true"/>   <!-- the operator's change_level action server -->
  <arg name="operator_timeout_s" default="600.0"/>

  <group if="$(arg amcl)">
    <node pkg="map_server" type="map_server" name="map_server" args="$(arg map_file)"/>
    <include file="$(find fetch_navigation)/launch/include/amcl.launch.xml"/>
  </group>

  <node if="$(arg map_server)" pkg="osmag_llm" type="osmag_map_server" name="osmag_map_server" output="screen">
    <param name="osmag_file" value="$(arg osmag_file)"/>
    <param name="level" type="str" value="$(arg level)"/>
    <rosparam subst_value="true" param="map_to_osmag">
      {x: $(arg map_to_osmag_x), y: $(arg map_to_osmag_y), yaw: $(arg map_to_osmag_yaw), scale: $(arg map_to_osmag_scale)}
    </rosparam>
  </node>

  <group if="$(arg use_move_base)">
    <node pkg="move_base" type="move_base" name="move_base" output="screen">
      <!-- fetch_navigation's local costmap and move_base settings (as its move_base.launch.xml), then ours -->
      <rosparam command="load" ns="local_costmap" file="$(find fetch_navigation)/config/costmap_common.yaml"/>
      <rosparam command="load" ns="local_costmap" file="$(find fetch_navigation)/config/fetch/costmap_common.yaml"/>
      <rosparam command="load" ns="local_costmap" file="$(find fetch_navigation)/config/costmap_local.yaml"/>
      <rosparam command="load" ns="local_costmap" file="$(find fetch_navigation)/config/fetch/costmap_local.yaml"/>
      <rosparam command="load" file="$(find fetch_navigation)/config/move_base.yaml"/>
      <rosparam command="load" file="$(find fetch_navigation)/config/fetch/move_base.yaml"/>
      <rosparam command="load" file="$(find osmag_llm)/config/fetch/move_base_osmag.yaml"/>
      <rosparam command="load" ns="global_costmap" file="$(find osmag_llm)/config/fetch/costmap_global_osmag.yaml"/>
      <!-- fetch_depth_layer:=true (default): fetch_ros's FetchDepthLayer (laser + head camera) instead of the
           stock ObstacleLayer of costmap_global_osmag.yaml -->
      <rosparam if="$(arg fetch_depth_layer)" ns="global_costmap" param="plugins">
        [{name: osmag, type: "osmag_llm::OsmagLayer"}, {name: obstacles, type: "costmap_2d::FetchDepthLayer"},
         {name: inflater, type: "costmap_2d::InflationLayer"}]
      </rosparam>
      <param name="OsmagGlobalPlanner/osmag_file" value="$(arg osmag_file)"/>
      <!-- the OsmagLayer follows osmag/current_level of osmag_map_server (costmap_global_osmag.yaml) -->
      <remap from="cmd_vel" to="/cmd_vel"/>
      <remap from="odom" to="/odom"/>
    </node>
  </group>

  <node pkg="osmag_llm" type="osmag_navigator" name="osmag_navigator" output="screen">
    <rosparam command="load" file="$(find osmag_llm)/config/osmag_navigator.yaml"/>
    <param name="osmag_file" value="$(arg osmag_file)"/>
    <param name="action_server" value="$(eval not arg('use_move_base'))"/>
    <rosparam subst_value="true" param="cloud_topics">[$(arg cloud_topic)]</rosparam>
    <rosparam subst_value="true" param="scan_topics">[$(arg scan_topic)]</rosparam>
    <!-- with move_base the navigator only answers services: no need to integrate the sensors -->
    <rosparam if="$(arg use_move_base)" param="cloud_topics">[]</rosparam>
    <rosparam if="$(arg use_move_base)" param="scan_topics">[]</rosparam>
  </node>

  <!-- the change_level action of multi-level goals (osmag_navigator, use_move_base:=false): the robot stops at the
       elevator and asks an operator (osmag/level_change_request, osmag/confirm_level_change; docs/navigation.md) -->
  <node if="$(arg level_change_operator)" pkg="osmag_llm" type="level_change_operator" name="level_change_operator"
        output="screen">
    <param name="osmag_file" value="$(arg osmag_file)"/>
    <param name="operator_timeout_s" value="$(arg operator_timeout_s)"/>
    <rosparam subst_value="true" param="map_to_osmag">
      {x: $(arg map_to_osmag_x), y: $(arg map_to_osmag_y), yaw: $(arg map_to_osmag_yaw)}
    </rosparam>
  </node>
</launch>
