# Parameters of detection_server (loaded into its private namespace by launch/detection.launch).
# Defaults for a Fetch robot; docs/detection.md describes every parameter. A test checks that
# this file equals the defaults in src/osmag_llm/detection/config.py.
action_name: detect_object        # the action server's name (osmag_llm/DetectObjectAction)
map_frame: map                    # the frame of result.position
base_frame: base_link             # robot frame for head targets and look hints
timeout_s: 60.0                   # per goal when the goal's timeout_s is 0
on_the_way_rate_hz: 2.0           # WATCH goals (detection on the way): frames checked per second, head forward

camera:
  rgb_topic: /head_camera/rgb/image_raw
  depth_topic: /head_camera/depth_registered/image_raw     # 32FC1 metres or 16UC1 millimetres
  camera_info_topic: /head_camera/rgb/camera_info
  sync_slop_s: 0.05               # ApproximateTimeSynchronizer slop
  queue_size: 5
  timeout_s: 5.0                  # no synchronized frame within this after the head settled -> CAMERA_TIMEOUT
  capture_delay_s: 0.1            # use a frame stamped at least this long after the head settled

head:
  interface: auto                 # auto | point_head | trajectory | base | none
  point_head_action: head_controller/point_head
  point_head_wait_s: 2.0          # auto: wait this long for the PointHead server, else use trajectory
  pointing_frame: ''              # PointHead pointing_frame ('' = the controller's default)
  min_duration_s: 0.5             # PointHead min_duration
  max_velocity: 1.0               # PointHead max_velocity (rad/s)
  command_topic: /head_controller/command    # trajectory_msgs/JointTrajectory
  joint_states_topic: /joint_states
  pan_joint: head_pan_joint
  tilt_joint: head_tilt_joint
  pan_limits: [-1.57, 1.57]
  tilt_limits: [-0.76, 1.45]
  target_height: 0.75             # m above base_frame the head looks at (table height)
  look_distance: 1.5              # m in front of the robot the head looks at
  head_height: 1.1                # m, tilt axis above base_frame (trajectory head: tilt from target_height)
  fixed_tilt: false               # true: every view uses `tilt` instead of target_height
  tilt: 0.5                       # rad (positive looks down on Fetch)
  move_duration_s: 1.0            # trajectory head: time_from_start of the command
  settle_tolerance: 0.03          # rad from the target
  settle_velocity: 0.05           # rad/s
  settle_time_s: 0.2              # within tolerance and slower than settle_velocity this long = settled
  move_timeout_s: 6.0             # not settled within this -> HEAD_ERROR
  cmd_vel_topic: /cmd_vel         # base interface: rotates the robot
  odom_frame: odom
  max_yaw_rate: 0.6               # rad/s
  yaw_gain: 1.5                   # 1/s, proportional yaw control

schedule:
  pan_angles: [0.0, 0.785, -0.785, 1.57, -1.57]   # rad, used when the goal's pan_angles is empty
  order: nearest                  # nearest (closest to the current pan first) | sweep (least travel) | given
  merge_tolerance: 0.1            # rad: schedule views this close to the look hint's are dropped

detector:
  backend: yolo_world             # yolo_world | owl | dinox | vlm_grounding | ground_truth
  min_confidence: 0.05            # boxes below are dropped
  yolo_world: {weights: '', clip_model: '', device: cpu, imgsz: 640, conf: 0.05, iou: 0.5, max_det: 20}
  owl: {model_dir: '', model_type: auto, device: cpu, threshold: 0.1, text_threshold: 0.25}
  dinox: {endpoint: 'https://api.deepdataspace.com', model: DINO-X-1.0, api_key_env: DDS_CLOUDAPI_TOKEN,
          bbox_threshold: 0.25, timeout_s: 15.0}
  vlm_grounding: {base_url: 'https://api.openai.com/v1', model: gpt-4o, api_key_env: OPENAI_API_KEY,
                  timeout_s: 30.0, max_retries: 1, box_format: pixels, prompt_file: ''}
  ground_truth: {service: visible_objects, timeout_s: 2.0}

verifier:
  backend: openai                 # openai | none | ground_truth
  selection: first                # first confirmed box (confidence order) | best over all views
  max_crops_per_view: 3
  crop_margin: 0.15               # fraction of the box size added on every side of a crop
  on_error: abort                 # abort (VERIFIER_ERROR) | reject (treat the box as a no)
  on_unclear: reject              # an answer that is neither yes nor no: reject | accept
  openai: {base_url: 'https://api.openai.com/v1', model: gpt-4o-mini, api_key_env: OPENAI_API_KEY,
           timeout_s: 20.0, max_retries: 1, max_tokens: 10, prompt_file: '', max_side_px: 512,
           image_format: jpeg}
  ground_truth: {service: visible_objects, error_rate: 0.0, seed: 0, min_iou: 0.3}

depth:
  box_fraction: 0.5               # median depth over the central fraction of the box
  min_valid_fraction: 0.05        # fewer valid depth pixels -> no position
  min_m: 0.1
  max_m: 10.0
  require: true                   # boxes without valid depth are skipped (else found without position)

debug_image:
  enabled: true                   # publish ~debug_image (boxes and verdicts)
  max_side_px: 640
