# Parameters of search_executive (loaded into its private namespace by launch/search_executive.launch;
# docs/executive.md describes every one).
action_name: find_object
retrieve_service: retrieve_nodes
approach_pose_service: osmag/approach_pose   # used when it runs; else approach poses from ~map_file
approach_from_robot: true         # approach_pose judges reachability from the robot's pose
move_base_action: move_base
detect_action: detect_object
mode: ''                          # retrieval mode when the goal gives none ('' = the retrieval server's)
max_rooms: 0                      # retrieve_nodes max_rooms (0 = the server's default, 3)
max_nodes_per_room: 0             # retrieve_nodes max_nodes_per_room (0 = the server's default, 3)
map_frame: map                    # odometry (path length) and move_base goals
base_frame: base_link
goal_frame: map                   # move_base goals are sent in this frame (transformed with tf)
osmag_frame: osmag                # frame of the map's coordinates (fallback approach poses)
marker_frame: osmag
level: ''                         # the robot's level; '' = follow osmag/current_level
level_topic: osmag/current_level
wait_server_s: 10.0               # wait this long for move_base / detect_object servers per goal
path_lengths_service: osmag/path_lengths   # cost order (straight lines when it does not run)
operator_goal_topic: /move_base_simple/goal  # a goal clicked here ends a running search (PREEMPTED, operator goal)
sweep_model_dir: ''               # offline model for the sweep's room-type probabilities ('' = the default)
sweep_cache_dir: ''               # its embeddings on disk: '' = $OSMAG_CACHE_DIR or ~/.cache/osmag_llm; none = memory
observations_file: ''             # lifelong map: '' = off (robots); relative = under $ROS_HOME (the simulator)
record_min_confidence: 0.5        # sightings below this confidence are not recorded
observer: search_executive        # seen_by of the observations written here
map_version_topic: osmag/map_version   # latched content hash of map + observations, after every write

retrieve_timeout_s: 30.0
approach_timeout_s: 5.0
navigation_timeout_s: 120.0       # per response node
detection_timeout_s: 60.0         # per response node
total_timeout_s: 0.0              # whole search (0 = none; the goal's timeout_s overrides)
max_nodes: 0                      # search at most this many response nodes (0 = all)
skip_other_levels: true           # skip nodes on other levels (the robot does not change level)
# level changes when skip_other_levels is false (docs/executive.md, "Levels"): the ChangeLevel action (the sim's
# ride, or level_change_operator on the robot); '' = none (other-level nodes are then skipped, named)
change_level_action: change_level
level_change_areas: [elevator]    # osmAG:area_usage of the connectors the robot may ride (never stairs on wheels)
level_switch_timeout_s: 10.0      # after SUCCESS: wait this long for osmag/current_level to report the new level
revisit_radius_m: 0.3             # skip a node whose approach pose is this close to a searched one
revisit_yaw_rad: 0.8
viewpoint_hint_distance_m: 1.5    # look hint of a viewpoint: this far ahead of its pose
hint_height_m: 0.75
object_look_hint: true

# search past the first answer (docs/executive.md, "Rounds, budget, cost order")
budget_rooms: 15                  # rooms a search may visit (a goal's 0 = this; 0 here = no limit)
budget_distance_m: 0.0            # metres a search may drive (a goal's 0 = this; 0 here = no limit)
max_rounds: 2                     # retrieval rounds before the sweep (bench/bench_search.py: more rounds do not pay)
later_round_rooms: 3              # rooms asked for in rounds 2.. (0 = the retriever's default, 3)
sweep: true                       # last round: the remaining rooms by room-type probability
sweep_points_per_room: 4          # stops that search a swept room, a grid over it (docs/executive.md; 1 = centre)
sweep_view_radius_m: 3.5          # a stop sees this far around it (the grid's spacing: this x sqrt 2)
sweep_corridors: false           # corridors are driven through and watched: not swept (true: swept too)
sweep_moved_early: true          # every map node of the object searched, not there (moved): on to the sweep at once
sweep_moved_by_cost: false        # a moved object (its map node searched, not there): 3x the budget's rooms compete
twin_rooms: 5                     # other instances of an answer's object: this many rooms nearest the robot (0 = off)
order: cost                       # cost: likelihood against travel cost | rank: the answer's order
rank_decay: 0.6                   # likelihood of the answer's k-th room ~ rank_decay^(k-1)
room_search_cost_m: 8.0           # searching a room costs this many metres of travel (cost order)
level_change_cost_m: 30.0         # a room on another level costs this much more (cost order)
on_the_way: true                  # watch the camera while driving (detect_object mode WATCH)
system_wait_s: 30.0               # bounded wait for tf, the map and the servers before a search
record_observations: true         # send seen / missed to the observations writer (when ~observations_file)

approach:                         # fallback approach poses (no osmag/approach_pose service)
  distance: 1.0                   # m from an object node
  min_distance: 0.6
  max_distance: 1.5
  clearance: 0.4                  # m from walls
  object_clearance: 0.35          # m from other object nodes
