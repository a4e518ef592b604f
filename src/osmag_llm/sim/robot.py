"""Kinematics of the simulated robot: a differential-drive base integrating velocity commands and a pan/tilt head
following joint targets at a maximum velocity.  Time is passed in explicitly (seconds), so tests step it.
"""
import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from osmag_llm.map.walls import distance_to_walls
from osmag_llm.pose import wrap_angle as wrap


def _approach(cur: float, target: float, max_step: float) -> float:
    if max_step <= 0 or math.isinf(max_step):
        return target
    d = target - cur
    return target if abs(d) <= max_step else cur + math.copysign(max_step, d)


@dataclass
class BaseLimits:
    max_v: float = 1.0          # m/s (forward and backward)
    max_w: float = 1.5          # rad/s
    max_acc_v: float = 1.0      # m/s^2 (0 = instant)
    max_acc_w: float = 3.0      # rad/s^2 (0 = instant)
    cmd_timeout: float = 0.5    # s without cmd_vel -> stop
    radius: float = 0.25        # m, collision disc
    collide: bool = True        # stop translations that would bring the disc into a wall


@dataclass
class DiffDriveBase:
    """Pose ``(x, y, yaw)`` in the world frame and velocities ``(v, w)`` in the robot frame."""
    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0
    limits: BaseLimits = field(default_factory=BaseLimits)
    v: float = 0.0
    w: float = 0.0
    cmd: Tuple[float, float] = (0.0, 0.0)
    cmd_time: Optional[float] = None
    distance: float = 0.0       # m travelled (odometer)
    bumps: int = 0              # translations refused by a wall

    def command(self, v: float, w: float, now: float) -> None:
        lim = self.limits
        v = 0.0 if not math.isfinite(v) else max(-lim.max_v, min(lim.max_v, v))
        w = 0.0 if not math.isfinite(w) else max(-lim.max_w, min(lim.max_w, w))
        self.cmd = (v, w)
        self.cmd_time = now

    def step(self, dt: float, now: float, walls: Optional[np.ndarray] = None) -> bool:
        """Advance by ``dt`` s; returns False when a wall stopped the translation."""
        if dt <= 0:
            return True
        lim = self.limits
        tv, tw = self.cmd
        if self.cmd_time is None or now - self.cmd_time > lim.cmd_timeout:
            tv, tw = 0.0, 0.0
        self.v = _approach(self.v, tv, lim.max_acc_v * dt if lim.max_acc_v > 0 else float('inf'))
        self.w = _approach(self.w, tw, lim.max_acc_w * dt if lim.max_acc_w > 0 else float('inf'))
        # exact arc integration
        if abs(self.w) > 1e-9:
            r = self.v / self.w
            nyaw = self.yaw + self.w * dt
            nx = self.x + r * (math.sin(nyaw) - math.sin(self.yaw))
            ny = self.y - r * (math.cos(nyaw) - math.cos(self.yaw))
        else:
            nyaw = self.yaw
            nx = self.x + self.v * dt * math.cos(self.yaw)
            ny = self.y + self.v * dt * math.sin(self.yaw)
        ok = True
        if lim.collide and walls is not None and walls.shape[0] and (nx != self.x or ny != self.y):
            d_new = distance_to_walls(walls, (nx, ny))
            if d_new < lim.radius and d_new < distance_to_walls(walls, (self.x, self.y)):
                nx, ny = self.x, self.y        # blocked: turn in place only
                self.v = 0.0
                self.bumps += 1
                ok = False
        self.distance += math.hypot(nx - self.x, ny - self.y)
        self.x, self.y, self.yaw = nx, ny, wrap(nyaw)
        return ok

    def teleport(self, x: float, y: float, yaw: float) -> None:
        self.x, self.y, self.yaw = float(x), float(y), wrap(float(yaw))
        self.v = self.w = 0.0
        self.cmd = (0.0, 0.0)


@dataclass
class Joint:
    name: str
    lower: float
    upper: float
    max_velocity: float
    position: float = 0.0
    velocity: float = 0.0
    target: float = 0.0
    speed: float = 0.0          # speed of the current move (<= max_velocity)

    def set_target(self, target: float, duration: float = 0.0) -> None:
        self.target = max(self.lower, min(self.upper, float(target)))
        dist = abs(self.target - self.position)
        speed = self.max_velocity
        if duration > 1e-6 and dist > 0:
            speed = min(speed, max(dist / duration, 1e-3))
        self.speed = speed

    def step(self, dt: float) -> None:
        if dt <= 0:
            return
        old = self.position
        self.position = _approach(self.position, self.target, self.speed * dt)
        self.velocity = (self.position - old) / dt


class PanTiltHead(object):
    """Two joints (pan, tilt) following the last point of each trajectory command at a bounded velocity: the time
    of the last point sets the speed (never above ``max_velocity``)."""

    def __init__(self, pan_name='head_pan_joint', tilt_name='head_tilt_joint', pan_limits=(-1.57, 1.57),
                 tilt_limits=(-0.76, 1.45), max_velocity=1.5, pan=0.0, tilt=0.0):
        self.joints = {pan_name: Joint(pan_name, pan_limits[0], pan_limits[1], max_velocity, pan, 0.0, pan),
                       tilt_name: Joint(tilt_name, tilt_limits[0], tilt_limits[1], max_velocity, tilt, 0.0, tilt)}
        self.pan_name, self.tilt_name = pan_name, tilt_name

    @property
    def pan(self) -> float:
        return self.joints[self.pan_name].position

    @property
    def tilt(self) -> float:
        return self.joints[self.tilt_name].position

    def command(self, names: Sequence[str], positions: Sequence[float], duration: float = 0.0) -> List[str]:
        """Sets the targets of the named joints; returns the names that are not head joints (ignored)."""
        unknown = []
        for n, p in zip(names, positions):
            if n in self.joints and math.isfinite(p):
                self.joints[n].set_target(p, duration)
            else:
                unknown.append(n)
        return unknown

    def step(self, dt: float) -> None:
        for j in self.joints.values():
            j.step(dt)

    def state(self) -> Dict[str, Tuple[float, float]]:
        return {n: (j.position, j.velocity) for n, j in self.joints.items()}
