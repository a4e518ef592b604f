# Global costmap of move_base_osmag.test: config/fetch/costmap_global_osmag.yaml with costmap_2d's ObstacleLayer
# in place of Fetch's depth layer (fetch_ros is not built here), fed by the test's fake laser.
global_frame: map
robot_base_frame: base_link
update_frequency: 4.0
publish_frequency: 2.0
always_send_full_costmap: true      # the test reads move_base/global_costmap/costmap
transform_tolerance: 1.0
rolling_window: false
resolution: 0.05
robot_radius: 0.30
track_unknown_space: true
plugins:
  - {name: osmag,     type: "osmag_llm::OsmagLayer"}
  - {name: obstacles, type: "costmap_2d::ObstacleLayer"}
  - {name: inflater,  type: "costmap_2d::InflationLayer"}
osmag:
  osmag_file: ""                    # the file osmag_map_server announces
  size_costmap: true
  wait_for_map: true                # as StaticLayer: move_base waits for the map (issue 14)
obstacles:
  observation_sources: scan
  scan: {data_type: LaserScan, topic: /test_scan, sensor_frame: base_laser, marking: true, clearing: true,
         obstacle_range: 2.5, raytrace_range: 4.0, expected_update_rate: 0.0}
  combination_method: 1             # max (the default)
inflater:
  inflation_radius: 0.55
  cost_scaling_factor: 5.0
