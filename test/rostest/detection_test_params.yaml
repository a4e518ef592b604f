# detection_server parameters of the detection rostests (over config/detection.yaml): short
# timeouts keep the fault cases fast; ground truth detector and verifier (VisibleObjects).
timeout_s: 20.0
camera: {timeout_s: 1.0, capture_delay_s: 0.05}
head: {interface: auto, point_head_wait_s: 0.3, move_timeout_s: 2.0, settle_time_s: 0.1, move_duration_s: 0.3}
detector: {backend: ground_truth}
verifier: {backend: ground_truth}
