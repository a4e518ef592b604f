"""The ``VisibleObjects`` client behind the ground_truth detector and verifier: the camera's
pose in the map frame at the frame's stamp and its camera_info in, labelled boxes out.  The
answer of the last frame is cached (detector and verifier ask about the same frame)."""
import threading

import rospy

from osmag_llm.detection.boxes import Box, Detection

from .ros_tf import lookup, pose_of


class VisibleObjectsClient(object):

    def __init__(self, service, tf_buffer, map_frame='map', timeout_s=2.0):
        from osmag_llm.srv import VisibleObjects
        self.service = service
        self.tf_buffer = tf_buffer
        self.map_frame = map_frame
        self.timeout_s = float(timeout_s)
        self._proxy = rospy.ServiceProxy(service, VisibleObjects)
        self._lock = threading.Lock()
        self._cache = (None, None)

    def __call__(self, capture):
        key = (capture.frame_id, capture.stamp, id(capture))
        with self._lock:
            if self._cache[0] == key:
                return list(self._cache[1])
        pose = pose_of(lookup(self.tf_buffer, self.map_frame, capture.frame_id, capture.stamp, 0.5))
        try:
            rospy.wait_for_service(self.service, timeout=self.timeout_s)
        except rospy.ROSException:
            raise RuntimeError('service %s is not available (waited %.1f s)'
                               % (rospy.resolve_name(self.service), self.timeout_s))
        resp = self._proxy(camera_pose=pose, camera_info=capture.raw[2])
        out = [Detection(o.label, float(o.confidence), Box(o.box.x_offset, o.box.y_offset, o.box.width, o.box.height),
                         'ground_truth', {'id': o.id, 'position': (o.position.x, o.position.y, o.position.z)})
               for o in resp.objects]
        with self._lock:
            self._cache = (key, out)
        return list(out)
