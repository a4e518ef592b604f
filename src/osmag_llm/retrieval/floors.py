"""Floors named in a query -> the map levels that hold rooms (ROS-free, no model needed).

Only levels on which some room (any area that is not a structure) lies count: a building or floor outline
without a level tag creates no level, so "ground floor" is never sent to an empty level ``0``.

| stated (:mod:`.query`) | level |
|---|---|
| a number ("2", "-1", "1.5") | the level equal to it ("2" == "2.0"), if it holds rooms |
| ``0`` from "ground floor" | level 0 if it holds rooms, else the lowest level >= 0 that does (then the lowest) |
| ``basement`` | the highest level < 0 |
| ``top`` | the highest level |
| ``up`` / ``down`` | the next level above / below the robot's level (unknown robot level: the ground floor's) |

Anything else, or a level the map lacks, gives ``(None, note)``: the floor is ignored and the note says so.
"""
from typing import List, Optional, Tuple

from ..map.levels import level_sort_key, same_level


def _num(lv: str) -> Optional[float]:
    try:
        return float(lv)
    except ValueError:
        return None


def room_levels(ix) -> List[str]:
    """Levels holding at least one room, in building order."""
    out = []  # type: List[str]
    for a in ix.rooms:
        for lv in a.levels:
            if not any(same_level(lv, x) for x in out):
                out.append(lv)
    return sorted(out, key=level_sort_key)


def find_room_level(levels: List[str], level: str) -> Optional[str]:
    for lv in levels:
        if same_level(lv, level):
            return lv
    return None


def ground_level(levels: List[str]) -> Optional[str]:
    if not levels:
        return None
    lv = find_room_level(levels, "0")
    if lv is not None:
        return lv
    nonneg = [x for x in levels if _num(x) is not None and _num(x) >= 0]  # type: ignore[operator]
    return nonneg[0] if nonneg else levels[0]


def resolve_floor(levels: List[str], stated: Optional[str], kind: str = "",
                  robot_level: str = "") -> Tuple[Optional[str], str]:
    """``(level or None, note)`` for the floor ``stated`` by a query (see the table above)."""
    if stated is None:
        return None, ""
    shown = ", ".join(levels) or "none"
    if not levels:
        return None, "the map has no room on any level; floor ignored"
    if stated == "basement":
        neg = [x for x in levels if _num(x) is not None and _num(x) < 0]  # type: ignore[operator]
        if neg:
            return neg[-1], ""
        return None, "the map has no basement level (levels with rooms: %s); floor ignored" % shown
    if stated == "top":
        return levels[-1], ""
    if stated in ("up", "down"):
        here = find_room_level(levels, robot_level) if robot_level else None
        base = here or ground_level(levels)
        i = levels.index(base)  # type: ignore[arg-type]
        j = i + 1 if stated == "up" else i - 1
        if 0 <= j < len(levels):
            return levels[j], ""
        return None, "no level %s level %s (levels with rooms: %s); floor ignored" % (
            "above" if stated == "up" else "below", base, shown)
    if kind == "ground":
        return ground_level(levels), ""
    lv = find_room_level(levels, stated)
    if lv is None:
        return None, "level %s holds no room in the map (levels with rooms: %s); floor ignored" % (stated, shown)
    return lv, ""


def resolve_robot_level(levels: List[str], robot_level: str) -> Tuple[Optional[str], str]:
    """The robot's level as a level of the map, or ``(None, note)``."""
    robot_level = (robot_level or "").strip()
    if not robot_level:
        return None, ""
    lv = find_room_level(levels, robot_level)
    if lv is None:
        return None, "robot level %s holds no room in the map (levels with rooms: %s); ignored" % (
            robot_level, ", ".join(levels) or "none")
    return lv, ""
