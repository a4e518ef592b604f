"""The simulated head camera: pinhole intrinsics, the pan/tilt head's kinematics (robot pose + joint angles ->
pose of the optical frame), and which world objects the camera sees.

Frames follow ROS: the optical frame has z forward, x right, y down; the head links have x forward, z up.  A
positive tilt looks down (Fetch's head_tilt_joint).  World coordinates are the osmag frame, z above the floor of the
robot's level.

Visibility of an object (:func:`visible_objects`, the truth behind the ``VisibleObjects`` service):
  * it is on the camera's level;
  * its centre is in front of the camera (optical z >= ``min_range``), at most ``max_range`` away (3D), and
    projects inside the image;
  * its projected box (the bounding rectangle of its 8 corners, clipped to the image) is at least
    ``min_box_px`` wide and high;
  * the 2D segment from the camera to its centre crosses no wall of the level (walls have gaps where passages are
    open, so an object is seen through an open door), ignoring the segment's last ``wall_margin`` metres.
Objects do not hide each other (documented limit).
"""
import math
from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

import numpy as np

from osmag_llm.map.walls import segment_blocked

# optical frame axes in the camera link frame: x_opt = -y_link, y_opt = -z_link, z_opt = x_link
R_LINK_OPTICAL = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


@dataclass
class Intrinsics:
    width: int = 320
    height: int = 240
    fx: float = 0.0
    fy: float = 0.0
    cx: float = 0.0
    cy: float = 0.0

    @classmethod
    def from_fov(cls, width: int = 320, height: int = 240, hfov: float = 1.0) -> 'Intrinsics':
        """Square pixels, principal point at the image centre, horizontal field of view ``hfov`` (rad)."""
        f = (width / 2.0) / math.tan(hfov / 2.0)
        return cls(int(width), int(height), f, f, width / 2.0, height / 2.0)

    @classmethod
    def from_k(cls, width: int, height: int, K: Sequence[float]) -> 'Intrinsics':
        return cls(int(width), int(height), float(K[0]), float(K[4]), float(K[2]), float(K[5]))

    @property
    def K(self) -> List[float]:
        return [self.fx, 0.0, self.cx, 0.0, self.fy, self.cy, 0.0, 0.0, 1.0]

    @property
    def P(self) -> List[float]:
        return [self.fx, 0.0, self.cx, 0.0, 0.0, self.fy, self.cy, 0.0, 0.0, 0.0, 1.0, 0.0]

    @property
    def hfov(self) -> float:
        return 2.0 * math.atan2(self.width / 2.0, self.fx)


@dataclass
class HeadGeometry:
    """Where the head's joints and the camera sit on the robot (metres, base_link frame)."""
    pan_x: float = 0.0          # pan axis (vertical) position
    pan_z: float = 1.0
    tilt_x: float = 0.0         # tilt axis position in the pan link
    tilt_z: float = 0.1
    camera_x: float = 0.05      # camera (optical centre) in the tilt link
    camera_z: float = 0.0

    @property
    def head_height(self) -> float:
        """Height of the tilt axis above base_link (detection's ~head/head_height)."""
        return self.pan_z + self.tilt_z


def rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def camera_pose(x: float, y: float, yaw: float, pan: float, tilt: float,
                head: HeadGeometry = HeadGeometry()) -> Tuple[np.ndarray, np.ndarray]:
    """``(position (3,), R (3x3))`` of the optical frame in the world: R's columns are the optical x, y, z axes."""
    r_base = rot_z(yaw)
    base = np.array([x, y, 0.0])
    r_pan = r_base @ rot_z(pan)
    p_pan = base + r_base @ np.array([head.pan_x, 0.0, head.pan_z])
    r_tilt = r_pan @ rot_y(tilt)
    p_tilt = p_pan + r_pan @ np.array([head.tilt_x, 0.0, head.tilt_z])
    p_cam = p_tilt + r_tilt @ np.array([head.camera_x, 0.0, head.camera_z])
    return p_cam, r_tilt @ R_LINK_OPTICAL


def quat_to_matrix(qx: float, qy: float, qz: float, qw: float) -> np.ndarray:
    n = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw) or 1.0
    x, y, z, w = qx / n, qy / n, qz / n, qw / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def matrix_to_quat(R: np.ndarray) -> Tuple[float, float, float, float]:
    """``(x, y, z, w)`` of a rotation matrix."""
    m = np.asarray(R, dtype=float)
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        return ((m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s)
    if m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        return (0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s)
    if m[1, 1] > m[2, 2]:
        s = math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        return ((m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s)
    s = math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
    return ((m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s, (m[1, 0] - m[0, 1]) / s)


def to_camera(points, position: np.ndarray, R: np.ndarray) -> np.ndarray:
    """World points (N, 3) to the optical frame."""
    return (np.asarray(points, dtype=float).reshape(-1, 3) - position) @ R


def project_box(obj, position: np.ndarray, R: np.ndarray, intr: Intrinsics,
                min_depth: float = 0.05) -> Optional[Tuple[int, int, int, int, float, Tuple[float, float, float]]]:
    """``(x, y, w, h, depth, centre_cam)`` of an object's projected box (clipped to the image) and the optical z of
    its centre, or None when its centre is behind the camera or the box misses the image."""
    centre = to_camera([(obj.x, obj.y, obj.z)], position, R)[0]
    if centre[2] < min_depth:
        return None
    pts = to_camera(obj.corners(), position, R)
    pts = pts[pts[:, 2] >= min_depth]
    if pts.shape[0] == 0:
        return None
    u = intr.fx * pts[:, 0] / pts[:, 2] + intr.cx
    v = intr.fy * pts[:, 1] / pts[:, 2] + intr.cy
    x1 = int(max(0, math.floor(u.min())))
    y1 = int(max(0, math.floor(v.min())))
    x2 = int(min(intr.width, math.ceil(u.max())))
    y2 = int(min(intr.height, math.ceil(v.max())))
    if x2 <= x1 or y2 <= y1:
        return None
    return (x1, y1, x2 - x1, y2 - y1, float(centre[2]), (float(centre[0]), float(centre[1]), float(centre[2])))


@dataclass
class VisibilityParams:
    max_range: float = 6.0
    min_range: float = 0.2
    min_box_px: int = 3
    wall_margin: float = 0.1


@dataclass
class Sighting:
    obj: object                         # the WorldObject
    box: Tuple[int, int, int, int]      # x, y, width, height (pixels)
    depth: float                        # optical z of the centre (m)
    distance: float                     # 3D distance camera -> centre (m)
    centre_camera: Tuple[float, float, float]


def visible_objects(objects, walls: np.ndarray, position: np.ndarray, R: np.ndarray, intr: Intrinsics,
                    params: VisibilityParams = VisibilityParams()) -> List[Sighting]:
    """The objects the camera sees (module doc), nearest first."""
    out = []
    for o in objects:
        d = math.sqrt((o.x - position[0]) ** 2 + (o.y - position[1]) ** 2 + (o.z - position[2]) ** 2)
        if d > params.max_range:
            continue
        pb = project_box(o, position, R, intr)
        if pb is None:
            continue
        x, y, w, h, depth, c = pb
        if depth < params.min_range:
            continue
        u = intr.fx * c[0] / c[2] + intr.cx
        v = intr.fy * c[1] / c[2] + intr.cy
        if not (0.0 <= u < intr.width and 0.0 <= v < intr.height):
            continue
        if w < params.min_box_px or h < params.min_box_px:
            continue
        if segment_blocked(walls, (position[0], position[1]), (o.x, o.y), params.wall_margin):
            continue
        out.append(Sighting(o, (x, y, w, h), depth, d, c))
    out.sort(key=lambda s: s.distance)
    return out
