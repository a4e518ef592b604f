# Parameters of osmag_sim (loaded into its private namespace by launch/sim.launch; docs/simulator.md describes
# every one).  Topic names and joints match config/detection.yaml (Fetch names), so detection_server's
# trajectory head and camera work against the simulator unchanged.
rate: 30.0                        # Hz: base + head integration, odom, joint_states, tf
map_frame: map
odom_frame: odom
base_frame: base_link
osmag_frame: osmag
camera_frame: head_camera_rgb_optical_frame
publish_map_to_osmag: true        # false when osmag_map_server publishes map -> osmag
follow_level: true                # follow osmag/current_level (the map server owns the level)
follow_doors: true                # closed passages of osmag/closed_passages are walls
level_change_areas: [elevator]    # osmAG:area_usage of the connectors change_level may ride (never stairs)
level_change:
  ride_s: 2.0                     # s of a ride
  set_level_service: osmag/set_level   # the map server follows ('' = the simulator switches alone)
  action: change_level
cmd_vel_topic: cmd_vel
odom_topic: odom
joint_states_topic: /joint_states
visible_objects_service: visible_objects

base:
  max_v: 1.0                      # m/s
  max_w: 1.5                      # rad/s
  max_acc_v: 1.0                  # m/s^2 (0 = instant)
  max_acc_w: 3.0                  # rad/s^2 (0 = instant)
  cmd_timeout: 0.5                # s without cmd_vel -> stop
  radius: 0.25                    # m: collision disc against walls
  collide: true

head:
  command_topic: /head_controller/command     # trajectory_msgs/JointTrajectory
  pan_joint: head_pan_joint
  tilt_joint: head_tilt_joint
  pan_limits: [-1.57, 1.57]
  tilt_limits: [-0.76, 1.45]
  max_velocity: 1.5               # rad/s
  initial_tilt: 0.0
  pan_frame: head_pan_link
  tilt_frame: head_tilt_link
  pan_x: 0.0                      # m: pan axis above base_link at (pan_x, 0, pan_z)
  pan_z: 1.0
  tilt_x: 0.0                     # m: tilt axis in head_pan_link
  tilt_z: 0.1                     # pan_z + tilt_z = detection's head/head_height (1.1)
  camera_x: 0.05                  # m: optical centre ahead of the tilt axis

camera:
  rate: 2.0                       # Hz
  width: 320
  height: 240
  hfov: 1.0                       # rad
  max_depth: 8.0                  # m: farther depth pixels are NaN
  ceiling: 3.0                    # m: wall / ceiling height of the render
  rgb_topic: /head_camera/rgb/image_raw
  depth_topic: /head_camera/depth_registered/image_raw
  camera_info_topic: /head_camera/rgb/camera_info
  depth_camera_info_topic: /head_camera/depth_registered/camera_info

visibility:
  max_range: 6.0                  # m, camera to object centre
  min_range: 0.2                  # m, optical depth
  min_box_px: 3                   # smaller projected boxes are not seen
  wall_margin: 0.1                # m: the last part of the sight line is not tested (objects against walls)

laser:
  rate: 10.0                      # Hz (0 = no laser)
  topic: base_scan
  frame: laser_link
  x: 0.2                          # m ahead of base_link
  z: 0.3
  count: 361
  fov: 3.84                       # rad (Fetch: 220 deg)
  max_range: 25.0
