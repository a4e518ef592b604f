# move_base global costmap on an osmAG map: the OsmagLayer (the building: walls, doors, the current level) + an
# obstacle layer (base laser) + inflation.  The obstacle layer is stock costmap_2d::ObstacleLayer, so this works with
# the navigation stack alone; launch/fetch_nav.launch (and move_base_osmag.launch fetch_depth_layer:=true) replace
# it by fetch_ros's costmap_2d::FetchDepthLayer (laser + head camera depth), which exists only with fetch_ros.  Load it into the global_costmap
# namespace (launch/move_base_osmag.launch and launch/fetch_nav.launch do):
#   <rosparam command="load" ns="global_costmap" file="$(find osmag_llm)/config/fetch/costmap_global_osmag.yaml"/>
global_frame: map
robot_base_frame: base_link
update_frequency: 2.0
publish_frequency: 1.0
transform_tolerance: 0.5
rolling_window: false
resolution: 0.05           # the OsmagLayer sizes the costmap to the osmAG extent at this resolution
robot_radius: 0.30         # Fetch base (fetch_navigation uses the same)

# track_unknown_space: true keeps the cells the osmAG map does not cover (outside every area) at NO_INFORMATION
# instead of turning them free.  Together with the planner's allow_unknown: false (move_base_osmag.launch sets it
# for global_planner; config/fetch/move_base_osmag.yaml for OsmagGlobalPlanner) no plan leaves the mapped areas:
# it cannot run outside the building or through an unmapped gap between two rooms.  Sensors still mark and clear
# inside the map; they never invent free space outside it.
track_unknown_space: true

plugins:
  - {name: osmag,     type: "osmag_llm::OsmagLayer"}
  - {name: obstacles, type: "costmap_2d::ObstacleLayer"}   # FetchDepthLayer with fetch_depth_layer:=true
  - {name: inflater,  type: "costmap_2d::InflationLayer"}

osmag:
  osmag_file: ""                          # empty: the file osmag_map_server announces (osmag/closed_passages)
  level_topic: osmag/current_level        # the map server owns the level
  closed_passages_topic: osmag/closed_passages
  osmag_frame: osmag                      # rendered in global_frame through the static tf map -> osmag
  size_costmap: true                      # the static-layer replacement: the costmap is the osmAG extent
  extent: level                           # of the current level only (resized when the level changes); map: all
  wait_for_map: true                      # as StaticLayer: move_base waits until the map is in and sized
  use_maximum: false                      # first layer: overwrite (it is the static map)
  wall_thickness: 0.10
  outside: unknown
  furniture: lethal

obstacles:                                # ObstacleLayer, or FetchDepthLayer (a VoxelLayer: + head camera depth)
  observation_sources: base_scan
  base_scan:
    data_type: LaserScan
    topic: base_scan
    marking: true
    clearing: true
    obstacle_range: 4.0
    raytrace_range: 5.0
    min_obstacle_height: 0.05
    max_obstacle_height: 0.3
  z_voxels: 16
  z_resolution: 0.125
  max_obstacle_height: 2.0
  combination_method: 1                   # max: sensor clearing never erases the osmAG walls
  publish_observations: false

inflater:
  inflation_radius: 0.7
  cost_scaling_factor: 10.0
