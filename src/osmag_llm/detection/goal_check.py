"""Validation of a ``DetectObject`` goal before anything moves (ROS-free; the action server calls it first).

A goal is refused with outcome ``BAD_GOAL`` (and the head, camera and detector untouched) when: the object is
blank or longer than :data:`MAX_OBJECT_CHARS`; the mode is not
``''``/``look``/``watch``; ``timeout_s`` is not finite or outside [0, :data:`MAX_TIMEOUT_S`]; a pan angle is not
finite or beyond ±:data:`MAX_PAN_RAD`, or there are more than :data:`MAX_PAN_ANGLES`; a look hint (a frame id is
set) has a coordinate that is not finite or beyond ±:data:`MAX_HINT_M`.  Before: a NaN look hint became NaN joint
positions sent to the head controller.
"""
import math
from typing import Optional, Sequence

MODES = ("", "look", "watch")
MAX_TIMEOUT_S = 3600.0
MAX_PAN_RAD = 2.0 * math.pi
MAX_PAN_ANGLES = 64
MAX_HINT_M = 1.0e5
MAX_OBJECT_CHARS = 200     # the detector's and verifier's prompt (a 100 kB name filled the logs with megabytes)


def _finite(v) -> bool:
    try:
        return math.isfinite(float(v))
    except (TypeError, ValueError):
        return False


def goal_error(mode: str, pan_angles: Sequence[float], hint_frame: str, hint_point: Sequence[float],
               timeout_s: float, obj: Optional[str] = None) -> Optional[str]:
    """None for a usable goal, else one line saying which field is wrong and why (``obj``: the goal's object,
    checked when given)."""
    if obj is not None and not obj.strip():
        return "object is empty: say what to look for"
    if obj is not None and len(obj) > MAX_OBJECT_CHARS:
        return "object must be at most %d characters, got %d" % (MAX_OBJECT_CHARS, len(obj))
    if mode not in MODES:
        return "mode must be '', 'look' or 'watch', got %r" % (mode[:40] if isinstance(mode, str) else mode)
    if not _finite(timeout_s) or not 0.0 <= float(timeout_s) <= MAX_TIMEOUT_S:
        return "timeout_s must be finite and in [0, %g] s (0 = the server's default), got %r" % (MAX_TIMEOUT_S,
                                                                                                timeout_s)
    angles = list(pan_angles)
    if len(angles) > MAX_PAN_ANGLES:
        return "at most %d pan_angles, got %d" % (MAX_PAN_ANGLES, len(angles))
    for i, a in enumerate(angles):
        if not _finite(a) or abs(float(a)) > MAX_PAN_RAD:
            return "pan_angles[%d] must be finite and within +-%.4f rad, got %r" % (i, MAX_PAN_RAD, a)
    if hint_frame:
        for axis, v in zip("xyz", hint_point):
            if not _finite(v) or abs(float(v)) > MAX_HINT_M:
                return "look_hint.point.%s must be finite and within +-%g m, got %r" % (axis, MAX_HINT_M, v)
    return None
