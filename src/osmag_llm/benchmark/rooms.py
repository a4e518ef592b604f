"""Which areas of a map are rooms the benchmark fills, and their types.

A room here is an area that is not a structure / outside area, lies on one level, is at least 2 m^2 and has room
for an object (a point 0.35 m from its walls that no smaller area covers).  Corridors, stairs and elevators are
recognised from the usage tag, the name (:data:`tables.NAME_HINTS`, whole name words) or the shape (a corridor is
at most :data:`tables.CORRIDOR_MAX_WIDTH_M` wide and :data:`tables.CORRIDOR_MIN_ASPECT` times as long, measured on
the rectangle of the same area and perimeter); every other room draws a type of
:data:`tables.ROOM_TYPES` whose size range fits (first one room of each type in table order, while rooms are
left, so that small buildings get every type; then by weight).
"""
import re
from typing import Dict, List, Optional, Tuple

from ..map.levels import sorted_levels
from . import tables
from .sampling import Rng, bbox, interior_point, rect_dims

Point = Tuple[float, float]
_WORD = re.compile(r"[a-z]+|[0-9]+")


class Room(object):
    """A fillable area: the map's area plus the generator's type."""
    __slots__ = ("area", "level", "rtype", "centre", "doors")

    def __init__(self, area, level: str, rtype: str, centre: Point, doors: int):
        self.area, self.level, self.rtype, self.centre, self.doors = area, level, rtype, centre, doors

    @property
    def id(self) -> str:
        return self.area.id

    @property
    def name(self) -> str:
        return self.area.name

    def ref(self) -> Dict[str, str]:
        return {"name": self.area.name, "level": self.level}

    def is_structural(self) -> bool:
        return self.rtype in tables.STRUCTURE_TYPES


class Locator(object):
    """``room_at(p, level)``: the area :meth:`OsmagMap.area_at` returns (smallest, rooms first), with a bbox
    pre-filter (the generator asks it thousands of times)."""

    def __init__(self, m):
        self.by_level = {}   # type: Dict[str, List[tuple]]
        for a in m.areas.values():
            if len(a.polygon) < 3:
                continue
            for lv in a.levels:
                self.by_level.setdefault(lv, []).append((bbox(a.polygon), a))
        for lv in self.by_level:
            self.by_level[lv].sort(key=lambda t: (t[1].is_structure, t[1].area_m2, t[1].id))

    def area_at(self, p: Point, level: str):
        for (x0, y0, x1, y1), a in self.by_level.get(level, ()):
            if x0 <= p[0] <= x1 and y0 <= p[1] <= y1 and a.contains(p):
                return a
        return None

    def inside(self, area, level: str):
        """accept(p): p lies in ``area`` and in no smaller area."""
        def ok(p):
            hit = self.area_at(p, level)
            return hit is not None and hit.id == area.id
        return ok


def _words(text: str) -> List[str]:
    return _WORD.findall((text or "").lower().replace("_", " "))


def structural_type(area) -> Optional[str]:
    """corridor / stairs / elevator from the usage tag, the name words or the shape; None for other rooms."""
    words = _words(area.usage) + _words(area.name)
    for rtype in ("stairs", "elevator", "corridor"):
        if any(w in tables.NAME_HINTS[rtype] for w in words):
            return rtype
    w, length = rect_dims(area.area_m2, area.polygon)
    if area.area_m2 >= tables.CORRIDOR_MIN_AREA_M2 and w <= tables.CORRIDOR_MAX_WIDTH_M and \
            length >= tables.CORRIDOR_MIN_ASPECT * w:
        return "corridor"
    return None


def _usage_type(area) -> Optional[str]:
    u = " ".join(_words(area.usage))
    return u if u in tables.ROOM_TYPES else None


def _door_counts(m) -> Dict[str, int]:
    n = {}  # type: Dict[str, int]
    for p in m.passages.values():
        for a in (p.from_area, p.to_area):
            if a:
                n[a] = n.get(a, 0) + 1
    return n


def find_rooms(m, rng: Rng, locator: Locator) -> List[Room]:
    """The typed rooms of ``m`` in a deterministic order (level, then area id order of the file)."""
    doors = _door_counts(m)
    cands = []   # type: List[Room]
    for a in m.areas.values():
        if a.is_structure or a.area_type == "outside" or len(a.levels) != 1 or a.area_m2 < 2.0:
            continue
        if len(a.polygon) < 3:
            continue
        level = a.levels[0]
        centre = interior_point(a.polygon, locator.inside(a, level))
        if centre is None:
            continue
        cands.append(Room(a, level, "", centre, doors.get(a.id, 0)))
    order = {lv: i for i, lv in enumerate(sorted_levels(r.level for r in cands))}
    cands.sort(key=lambda r: (order[r.level], r.area.id))
    free = []
    for r in cands:
        r.rtype = structural_type(r.area) or _usage_type(r.area) or ""
        if not r.rtype:
            free.append(r)
    # one room of every type first (table order), then by weight among the types whose size range fits
    for rtype in sorted(tables.ROOM_TYPES, key=lambda t: (-tables.ROOM_TYPES[t]["weight"], t)):
        spec = tables.ROOM_TYPES[rtype]
        fits = [r for r in free if not r.rtype and spec["min_m2"] <= r.area.area_m2 < spec["max_m2"]]
        if len(fits) > 1 and sum(1 for r in free if not r.rtype) > len(tables.ROOM_TYPES) // 2:
            rng.pick(fits).rtype = rtype
    for r in free:
        if r.rtype:
            continue
        types = [t for t in sorted(tables.ROOM_TYPES)
                 if tables.ROOM_TYPES[t]["min_m2"] <= r.area.area_m2 < tables.ROOM_TYPES[t]["max_m2"]]
        if not types:
            types = ["storage room"] if r.area.area_m2 < 6.0 else ["office"]
        r.rtype = rng.weighted(types, [tables.ROOM_TYPES[t]["weight"] for t in types])
    return cands


def hubs(rooms: List[Room]) -> Dict[str, Room]:
    """Per level, where a robot starts: the corridor with the most doors (else the room with the most doors)."""
    out = {}  # type: Dict[str, Room]
    for r in rooms:
        key = (r.rtype == "corridor", r.doors, r.area.area_m2)
        cur = out.get(r.level)
        if cur is None or key > (cur.rtype == "corridor", cur.doors, cur.area.area_m2):
            out[r.level] = r
    return out
