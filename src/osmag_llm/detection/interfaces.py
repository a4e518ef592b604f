"""What the search loop (:mod:`.search`) needs from the robot, as small interfaces the ROS
layer (its ``ros_*.py`` modules (:mod:`.ros_node`)) implements and the unit tests fake.

Times are float seconds on the clock the camera stamps its images with (ROS time on a robot).
``should_stop`` is a callable returning True when the goal was preempted / the node shuts down;
every blocking method polls it and raises :class:`~.outcome.Preempted`.
"""
from dataclasses import dataclass, field
from typing import Any, Callable, Optional, Sequence, Tuple

StopFn = Callable[[], bool]


@dataclass
class Capture:
    """One synchronized frame: ``rgb`` (H x W x 3 uint8, RGB order), ``depth`` (float32 metres,
    NaN where invalid, any resolution registered to the RGB image) or None, the RGB camera's
    3 x 3 intrinsics ``K`` (row-major 9 floats), the optical ``frame_id`` and ``stamp``."""

    rgb: Any
    depth: Any
    K: Sequence[float]
    frame_id: str
    stamp: float
    width: int = 0
    height: int = 0
    D: Sequence[float] = ()
    raw: Any = None      # the ROS messages (rgb, depth, camera_info) for the ROS layer
    extra: dict = field(default_factory=dict)

    def __post_init__(self):
        if not self.width and self.rgb is not None:
            self.width = int(self.rgb.shape[1])
        if not self.height and self.rgb is not None:
            self.height = int(self.rgb.shape[0])


class Head(object):
    """Points the camera at a view."""

    def current_pan(self):
        # type: () -> float
        """The pan (head pan angle or body yaw offset) now; the schedule starts nearest to it."""
        return 0.0

    def view_for_point(self, frame_id, xyz, stamp=0.0):
        """A :class:`~.schedule.View` looking at a point (the look hint); raises HeadError or
        TfError when the point cannot be looked at."""
        raise NotImplementedError

    def move_to(self, view, timeout_s, should_stop):
        # type: (Any, float, StopFn) -> float
        """Move to ``view`` and wait until settled; returns the time it settled (a frame stamped
        later shows the view).  Raises HeadError (failed / never settled within ``timeout_s``) or
        Preempted."""
        raise NotImplementedError

    def limits(self):
        # type: () -> Tuple[float, float]
        """Pan limits (rad)."""
        return (-3.141592653589793, 3.141592653589793)

    def close(self):
        pass


class Camera(object):
    """Synchronized RGB + depth + camera_info."""

    def capture(self, not_before, timeout_s, should_stop):
        # type: (float, float, StopFn) -> Capture
        """The first frame stamped at or after ``not_before``; raises CameraTimeout when none
        arrives within ``timeout_s`` seconds, or Preempted."""
        raise NotImplementedError

    def deproject(self, u, v, z, capture):
        # type: (float, float, float, Capture) -> Tuple[float, float, float]
        """Pixel ``(u, v)`` at depth ``z`` (m) to a point in the optical frame (pinhole K by
        default; the ROS camera uses image_geometry, undistorting the pixel when D is set)."""
        from .depth3d import deproject
        return deproject(u, v, z, capture.K)

    def close(self):
        pass


class Transformer(object):
    """Transforms points into the map frame."""

    target_frame = 'map'

    def to_target(self, xyz, frame_id, stamp, timeout_s=0.5):
        # type: (Tuple[float, float, float], str, float, float) -> Tuple[float, float, float]
        """``xyz`` in ``frame_id`` at ``stamp`` to :attr:`target_frame`; raises TfError."""
        raise NotImplementedError


class IdentityTransformer(Transformer):
    """For tests and for robots whose camera frame already is the target frame."""

    def __init__(self, target_frame='map'):
        self.target_frame = target_frame

    def to_target(self, xyz, frame_id, stamp, timeout_s=0.5):
        return tuple(float(c) for c in xyz)

