"""What the rooms hold: object instances (mapped as object nodes), viewpoints with VLM-style observed lists, and the
small things that only viewpoint lists name.

Distributions (docs/evaluation.md, "Benchmarks"): per room and table entry ``(label, p, max, z)`` one draw with
probability ``p``; then 1 .. min(max, 1 + area / 10 m^2) instances, 0.35 m from the walls and (when there is room)
0.8 m from each other.  Viewpoints: 1 per room under 25 m^2, 2 under 80 m^2, else 3 (corridors, stairs and
elevators none), 0.5 m from the walls, facing the room's objects (+- 0.3 rad); the observed list holds the mapped
objects within 6 m and 0.6 rad of the heading, then 0-2 small things placed 1-3 m ahead (+- 0.35 rad), in a shuffled
order, comma-separated.
"""
import math
from typing import Dict, List, Optional, Tuple

from . import tables
from .rooms import Locator, Room
from .sampling import Rng, sample_point

VIEW_RANGE_M = 6.0
VIEW_HALF_ANGLE = 0.6
CLEARANCE_M = 0.35
SEPARATION_M = 0.8


class Obj(object):
    """One thing of the benchmark.  ``source``: ``map`` (an object node), ``small`` (named by viewpoints only),
    ``added`` (never mapped), ``movable`` (an object node placed from :data:`tables.MOVABLE`)."""
    __slots__ = ("label", "x", "y", "z", "level", "room", "source", "id", "osm_id", "moved_to", "removed")

    def __init__(self, label: str, p: Tuple[float, float], z: Optional[float], room: Room, source: str):
        self.label = label
        self.x, self.y = p
        self.z = z
        self.level = room.level
        self.room = room
        self.source = source
        self.id = ""            # world object id (the node's stable id for mapped objects)
        self.osm_id = ""        # the map node written for it
        self.moved_to = None    # type: Optional[Tuple[Room, Tuple[float, float], Optional[float]]]
        self.removed = False


class Viewpoint(object):
    __slots__ = ("x", "y", "yaw", "room", "observed", "osm_id", "id")

    def __init__(self, p, yaw: float, room: Room, observed: List[str]):
        self.x, self.y = p
        self.yaw = yaw
        self.room = room
        self.observed = observed
        self.osm_id = ""
        self.id = ""

    @property
    def label(self) -> str:
        return ", ".join(self.observed)


def _table(room: Room):
    if room.rtype in tables.STRUCTURE_TYPES:
        return tables.STRUCTURE_TYPES[room.rtype]
    return tables.ROOM_TYPES[room.rtype]["objects"]


def place_objects(rng: Rng, rooms: List[Room], locator: Locator) -> List[Obj]:
    out = []   # type: List[Obj]
    for room in rooms:
        accept = locator.inside(room.area, room.level)
        taken = []  # type: List[Tuple[float, float]]
        cap = 1 + int(room.area.area_m2 / 10.0)
        for label, p, most, z in _table(room):
            if not rng.chance(p):
                continue
            for _ in range(rng.between(1, max(1, min(most, cap)))):
                pt = sample_point(rng, room.area.polygon, CLEARANCE_M, accept, away=taken, min_sep=SEPARATION_M)
                if pt is None:
                    break
                taken.append(pt)
                out.append(Obj(label, pt, z, room, "map"))
    return out


def place_movables(rng: Rng, rooms: List[Room], locator: Locator, objs: List[Obj]) -> List[Obj]:
    """Each distinctive thing of :data:`tables.MOVABLE` once, in a room of one of its types (when there is one)."""
    out = []
    for label, types in tables.MOVABLE:
        cands = [r for r in rooms if r.rtype in types]
        if not cands:
            continue
        room = rng.pick(cands)
        taken = [(o.x, o.y) for o in objs if o.room is room]
        pt = sample_point(rng, room.area.polygon, CLEARANCE_M, locator.inside(room.area, room.level),
                          away=taken, min_sep=SEPARATION_M)
        if pt is not None:
            out.append(Obj(label, pt, None, room, "map"))
    return out


def _angle(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


def place_viewpoints(rng: Rng, rooms: List[Room], locator: Locator, objs: List[Obj]) -> Tuple[List[Viewpoint],
                                                                                                List[Obj]]:
    """Viewpoints and the small things they see (world objects that no object node names)."""
    by_room = {}  # type: Dict[str, List[Obj]]
    for o in objs:
        by_room.setdefault(o.room.id, []).append(o)
    vps, small = [], []   # type: List[Viewpoint], List[Obj]
    for room in rooms:
        if room.is_structural():
            continue
        accept = locator.inside(room.area, room.level)
        inside = by_room.get(room.id, [])
        n = 1 if room.area.area_m2 < 25.0 else (2 if room.area.area_m2 < 80.0 else 3)
        for _ in range(n):
            p = sample_point(rng, room.area.polygon, 0.5, accept)
            if p is None:
                break
            if inside:
                cx = sum(o.x for o in inside) / len(inside)
                cy = sum(o.y for o in inside) / len(inside)
                yaw = math.atan2(cy - p[1], cx - p[0]) if math.hypot(cx - p[0], cy - p[1]) > 0.3 else 0.0
            else:
                yaw = math.atan2(room.centre[1] - p[1], room.centre[0] - p[0])
            yaw = round(_angle(yaw + rng.uniform(-0.3, 0.3)), 3)
            seen = []   # type: List[str]
            for o in inside:
                d = math.hypot(o.x - p[0], o.y - p[1])
                if d <= VIEW_RANGE_M and abs(_angle(math.atan2(o.y - p[1], o.x - p[0]) - yaw)) <= VIEW_HALF_ANGLE:
                    if o.label not in seen:
                        seen.append(o.label)
            pool = tables.ROOM_TYPES[room.rtype]["small"]
            for k in range(2):
                if not rng.chance(0.6 if k == 0 else 0.3):
                    break
                label = rng.pick(pool)
                a = yaw + rng.uniform(-0.35, 0.35)
                d = rng.uniform(1.0, 3.0)
                q = (round(p[0] + d * math.cos(a), 3), round(p[1] + d * math.sin(a), 3))
                if label in seen or not accept(q):
                    continue
                seen.append(label)
                small.append(Obj(label, q, tables.SMALL_Z, room, "small"))
            if seen:
                vps.append(Viewpoint(p, yaw, room, rng.shuffled(seen)))
    return vps, small
