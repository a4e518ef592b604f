"""The demo map model built from the layout: areas with shared-node rings, passages, semantic nodes, OSM ids.

Positions are integer millimetres in the building-local frame (``Key``), so vertex sharing and the
"on this wall" tests are exact; polygons in metres (``poly``) serve the geometric checks.
"""
import math
from typing import Dict, List, Set, Tuple

from osmag_llm.map.geometry import signed_area

from .geodesy import Enu, fmt_deg, fmt_num
from .layout import Layout, fail

Key = Tuple[int, int]  # a position in integer millimetres, building-local frame


def mm(p):
    # type: (Tuple[float, float]) -> Key
    return (int(round(p[0] * 1000.0)), int(round(p[1] * 1000.0)))


def levels_of(raw):
    # type: (str) -> List[str]
    return [x for x in raw.split(";") if x]


def on_segment_interior(p, a, b):
    # type: (Key, Key, Key) -> bool
    """Exact (integer) test: p lies on segment a-b, strictly between the ends."""
    if p == a or p == b:
        return False
    cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
    if cross != 0:
        return False
    return min(a[0], b[0]) <= p[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= p[1] <= max(a[1], b[1])


class Area(object):
    def __init__(self, name, area_type, level, corners, parent, usage, height, code, label, desc):
        self.name = name
        self.area_type = area_type
        self.level = level
        self.levels = levels_of(level)
        self.corners = [mm(c) for c in corners]            # type: List[Key]
        if signed_area(self.corners) < 0:
            self.corners = [self.corners[0]] + list(reversed(self.corners[1:]))
        self.poly = [(k[0] / 1000.0, k[1] / 1000.0) for k in self.corners]
        self.parent = parent
        self.usage = usage
        self.height = height
        self.code = code
        self.label = label
        self.desc = desc
        self.ring = []                                     # type: List[Key]
        self.way_id = 0

    @property
    def is_room(self):
        return self.area_type == "room"

    def area_m2(self):
        return signed_area(self.corners) / 1e6


class PassageDef(object):
    def __init__(self, idx, level, frm, to, a, b, ptype):
        self.level, self.frm, self.to, self.ptype = level, frm, to, ptype
        self.a, self.b = mm(a), mm(b)
        self.name = ""
        self.way_id = 0
        self.idx = idx

    def width(self):
        return math.hypot(self.b[0] - self.a[0], self.b[1] - self.a[1]) / 1000.0


class Semantic(object):
    def __init__(self, kind, room, u, v, tags, level):
        self.kind, self.room, self.u, self.v, self.tags, self.level = kind, room, u, v, tags, level
        self.node_id = 0


class DemoMap(object):
    def __init__(self, layout):
        # type: (Layout) -> None
        self.layout = layout
        self.enu = Enu(layout.root_lat, layout.root_lon)
        self.areas = [Area(*a) for a in layout.areas]
        self.by_name = {}  # type: Dict[Tuple[str, str], Area]
        for a in self.areas:
            for lv in a.levels:
                if (a.name, lv) in self.by_name:
                    fail("area name %r is used twice on level %s" % (a.name, lv))
                self.by_name[(a.name, lv)] = a
        self.area_named = {}  # type: Dict[str, Area]
        for a in self.areas:
            self.area_named.setdefault(a.name, a)
        self.passages = [PassageDef(i, *p) for i, p in enumerate(layout.passages)]
        counters = {}  # type: Dict[str, int]
        for p in self.passages:
            counters[p.level] = counters.get(p.level, 0) + 1
            p.name = "D%s-%02d" % (p.level, counters[p.level])
        self.semantics = []  # type: List[Semantic]
        self.node_ids = {}   # type: Dict[Key, int]
        self.node_order = []  # type: List[Key]
        self.root_id = 0
        self.geo_worst = 0.0

    # ---- helpers ----
    def area(self, name, level):
        # type: (str, str) -> Area
        a = self.by_name.get((name, level))
        if a is None:
            fail("no area %r on level %s" % (name, level))
        return a

    def frame_xy(self, u, v):
        # type: (float, float) -> Tuple[float, float]
        off = self.layout.building_offset
        return u + off[0], v + off[1]

    def latlon(self, x, y):
        # type: (float, float) -> Tuple[str, str]
        lat, lon = self.enu.inverse(x, y)
        return fmt_deg(lat), fmt_deg(lon)

    def room_for(self, room):
        # type: (str) -> Area
        a = self.area_named.get(room)
        if a is None or not a.is_room or len(a.levels) != 1:
            fail("semantic node parent %r is not a single-level room" % room)
        return a

    # ---- rings ----
    def build_rings(self):
        """Each ring: the area's corners, every corner of another area on a shared level lying on one of its
        walls, and the end nodes of its own passages, in order along each wall (so neighbours share nodes)."""
        for a in self.areas:
            cand = set()  # type: Set[Key]
            for b in self.areas:
                if b is a or not set(a.levels) & set(b.levels):
                    continue
                cand.update(b.corners)
            if a.area_type != "structure":
                for p in self.passages:
                    if a.name in (p.frm, p.to) and p.level in a.levels:
                        cand.update((p.a, p.b))
            ring = []  # type: List[Key]
            n = len(a.corners)
            for i in range(n):
                c0, c1 = a.corners[i], a.corners[(i + 1) % n]
                ring.append(c0)
                inner = [k for k in cand if on_segment_interior(k, c0, c1)]
                inner.sort(key=lambda k: (k[0] - c0[0]) ** 2 + (k[1] - c0[1]) ** 2)
                ring.extend(inner)
            ring.append(ring[0])
            a.ring = ring

    # ---- semantic nodes ----
    def build_semantics(self):
        for room, name, u, v, z in self.layout.objects:
            a = self.room_for(room)
            self.semantics.append(Semantic("object", room, u, v, {
                "level": a.level, "osmAG:parent": room, "semantic_osmAG:object_name": name,
                "semantic_osmAG:z": fmt_num(z)}, a.level))
        for room, u, v, lu, lv, observed in self.layout.viewpoints:
            a = self.room_for(room)
            yaw = math.atan2(lv - v, lu - u)
            self.semantics.append(Semantic("viewpoint", room, u, v, {
                "level": a.level, "osmAG:parent": room, "semantic_osmAG:observed_object": observed,
                "semantic_osmAG:yaw": fmt_num(yaw, 4), "semantic_osmAG:z": fmt_num(self.layout.camera_z)},
                a.level))

    # ---- ids ----
    def assign_ids(self):
        """Negative ids as JOSM gives unsaved objects: root -1000, wall/door nodes below it in ring order,
        then the semantic nodes; ways from -5001 (areas, then passages)."""
        nid = -1000
        self.root_id = nid
        for a in self.areas:
            for k in a.ring:
                if k not in self.node_ids:
                    nid -= 1
                    self.node_ids[k] = nid
                    self.node_order.append(k)
        for p in self.passages:
            for k in (p.a, p.b):
                if k not in self.node_ids:
                    fail("passage %s node %s is in no area ring" % (p.name, k))
        for s in self.semantics:
            nid -= 1
            s.node_id = nid
        wid = -5000
        for a in self.areas:
            wid -= 1
            a.way_id = wid
        for p in self.passages:
            wid -= 1
            p.way_id = wid
