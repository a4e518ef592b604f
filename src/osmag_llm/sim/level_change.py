"""Level changes of the simulated robot (ROS-free): the timed ride of the ``ChangeLevel`` action.

The robot standing inside an allowed connector on ``from_level`` (:func:`check_goal`, shared with the operator
implementation in :mod:`osmag_llm.level_change.connectors`) rides it for ``ride_s`` seconds and appears on
``to_level`` at the connector's pose there (an interior point of its polygon, the robot's heading kept).
"""
from dataclasses import dataclass

from osmag_llm.level_change.connectors import (  # noqa: F401 - the names the simulator's server uses
    BAD_GOAL, CANCELLED, DEFAULT_LEVEL_CHANGE_AREAS, FAILED, INSIDE_TOLERANCE_M, OUTCOME_NAMES, PREEMPTED, RELOCALIZING,
    RIDING, SUCCESS, TIMEOUT, WAITING_FOR_OPERATOR, LevelChangeRefused, arrival_point, check_goal, connector_areas,
    parse_usages, target_level_name)


@dataclass
class Arrival:
    x: float
    y: float
    yaw: float
    level: str


class Ride(object):
    """The robot riding the connector: RIDING for ``ride_s`` seconds from ``start``, then :meth:`arrival`."""

    def __init__(self, area, to_level: str, start: float, ride_s: float, yaw: float):
        if not ride_s >= 0.0:
            raise ValueError('level_change/ride_s must be >= 0, not %r' % (ride_s,))
        self.area, self.to_level = area, to_level
        self.start, self.ride_s, self.yaw = float(start), float(ride_s), float(yaw)

    def elapsed(self, now: float) -> float:
        return max(0.0, float(now) - self.start)

    def done(self, now: float) -> bool:
        return self.elapsed(now) >= self.ride_s

    def arrival(self) -> Arrival:
        x, y = arrival_point(self.area)
        return Arrival(x, y, self.yaw, self.to_level)
