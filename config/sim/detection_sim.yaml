# detection_server overrides for the simulator (on top of config/detection.yaml): the ground-truth detector and
# verifier answer from osmag_sim's visible_objects service; the trajectory head drives the simulated head.
detector: {backend: ground_truth}
verifier: {backend: ground_truth}
head:
  interface: trajectory
  move_duration_s: 0.5            # the simulated head moves at up to 1.5 rad/s
  settle_time_s: 0.1              # the simulated head stops dead at its target
camera:
  capture_delay_s: 0.05
debug_image: {enabled: true}
