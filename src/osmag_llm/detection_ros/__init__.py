"""ROS 1 side of the on-line object detection (rospy): head interfaces (:mod:`.head`),
synchronized capture (:mod:`.camera`), tf2 (:mod:`.tf_bridge`), the VisibleObjects client
(:mod:`.ground_truth_client`), message conversions (:mod:`.conversions`) and the action server
(:mod:`.server`, run by scripts/detection_server).  The logic is in :mod:`osmag_llm.detection`.
"""
