# move_base on the Fetch with the osmAG planner (launch/fetch_nav.launch), loaded after fetch_navigation's
# move_base.yaml + fetch/move_base.yaml (which keep their local planner, DWA, and its parameters). The global
# costmap (OsmagLayer + the depth obstacle layer + inflation) is config/fetch/costmap_global_osmag.yaml of the
# rendering part; this file sets the global planner plugin osmag_llm/OsmagGlobalPlanner and the replanning.
base_global_planner: osmag_llm/OsmagGlobalPlanner
controller_frequency: 10.0
planner_frequency: 1.0           # replan every second: new depth obstacles in the costmap reroute the path
planner_patience: 5.0
controller_patience: 10.0
oscillation_timeout: 10.0
oscillation_distance: 0.2
clearing_rotation_allowed: false # the Fetch's head camera is the depth sensor: turning in place rarely helps
recovery_behavior_enabled: true
shutdown_costmaps: false

OsmagGlobalPlanner:
  allow_unknown: false           # the costmap tracks unknown space (outside the building is unknown): avoid it
  unknown_penalty: 1.0           # only with allow_unknown
  cost_scale: 3.0                # step factor 1 + cost_scale * cost / 252 over the inflation gradient
  shortcut: true                 # line-of-sight shortcutting
  snap_radius: 0.5               # m: start / goal in an inscribed / lethal cell move to the nearest free one
  hierarchical: true             # with osmag_file (fetch_nav.launch sets it): passage-graph route + restricted A*
  heuristic_weight: 1.03         # restricted A* weight (path cost <= 1.03 x the corridor's best)
  plan_spacing: 0.0              # m between published poses (0 = the costmap resolution), whatever the shortcut
  level_topic: osmag/current_level

