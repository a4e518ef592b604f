"""Planar pose and angle helpers, the one home for them in Python (ROS-free, no numpy).

Angles are radians, counter-clockwise from +x. Quaternions are ``(x, y, z, w)``; the ``*_of`` functions also take
anything with ``.x .y .z .w`` attributes (a ``geometry_msgs/Quaternion``) so nodes need no conversion.
The C++ side's helpers are the ROS helper library of the navigation part (``include/osmag_llm/ros/``).
"""
import math
from typing import Tuple

Quaternion = Tuple[float, float, float, float]


def wrap_angle(a: float) -> float:
    """``a`` wrapped into [-pi, pi]."""
    return math.atan2(math.sin(a), math.cos(a))


def angle_diff(a: float, b: float) -> float:
    """The signed smallest difference ``a - b``, in [-pi, pi]."""
    return wrap_angle(a - b)


def quaternion_from_yaw(yaw: float) -> Quaternion:
    """The rotation by ``yaw`` about +z."""
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def yaw_of_quaternion(x: float, y: float, z: float, w: float) -> float:
    """The heading (rotation about +z) of a quaternion; roll and pitch are ignored."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def yaw_of(q) -> float:
    """:func:`yaw_of_quaternion` of an object with ``.x .y .z .w`` (e.g. ``geometry_msgs/Quaternion``)."""
    return yaw_of_quaternion(q.x, q.y, q.z, q.w)
