# One object a camera sees (srv/VisibleObjects.srv): what the simulator (or a test) reports as
# visible, and what the ground_truth detector / verifier backends of detection_server use.
string id                               # the object's id in the simulator ('' if none)
string label                            # object name, e.g. "coffee cup"
float32 confidence                      # 1.0 for ground truth
sensor_msgs/RegionOfInterest box        # pixels of the image described by the request's camera_info
geometry_msgs/Point position            # object centre in the frame of the request's camera_pose.header.frame_id
