# move_base of navigator_move_base.test: OsmagGlobalPlanner on a global costmap (static layer on the grid that
# osmag_navigator renders + inflation), base_local_planner with an empty rolling local costmap.
base_global_planner: osmag_llm/OsmagGlobalPlanner
base_local_planner: base_local_planner/TrajectoryPlannerROS
controller_frequency: 10.0
planner_frequency: 0.0
planner_patience: 5.0
controller_patience: 15.0
recovery_behavior_enabled: false
clearing_rotation_allowed: false
oscillation_timeout: 0.0

OsmagGlobalPlanner:
  allow_unknown: false
  shortcut: true
  snap_radius: 0.5

global_costmap:
  global_frame: osmag
  robot_base_frame: base_link
  update_frequency: 2.0
  publish_frequency: 1.0
  transform_tolerance: 0.5
  robot_radius: 0.3
  track_unknown_space: true
  plugins:
    - {name: static_layer, type: "costmap_2d::StaticLayer"}
    - {name: inflation_layer, type: "costmap_2d::InflationLayer"}
  static_layer:
    map_topic: /osmag_navigator/map
    subscribe_to_updates: false
    track_unknown_space: true
    lethal_cost_threshold: 65
  inflation_layer:
    inflation_radius: 0.55
    cost_scaling_factor: 5.0

local_costmap:
  global_frame: odom
  robot_base_frame: base_link
  update_frequency: 5.0
  publish_frequency: 1.0
  transform_tolerance: 0.5
  rolling_window: true
  width: 3.0
  height: 3.0
  resolution: 0.05
  robot_radius: 0.3
  plugins:
    - {name: inflation_layer, type: "costmap_2d::InflationLayer"}

TrajectoryPlannerROS:
  max_vel_x: 0.8
  min_vel_x: 0.1
  max_vel_theta: 1.5
  min_in_place_vel_theta: 0.5
  acc_lim_x: 2.5
  acc_lim_theta: 3.2
  holonomic_robot: false
  xy_goal_tolerance: 0.2
  yaw_goal_tolerance: 0.3
  meter_scoring: true
  sim_time: 1.5
  path_distance_bias: 0.8
  goal_distance_bias: 0.6
