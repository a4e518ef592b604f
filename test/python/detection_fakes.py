"""Fakes of the robot interfaces of osmag_llm.detection.search, for the ROS-free tests.

A FakeWorld holds objects at bearings (rad, robot frame) and distances; FakeHead "turns" to a
pan; FakeCamera renders an RGB + depth frame of what a pinhole camera at that pan sees (each
object a flat square); FakeDetector reports the rendered boxes (the scene is the ground truth).
"""
import math
import threading
import time

import numpy as np

from osmag_llm.detection import outcome as oc
from osmag_llm.detection.boxes import Box, Detection
from osmag_llm.detection.interfaces import Camera, Capture, Head, Transformer
from osmag_llm.detection.schedule import View
from osmag_llm.detection.verifier import Verdict, Verifier

W, H = 320, 240
FX = FY = 400.0   # half field of view atan(160 / 400) = 0.38 rad
CX, CY = W / 2.0, H / 2.0
K = [FX, 0.0, CX, 0.0, FY, CY, 0.0, 0.0, 1.0]
BACKGROUND_M = 4.0


class FakeWorld(object):
    def __init__(self, objects=()):
        # each: dict(label, bearing (rad), distance (m), size (m), confidence)
        self.objects = [dict(o) for o in objects]

    def visible(self, pan):
        """[(object, Box, depth)] seen from pan (camera looking along the bearing = pan)."""
        out = []
        for o in self.objects:
            rel = o['bearing'] - pan
            # camera frame: x right = -y robot ... object at angle rel to the left -> u < cx
            z = o['distance'] * math.cos(rel)
            if z <= 0.1:
                continue
            x = -o['distance'] * math.sin(rel)
            half = o.get('size', 0.2) / 2.0
            u1, u2 = FX * (x - half) / z + CX, FX * (x + half) / z + CX
            v1, v2 = FY * (-half) / z + CY, FY * half / z + CY
            box = Box.from_xyxy(u1, v1, u2, v2).clipped(W, H)
            if box.width >= 2 and box.height >= 2:
                out.append((o, box, z))
        return out


class FakeHead(Head):
    def __init__(self, mode='normal', move_s=0.0, limits=(-1.57, 1.57), start_pan=0.0):
        self.mode = mode          # normal | stuck | fail
        self.move_s = move_s
        self._limits = limits
        self.pan = start_pan
        self.visited = []
        self.lock = threading.Lock()

    def current_pan(self):
        return self.pan

    def limits(self):
        return self._limits

    def view_for_point(self, frame_id, xyz, stamp=0.0):
        if frame_id == 'nowhere':
            raise oc.TfError('no transform from nowhere')
        return View(math.atan2(xyz[1], xyz[0]), None, (frame_id, tuple(xyz)), 'look_hint')

    def move_to(self, view, timeout_s, should_stop):
        if self.mode == 'fail':
            raise oc.HeadError('head controller rejected the goal')
        end = time.monotonic() + (timeout_s if self.mode == 'stuck' else self.move_s)
        while time.monotonic() < end:
            if should_stop():
                raise oc.Preempted('stopped while moving the head')
            time.sleep(0.01)
        if self.mode == 'stuck':
            raise oc.HeadError('head did not settle within %.1f s' % timeout_s)
        self.pan = view.pan
        self.visited.append(view.pan)
        return time.time()


class FakeCamera(Camera):
    def __init__(self, world, head, silent=False, depth_valid=True):
        self.world = world
        self.head = head
        self.silent = silent
        self.depth_valid = depth_valid
        self.not_before = []

    def capture(self, not_before, timeout_s, should_stop):
        self.not_before.append(not_before)
        if self.silent:
            end = time.monotonic() + timeout_s
            while time.monotonic() < end:
                if should_stop():
                    raise oc.Preempted('stopped while waiting for the camera')
                time.sleep(0.01)
            raise oc.CameraTimeout('no frame within %.1f s' % timeout_s)
        rgb = np.full((H, W, 3), 90, np.uint8)
        depth = np.full((H, W), BACKGROUND_M, np.float32)
        seen = self.world.visible(self.head.pan)
        for o, box, z in seen:
            rgb[box.y:box.y2, box.x:box.x2] = (200, 30, 30)
            depth[box.y:box.y2, box.x:box.x2] = z if self.depth_valid else np.nan
        stamp = max(time.time(), not_before)
        return Capture(rgb, depth, K, 'camera_optical', stamp, extra={'seen': seen})


class FakeDetector(object):
    name = 'fake'

    def __init__(self, error=None, delay_s=0.0, extra=()):
        self.error = error
        self.delay_s = delay_s
        self.extra = list(extra)     # detections added to every frame
        self.calls = 0
        self.loaded = False

    def load(self):
        self.loaded = True

    def detect(self, capture, object_name):
        self.calls += 1
        if self.delay_s:
            time.sleep(self.delay_s)
        if self.error is not None:
            raise self.error
        out = [Detection(o['label'], o.get('confidence', 0.8), box, 'fake') for o, box, z in capture.extra['seen']]
        return out + list(self.extra)


class FakeVerifier(Verifier):
    name = 'fake'

    def __init__(self, accept=lambda det: True, error=None, delay_s=0.0):
        self.accept = accept
        self.error = error
        self.delay_s = delay_s
        self.calls = []

    def verify(self, capture, detection, object_name):
        self.calls.append(detection)
        if self.delay_s:
            time.sleep(self.delay_s)
        if self.error is not None:
            raise self.error
        ok = bool(self.accept(detection))
        return Verdict(ok, 'yes' if ok else 'no', ok)


class ShiftTransformer(Transformer):
    """camera_optical -> map: adds an offset (so the test sees the transform applied)."""

    target_frame = 'map'

    def __init__(self, offset=(10.0, 20.0, 0.0), error=None):
        self.offset = offset
        self.error = error

    def to_target(self, xyz, frame_id, stamp, timeout_s=0.5):
        if self.error is not None:
            raise self.error
        return tuple(a + b for a, b in zip(xyz, self.offset))
