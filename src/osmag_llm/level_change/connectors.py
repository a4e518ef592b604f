"""Level connectors of the ``ChangeLevel`` action (ROS-free; action/ChangeLevel.action): shared by the simulator's
ride (:mod:`osmag_llm.sim.level_change`) and the operator implementation (:mod:`osmag_llm.level_change.operator`).

A level connector is an area whose ``osmAG:area_usage`` is one of the allowed usages (``~level_change_areas``,
elevators only by default: a wheeled base is never sent onto stairs) and that lies on both levels.
:func:`check_goal` refuses a goal with ``BAD_GOAL`` and one line naming the field; :func:`arrival_point` is the
connector's pose on the other level (an interior point of its polygon).
"""
from typing import List, Optional, Sequence, Tuple

from osmag_llm.map.geometry import interior_point, point_in_or_on
from osmag_llm.map.levels import same_level

# outcomes of action/ChangeLevel.action (its Result constants)
SUCCESS, TIMEOUT, CANCELLED, PREEMPTED, BAD_GOAL, FAILED = 0, 1, 2, 3, 4, 5
OUTCOME_NAMES = {SUCCESS: 'SUCCESS', TIMEOUT: 'TIMEOUT', CANCELLED: 'CANCELLED', PREEMPTED: 'PREEMPTED',
                 BAD_GOAL: 'BAD_GOAL', FAILED: 'FAILED'}
# feedback states
WAITING_FOR_OPERATOR, RIDING, RELOCALIZING = 'WAITING_FOR_OPERATOR', 'RIDING', 'RELOCALIZING'

DEFAULT_LEVEL_CHANGE_AREAS = ('elevator',)
INSIDE_TOLERANCE_M = 0.3        # the robot may stand this far outside the connector's outline (at its door)


class LevelChangeRefused(ValueError):
    """A goal that cannot be executed: ``outcome`` (BAD_GOAL) and a one-line message."""

    def __init__(self, outcome: int, message: str):
        ValueError.__init__(self, message)
        self.outcome = outcome


def parse_usages(value) -> Tuple[str, ...]:
    """``~level_change_areas``: a list of usages or one comma-separated string -> lower-case tuple."""
    if value is None or value == '':
        return DEFAULT_LEVEL_CHANGE_AREAS
    if isinstance(value, str):
        items = value.split(',')
    elif isinstance(value, (list, tuple)):
        items = list(value)
    else:
        raise ValueError('level_change_areas must be a list of osmAG:area_usage values, not %r' % (value,))
    out = tuple(str(v).strip().lower() for v in items if str(v).strip())
    if not out:
        raise ValueError('level_change_areas is empty: no area could change level')
    return out


def _level_in(levels: Sequence[str], level: str) -> Optional[str]:
    for lv in levels:
        if same_level(lv, level):
            return lv
    return None


def connector_areas(osm_map, usages: Sequence[str] = DEFAULT_LEVEL_CHANGE_AREAS) -> List:
    """Areas of the map that may take the robot between levels (allowed usage, on two or more levels)."""
    allowed = set(u.lower() for u in usages)
    return [a for a in osm_map.areas.values() if (a.usage or '').strip().lower() in allowed and len(a.levels) >= 2]


def check_goal(osm_map, usages: Sequence[str], connector_area_id: str, from_level: str, to_level: str,
               robot_xy: Optional[Tuple[float, float]], robot_level: str):
    """The connector area of a valid goal; raises :class:`LevelChangeRefused` (BAD_GOAL) naming what is wrong.
    ``robot_xy`` None: the robot's position is not checked (an operator takes it there)."""
    cid = (connector_area_id or '').strip()
    if not cid:
        raise LevelChangeRefused(BAD_GOAL, 'connector_area_id is empty')
    area = osm_map.areas.get(cid)
    if area is None:
        raise LevelChangeRefused(BAD_GOAL, 'connector_area_id %r: no such area in the map' % cid)
    usage = (area.usage or '').strip().lower()
    if usage not in set(u.lower() for u in usages):
        raise LevelChangeRefused(BAD_GOAL, 'connector %s: osmAG:area_usage %r is not allowed to change level '
                                           '(level_change_areas: %s)' % (area.label(), area.usage,
                                                                          ', '.join(usages)))
    if from_level and not same_level(from_level, robot_level):
        raise LevelChangeRefused(BAD_GOAL, 'from_level %r: the robot is on level %r' % (from_level, robot_level))
    if not to_level:
        raise LevelChangeRefused(BAD_GOAL, 'to_level is empty')
    if same_level(to_level, robot_level):
        raise LevelChangeRefused(BAD_GOAL, 'to_level %r: the robot is already on it' % to_level)
    if _level_in(area.levels, robot_level) is None or _level_in(area.levels, to_level) is None:
        raise LevelChangeRefused(BAD_GOAL, 'connector %s is on level(s) %s, not on both %s and %s'
                                 % (area.label(), area.level, robot_level, to_level))
    if robot_xy is not None and not point_in_or_on(robot_xy, area.polygon, INSIDE_TOLERANCE_M):
        raise LevelChangeRefused(BAD_GOAL, 'the robot at (%.2f, %.2f) is not inside the connector %s'
                                 % (robot_xy[0], robot_xy[1], area.label()))
    return area


def target_level_name(osm_map, to_level: str) -> str:
    """``to_level`` as the map spells it ("2.0" -> "2")."""
    lv = _level_in(osm_map.levels(), to_level)
    return lv if lv is not None else to_level


def arrival_point(area) -> Tuple[float, float]:
    """Where the robot stands on the other level: an interior point of the connector (osmag frame)."""
    x, y = interior_point(area.polygon)
    return float(x), float(y)
