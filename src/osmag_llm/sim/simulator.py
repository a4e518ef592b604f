"""The whole simulated robot in its world, without ROS: base, head, camera, laser, level and door states.

The robot's pose is kept in the world (osmag) frame; :class:`Transform2D` converts to the ``map`` frame of the
ROS side (``map_to_osmag``: p_osmag = R(yaw) p_map + (x, y), scale 1).
"""
import math
from dataclasses import dataclass, field
from typing import List, Optional, Sequence, Tuple

import numpy as np

from .camera import HeadGeometry, Intrinsics, Sighting, VisibilityParams, camera_pose, visible_objects
from .render import Renderer
from .robot import BaseLimits, DiffDriveBase, PanTiltHead, wrap
from osmag_llm.map.walls import raycast


@dataclass
class Transform2D:
    """p_to = R(yaw) p_from + (x, y)."""
    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0

    def apply(self, px: float, py: float) -> Tuple[float, float]:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return (c * px - s * py + self.x, s * px + c * py + self.y)

    def apply_pose(self, px: float, py: float, pyaw: float) -> Tuple[float, float, float]:
        x, y = self.apply(px, py)
        return (x, y, wrap(pyaw + self.yaw))

    def inverse(self) -> 'Transform2D':
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return Transform2D(-(c * self.x + s * self.y), -(-s * self.x + c * self.y), -self.yaw)

    def rotation(self) -> np.ndarray:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])

    def apply3(self, p) -> np.ndarray:
        x, y = self.apply(p[0], p[1])
        return np.array([x, y, p[2]])


@dataclass
class SimParams:
    width: int = 320
    height: int = 240
    hfov: float = 1.0                   # rad (Fetch's Primesense: ~58 deg)
    max_depth: float = 8.0              # m, depth beyond is NaN
    ceiling: float = 3.0                # m, wall / ceiling height of the render
    visibility: VisibilityParams = field(default_factory=VisibilityParams)
    head: HeadGeometry = field(default_factory=HeadGeometry)
    base: BaseLimits = field(default_factory=BaseLimits)
    pan_joint: str = 'head_pan_joint'
    tilt_joint: str = 'head_tilt_joint'
    pan_limits: Tuple[float, float] = (-1.57, 1.57)
    tilt_limits: Tuple[float, float] = (-0.76, 1.45)
    head_max_velocity: float = 1.5      # rad/s
    initial_tilt: float = 0.0
    laser_height: float = 0.3           # m (informational: walls are full height)
    laser_x: float = 0.2                # m ahead of base_link


class Simulator(object):

    def __init__(self, world, params: Optional[SimParams] = None):
        self.world = world
        self.p = params or SimParams()
        p = self.p
        s = world.start
        self.level = s.level or (world.levels()[0] if world.levels() else '')
        self.base = DiffDriveBase(s.x, s.y, wrap(s.yaw), p.base)
        self.head = PanTiltHead(p.pan_joint, p.tilt_joint, p.pan_limits, p.tilt_limits, p.head_max_velocity,
                                0.0, p.initial_tilt)
        self.intr = Intrinsics.from_fov(p.width, p.height, p.hfov)
        self.renderer = Renderer(self.intr, p.ceiling, p.max_depth)
        self.closed = ()          # type: Tuple[str, ...]
        self.time = 0.0

    # ---------------------------------------------------------------- state
    def walls(self) -> np.ndarray:
        return self.world.walls(self.level, self.closed)

    def objects(self):
        return self.world.objects_on(self.level)

    def set_level(self, level: str) -> bool:
        if level not in self.world.levels():
            return False
        self.level = level
        return True

    def set_closed(self, ids: Sequence[str]) -> None:
        self.closed = tuple(sorted(set(ids)))

    def step(self, dt: float, now: Optional[float] = None) -> bool:
        self.time = self.time + dt if now is None else now
        self.head.step(dt)
        return self.base.step(dt, self.time, self.walls())

    # ---------------------------------------------------------------- sensors
    def camera_pose(self, x=None, y=None, yaw=None, pan=None, tilt=None):
        b = self.base
        return camera_pose(b.x if x is None else x, b.y if y is None else y, b.yaw if yaw is None else yaw,
                           self.head.pan if pan is None else pan, self.head.tilt if tilt is None else tilt, self.p.head)

    def render(self, pose=None):
        position, R = pose if pose is not None else self.camera_pose()
        return self.renderer.render(self.walls(), self.objects(), position, R)

    def visible(self, position: np.ndarray, R: np.ndarray, intr: Optional[Intrinsics] = None) -> List[Sighting]:
        return visible_objects(self.objects(), self.walls(), position, R, intr or self.intr, self.p.visibility)

    def laser(self, angle_min: float, angle_max: float, count: int, max_range: float) -> np.ndarray:
        """Ranges of a planar laser ``laser_x`` ahead of base_link, angles relative to the robot's heading."""
        b = self.base
        ox = b.x + self.p.laser_x * math.cos(b.yaw)
        oy = b.y + self.p.laser_x * math.sin(b.yaw)
        rel = np.linspace(angle_min, angle_max, int(count))
        return raycast(self.walls(), (ox, oy), rel + b.yaw, max_range)
