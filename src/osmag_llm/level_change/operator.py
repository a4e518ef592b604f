"""The operator implementation of ``ChangeLevel`` (ROS-free core of ``scripts/level_change_operator``).

On a real robot nobody rides the elevator for the base: the robot stops at the connector and asks an operator
(``osmag/level_change_request``, latched).  The operator takes it to the other level and answers
``osmag/confirm_level_change`` with the request id: confirmed -> the robot is relocalized on the new floor (the
operator's ``initial_pose``, or the connector's pose on the new level through that level's ``map -> osmag``) and the
goal ends SUCCESS; not confirmed -> CANCELLED; nobody within ``timeout_s`` -> TIMEOUT.
"""
import math
from typing import Dict, Optional, Tuple

from osmag_llm.pose import wrap_angle

from .connectors import CANCELLED, SUCCESS, TIMEOUT, arrival_point


class Transform2D(object):
    """``map -> osmag`` of one level: p_osmag = R(yaw) p_map + (x, y) (the map server's ``map_to_osmag``)."""

    def __init__(self, x: float = 0.0, y: float = 0.0, yaw: float = 0.0):
        self.x, self.y, self.yaw = float(x), float(y), float(yaw)

    def osmag_to_map(self, px: float, py: float, pyaw: float) -> Tuple[float, float, float]:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        dx, dy = px - self.x, py - self.y
        return (c * dx + s * dy, -s * dx + c * dy, wrap_angle(pyaw - self.yaw))


def parse_level_transforms(value, where: str) -> Dict[str, Transform2D]:
    """``~map_to_osmag_levels``: {level: {x, y, yaw}} -> {level: Transform2D}; '' / None -> {}."""
    if value is None or value == '' or value == {}:
        return {}
    if not isinstance(value, dict):
        raise ValueError('%s must be a dict {level: {x, y, yaw}}, not %r' % (where, value))
    out = {}
    for level, t in value.items():
        key = '%s/%s' % (where, level)
        if not isinstance(t, dict):
            raise ValueError('%s must be {x, y, yaw}, not %r' % (key, t))
        bad = [k for k in t if k not in ('x', 'y', 'yaw')]
        if bad:
            raise ValueError('%s: unknown key(s) %s (keys: x, y, yaw)' % (key, ', '.join(sorted(bad))))
        try:
            vals = [float(t.get(k, 0.0)) for k in ('x', 'y', 'yaw')]
        except (TypeError, ValueError):
            raise ValueError('%s: not numbers: %r' % (key, t))
        if not all(math.isfinite(v) for v in vals):
            raise ValueError('%s: not finite: %r' % (key, t))
        out[str(level)] = Transform2D(*vals)
    return out


class OperatorRequest(object):
    """One pending request: confirmed, cancelled or timed out exactly once."""

    def __init__(self, request_id: str, area, from_level: str, to_level: str, timeout_s: float, start: float):
        if not (timeout_s > 0.0 and math.isfinite(timeout_s)):
            raise ValueError('timeout_s must be > 0, not %r' % (timeout_s,))
        self.request_id, self.area = request_id, area
        self.from_level, self.to_level = from_level, to_level
        self.timeout_s, self.start = float(timeout_s), float(start)
        self.outcome = None         # type: Optional[int]
        self.message = ''
        self.initial_pose = None    # type: Optional[Tuple[str, float, float, float]]  # (frame, x, y, yaw)

    def instruction(self) -> str:
        name = self.area.name or self.area.id
        return ('Please take the robot with %s (way %s) from level %s to level %s and confirm on '
                'osmag/confirm_level_change (request %s) within %.0f s.'
                % (name, self.area.id, self.from_level, self.to_level, self.request_id, self.timeout_s))

    def elapsed(self, now: float) -> float:
        return max(0.0, float(now) - self.start)

    def poll(self, now: float) -> Optional[int]:
        """The outcome once decided (TIMEOUT when nobody answered in time), else None."""
        if self.outcome is None and self.elapsed(now) > self.timeout_s:
            self.outcome = TIMEOUT
            self.message = 'nobody confirmed request %s within %.0f s' % (self.request_id, self.timeout_s)
        return self.outcome

    def answer(self, request_id: str, confirmed: bool, pose: Optional[Tuple[str, float, float, float]],
               now: float) -> Tuple[bool, str]:
        """The operator's answer; (accepted, message).  ``pose``: (frame, x, y, yaw) or None (the connector)."""
        if request_id != self.request_id:
            return False, 'request_id %r is not the pending request %r' % (request_id, self.request_id)
        if self.poll(now) is not None:
            return False, 'request %s already ended (%s)' % (self.request_id, self.message)
        if not confirmed:
            self.outcome, self.message = CANCELLED, 'the operator cancelled request %s' % self.request_id
            return True, self.message
        self.outcome = SUCCESS
        self.initial_pose = pose
        self.message = 'the operator confirmed: on level %s' % self.to_level
        return True, self.message


def relocalization_pose(area, to_level: str, transforms: Dict[str, Transform2D], default: Transform2D,
                        yaw: float = 0.0) -> Tuple[float, float, float]:
    """The connector's pose on ``to_level`` in that level's ``map`` frame (its ``map -> osmag``, else ``default``)."""
    x, y = arrival_point(area)
    return transforms.get(to_level, default).osmag_to_map(x, y, yaw)
