"""Synchronized RGB + depth + camera_info (message_filters ApproximateTimeSynchronizer); a
capture waits for a triple stamped at or after the time the head settled."""
import threading
import time

import rospy

from osmag_llm.detection import outcome as oc
from osmag_llm.detection.interfaces import Camera

from .ros_conversions import capture_of


class SyncedCamera(Camera):

    def __init__(self, rgb_topic, depth_topic, info_topic, slop_s=0.05, queue_size=5):
        import message_filters
        from sensor_msgs.msg import CameraInfo, Image
        self.topics = (rgb_topic, depth_topic, info_topic)
        self._cond = threading.Condition()
        self._latest = None
        self._count = 0
        self._subs = [message_filters.Subscriber(rgb_topic, Image, queue_size=queue_size, buff_size=2 ** 24),
                      message_filters.Subscriber(depth_topic, Image, queue_size=queue_size, buff_size=2 ** 24),
                      message_filters.Subscriber(info_topic, CameraInfo, queue_size=queue_size)]
        self._sync = message_filters.ApproximateTimeSynchronizer(self._subs, queue_size, slop_s)
        self._sync.registerCallback(self._on_frames)
        self._models = {}

    def _on_frames(self, rgb, depth, info):
        with self._cond:
            self._latest = (rgb, depth, info)
            self._count += 1
            self._cond.notify_all()

    def capture(self, not_before, timeout_s, should_stop):
        deadline = time.monotonic() + timeout_s
        with self._cond:
            while True:
                if self._latest is not None and self._latest[0].header.stamp.to_sec() >= not_before - 1e-6:
                    msgs = self._latest
                    break
                if should_stop():
                    raise oc.Preempted('stopped while waiting for the camera')
                left = deadline - time.monotonic()
                if left <= 0 or rospy.is_shutdown():
                    last = self._latest[0].header.stamp.to_sec() if self._latest is not None else None
                    seen = ('the last one is stamped %.3f, %.3f s before the head settled' % (last, not_before - last)
                            if last is not None else 'none arrived at all')
                    raise oc.CameraTimeout('no synchronized frame on %s + %s + %s stamped after the head settled '
                                           'within %.1f s (%s)' % (self.topics + (timeout_s, seen)))
                self._cond.wait(min(0.05, left))
        return capture_of(*msgs)

    def deproject(self, u, v, z, capture):
        """Pinhole with K when the image has no distortion, else image_geometry: the raw pixel
        is rectified and its ray (from P) scaled to depth z."""
        if not any(abs(d) > 1e-12 for d in (capture.D or ())):
            return super(SyncedCamera, self).deproject(u, v, z, capture)
        from image_geometry import PinholeCameraModel
        info = capture.raw[2]
        model = PinholeCameraModel()
        model.fromCameraInfo(info)
        ru, rv = model.rectifyPoint((u, v))
        ray = model.projectPixelTo3dRay((ru, rv))
        s = z / ray[2]
        return (ray[0] * s, ray[1] * s, float(z))

    def close(self):
        for s in self._subs:
            s.unregister()
