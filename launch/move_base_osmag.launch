<!-- move_base on an osmAG map without map_server: osmag_map_server (level, doors, static tf map -> osmag) and
     move_base whose global costmap is the OsmagLayer + an obstacle layer + inflation
     (config/fetch/costmap_global_osmag.yaml by default).  Needs move_base, costmap_2d and the OsmagLayer plugin
     (built when costmap_2d is found).  docs/rendering.md.

       roslaunch osmag_llm move_base_osmag.launch osmag_file:=/path/building.osm level:=1 map_to_osmag_yaw:=0.012
       roslaunch osmag_llm move_base_osmag.launch ... global_costmap_config:=/path/my_costmap.yaml
       roslaunch osmag_llm move_base_osmag.launch ... base_global_planner:=osmag_llm/OsmagGlobalPlanner

     Works with the stock navigation stack: the global costmap's obstacle layer is costmap_2d::ObstacleLayer;
     fetch_depth_layer:=true makes it fetch_ros's costmap_2d::FetchDepthLayer (exists only with fetch_ros installed:
     without it move_base aborts with a pluginlib exception).  OsmagGlobalPlanner gets ~osmag_file and follows
     osmag/current_level (hierarchical planning); docs/navigation.md.

     The global planner is global_planner/GlobalPlanner as A* (use_dijkstra: false) with allow_unknown: false: no
     plan through cells the osmAG map leaves unknown (track_unknown_space: true in the costmap config).  The local
     costmap is a 4 m rolling window over the same scan.  start_move_base:=false only loads the parameters (the
     rostest starts move_base itself when it is installed). -->
<launch>
  <arg name="osmag_file"/>
  <arg name="level" default=""/>
  <arg name="map_server" default="true"/>
  <arg name="map_to_osmag_x" default="0.0"/>
  <arg name="map_to_osmag_y" default="0.0"/>
  <arg name="map_to_osmag_yaw" default="0.0"/>
  <arg name="map_to_osmag_scale" default="1.0"/>
  <arg name="global_costmap_config" default="$(find osmag_llm)/config/fetch/costmap_global_osmag.yaml"/>
  <arg name="base_global_planner" default="global_planner/GlobalPlanner"/>
  <arg name="scan_topic" default="base_scan"/>
  <arg name="odom_topic" default="odom"/>
  <arg name="cmd_vel_topic" default="cmd_vel"/>
  <arg name="robot_radius" default="0.30"/>
  <arg name="start_move_base" default="true"/>
  <arg name="fetch_depth_layer" default="false"/>

  <include if="$(arg map_server)" file="$(find osmag_llm)/launch/osmag_map_server.launch">
    <arg name="osmag_file" value="$(arg osmag_file)"/>
    <arg name="level" value="$(arg level)"/>
    <arg name="map_to_osmag_x" value="$(arg map_to_osmag_x)"/>
    <arg name="map_to_osmag_y" value="$(arg map_to_osmag_y)"/>
    <arg name="map_to_osmag_yaw" value="$(arg map_to_osmag_yaw)"/>
    <arg name="map_to_osmag_scale" value="$(arg map_to_osmag_scale)"/>
  </include>

  <group ns="move_base">
    <rosparam command="load" ns="global_costmap" file="$(arg global_costmap_config)"/>
    <rosparam if="$(arg fetch_depth_layer)" ns="global_costmap" param="plugins">
      [{name: osmag, type: "osmag_llm::OsmagLayer"}, {name: obstacles, type: "costmap_2d::FetchDepthLayer"},
       {name: inflater, type: "costmap_2d::InflationLayer"}]
    </rosparam>
    <rosparam subst_value="true">
      base_global_planner: $(arg base_global_planner)
      base_local_planner: base_local_planner/TrajectoryPlannerROS
      controller_frequency: 5.0
      planner_frequency: 0.0
      planner_patience: 5.0
      controller_patience: 10.0
      shutdown_costmaps: false
      recovery_behavior_enabled: false
      clearing_rotation_allowed: false
      GlobalPlanner:
        use_dijkstra: false       # A*
        use_grid_path: true
        allow_unknown: false      # never through unknown cells (outside the osmAG areas)
        default_tolerance: 0.0
        visualize_potential: false
      NavfnROS:
        allow_unknown: false
      OsmagGlobalPlanner:
        osmag_file: $(arg osmag_file)
        level_topic: osmag/current_level
        allow_unknown: false
      TrajectoryPlannerROS:
        holonomic_robot: false
        max_vel_x: 0.5
        min_vel_x: 0.1
        max_vel_theta: 1.0
        acc_lim_x: 1.0
        acc_lim_theta: 2.0
      local_costmap:
        global_frame: odom
        robot_base_frame: base_link
        update_frequency: 5.0
        publish_frequency: 2.0
        rolling_window: true
        width: 4.0
        height: 4.0
        resolution: 0.05
        robot_radius: $(arg robot_radius)
        plugins:
          - {name: obstacles, type: "costmap_2d::ObstacleLayer"}
          - {name: inflater, type: "costmap_2d::InflationLayer"}
        obstacles:
          observation_sources: scan
          scan: {data_type: LaserScan, topic: $(arg scan_topic), marking: true, clearing: true}
        inflater:
          inflation_radius: 0.6
    </rosparam>
  </group>

  <node if="$(arg start_move_base)" pkg="move_base" type="move_base" name="move_base" output="screen">
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
    <remap from="odom" to="$(arg odom_topic)"/>
  </node>
</launch>
