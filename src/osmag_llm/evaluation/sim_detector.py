"""The pinned simulated detector of the reported search numbers (ROS-free, ground truth, no camera rendering).

A goal object (a world object of the episode's goal set) is **seen** from a robot pose when it is on the robot's
level, within ``range_m`` (4 m) of it, the line of sight crosses no osmAG wall (nor an obstacle; the last 0.3 m
are ignored: an object standing against a wall), and its bearing lies in the camera's view:

* at a response node (``detect``): the head pans over ``pan_limits`` (+-1.57 rad, config/detection.yaml), so the
  view is yaw +- (1.57 + hfov / 2) with ``hfov`` = 1.0 rad (the simulated camera's default);
* on the way (``watch_*``, the executive's WATCH mode): the head looks forward, view = heading +- hfov / 2, checked
  by the navigator at most once per second of driving (every ``speed`` x 1 s = 0.5 m of path at 0.5 m/s).

The detector never errs (no false positives or misses inside the view): the numbers measure the retrieval and the
visiting order under ideal perception.
"""
import math
from typing import Iterable, Optional

from ..map.walls import segment_blocked

RANGE_M = 4.0
HFOV_RAD = 1.0
PAN_LIMIT_RAD = 1.57
CHECK_PERIOD_S = 1.0
SPEED_M_S = 0.5


def _angdiff(a: float, b: float) -> float:
    return abs(math.atan2(math.sin(a - b), math.cos(a - b)))


class SimRobot(object):
    """Where the simulated robot is: pose, level and odometer (metres driven)."""

    def __init__(self, x: float, y: float, level: str, yaw: float = 0.0):
        self.x, self.y, self.level, self.yaw, self.odo = float(x), float(y), str(level), float(yaw), 0.0


class PinnedDetector(object):
    """Implements the executive's ``Detector`` (``detect`` + ``watch_start`` / ``watch_hit`` / ``watch_stop``)."""

    def __init__(self, robot: SimRobot, world, goal_ids: Iterable[str], range_m: float = RANGE_M,
                 hfov: float = HFOV_RAD, pan_limit: float = PAN_LIMIT_RAD):
        self.robot, self.world = robot, world
        ids = set(goal_ids)
        self.goals = [o for o in world.objects if o.id in ids]
        self.range_m, self.hfov, self.pan_limit = float(range_m), float(hfov), float(pan_limit)
        self._watching = False
        self._hit = None
        self.forward_checks = 0

    def seen(self, x: float, y: float, yaw: float, half_view: float):
        walls = self.world.walls(self.robot.level)
        for o in self.goals:
            if o.level != self.robot.level:
                continue
            d = math.hypot(o.x - x, o.y - y)
            if d > self.range_m:
                continue
            if d > 0.05 and _angdiff(math.atan2(o.y - y, o.x - x), yaw) > half_view:
                continue
            if not segment_blocked(walls, (x, y), (o.x, o.y), end_margin=0.3):
                return o
        return None

    def _result(self, o, how: str):
        from ..executive import types as t
        return t.DetectResult(True, True, 'SUCCESS', 'saw %s (%s) %s' % (o.id, o.label, how), (o.x, o.y, o.z),
                              'osmag', 1.0, 1)

    # ---- the executive's Detector
    def detect(self, object_name, look_hint, timeout_s, should_stop):
        from ..executive import types as t
        r = self.robot
        o = self.seen(r.x, r.y, r.yaw, self.pan_limit + self.hfov / 2.0)
        if o is not None:
            return self._result(o, 'from the node (head sweep)')
        return t.DetectResult(False, True, 'NOT_FOUND', 'not seen', None, '', 0.0, 5)

    def watch_start(self, object_name, timeout_s) -> bool:
        self._watching, self._hit = True, None
        return True

    def watch_hit(self):
        return self._hit

    def watch_stop(self) -> None:
        self._watching = False

    # ---- called by the navigator while driving
    @property
    def watching(self) -> bool:
        return self._watching

    def check_forward(self, x: float, y: float, heading: float) -> Optional[object]:
        """One on-the-way check (forward view); records the hit for :meth:`watch_hit`."""
        self.forward_checks += 1
        o = self.seen(x, y, heading, self.hfov / 2.0)
        if o is not None and self._hit is None:
            self._hit = self._result(o, 'on the way (forward camera)')
        return o
