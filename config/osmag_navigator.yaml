# osmag_navigator parameters (docs/navigation.md has the table). These are the defaults, with the Fetch's sensors.
# Load with <rosparam command="load" file="$(find osmag_llm)/config/osmag_navigator.yaml"/> inside the node.

# ---- frames and map
global_frame: osmag              # the grid's frame (osmag/map is published in it)
robot_base_frame: base_link
map_topic: osmag/map             # nav_msgs/OccupancyGrid of the current level (osmag_map_server)
level_topic: osmag/current_level # std_msgs/String (latched, osmag_map_server); ignored when `level` is set
level: ""                        # fixed level instead of the topic
osmag_file: ""                   # the osmAG map: passage graph (hierarchical planning) and semantic nodes
render_self: false               # render the grid from osmag_file here instead of subscribing to map_topic
resolution: 0.05                 # render_self only
wall_thickness: 0.10             # render_self only
outside: unknown                 # render_self only: unknown | lethal | free
closed_passages: ""              # render_self only: passages (ids or names) rendered closed

# ---- costs (same idea as costmap_2d's inflation: robot radius + a margin)
robot_radius: 0.30               # Fetch base: 0.28 m
inflation_margin: 0.25
cost_scale: 3.0
unknown: lethal                  # lethal | free | penalty
unknown_penalty: 2.0
lethal_threshold: 65

# ---- planner
hierarchical: true
route_slack: 0.15
heuristic_weight: 1.03
shortcut: true
shortcut_max_length: 0.0
snap_radius: 0.5

# ---- controller (pure pursuit)
controller_frequency: 10.0
lookahead: 0.6
max_vel_x: 0.5
min_vel_x: 0.05
max_rot_vel: 1.0
min_rot_vel: 0.15
rotate_in_place_angle: 0.8
slow_down_distance: 0.8
xy_goal_tolerance: 0.15
yaw_goal_tolerance: 0.2
cmd_vel_topic: cmd_vel

# ---- replanning
replan_period: 0.0               # s, 0 = only when the path is blocked
blocked_timeout: 5.0             # s without any path before the goal is aborted
tf_timeout: 1.0
map_timeout: 5.0

# ---- obstacles (OctoMap overlay)
cloud_topics: [/head_camera/depth_downsample/points]
scan_topics: [/base_scan]
obstacle_min_height: 0.05
obstacle_max_height: 1.8
obstacle_range: 3.5
raytrace_range: 4.0
sensor_rate: 5.0
max_points_per_scan: 20000
clear_on_max_range: true
obstacles_publish_rate: 1.0

# ---- interfaces
action_server: true              # false: only ~make_plan and osmag/approach_pose (move_base runs)
action_name: move_base
approach_service: osmag/approach_pose
approach_min_distance: 0.6
approach_max_distance: 1.5
approach_preferred_distance: 1.0
approach_target_clearance: 0.35

# ---- multi-level goals (frame "<frame>@<level>", docs/navigation.md)
change_level_action: change_level   # osmag_llm/ChangeLevel ("" = goals on another level abort)
level_change_areas: [elevator]      # osmAG:area_usage values a level change may use (never stairs for a wheeled base)
level_change_cost: 10.0             # m-equivalent per level changed
level_change_timeout: 300.0         # s for one change_level goal
level_switch_timeout: 15.0          # s to see the new level and its grid after the ride
