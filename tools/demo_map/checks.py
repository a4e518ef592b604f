"""Self-checks of the demo map built from the layout; the first failure raises LayoutError with what and where.

What is checked is listed in maps/demo_building.md ("What the generator checks before writing").
"""
import math
import re
from typing import Dict, List, Set, Tuple

from osmag_llm.map.geometry import boundary_distance, point_in_or_on, point_in_polygon

from .builder import DemoMap, levels_of, on_segment_interior
from .layout import fail


def check(m):
    # type: (DemoMap) -> None
    """Run every self-check; the first failure raises LayoutError."""
    _check_rings(m)
    _check_passages(m)
    _check_partition(m)
    _check_hierarchy(m)
    _check_semantics(m)
    _check_reachability(m)
    _check_geodesy(m)
    _check_queries(m)


def _check_rings(m):
    # type: (DemoMap) -> None
    for a in m.areas:
        if a.ring[0] != a.ring[-1]:
            fail("ring of %r is not closed" % a.name)
        distinct = a.ring[:-1]
        if len(set(distinct)) != len(distinct):
            fail("ring of %r repeats a vertex" % a.name)
        if len(set(distinct)) < 3:
            fail("ring of %r has fewer than 3 distinct points" % a.name)
        for i in range(len(a.corners)):
            c0, c1 = a.corners[i], a.corners[(i + 1) % len(a.corners)]
            if c0[0] != c1[0] and c0[1] != c1[1]:
                fail("wall %s-%s of %r is not axis-aligned (the layout uses orthogonal walls)" % (c0, c1, a.name))
        if a.is_room and not a.desc:
            fail("room %r has no description" % a.name)
        # T-junction freedom: every corner of another area on a shared level lying on a's wall is a vertex.
        for b in m.areas:
            if b is a or not set(a.levels) & set(b.levels):
                continue
            for k in b.corners:
                for i in range(len(distinct)):
                    if on_segment_interior(k, a.ring[i], a.ring[i + 1]):
                        fail("corner %s of %r lies inside a wall of %r without being its vertex" % (k, b.name, a.name))


def _check_passages(m):
    # type: (DemoMap) -> None
    names = set()  # type: Set[Tuple[str, str]]
    for p in m.passages:
        if (p.name, p.level) in names:
            fail("passage name %s repeats on level %s" % (p.name, p.level))
        names.add((p.name, p.level))
        if len(levels_of(p.level)) != 1:
            fail("passage %s must be on exactly one level" % p.name)
        w = p.width()
        if p.ptype != "open" and not 0.8 <= w <= 1.7:
            fail("door %s is %.2f m wide (doors are 0.8-1.7 m)" % (p.name, w))
        if p.ptype == "open" and w < 0.8:
            fail("opening %s is too narrow (%.2f m)" % (p.name, w))
        for end in (p.frm, p.to):
            a = m.area(end, p.level)
            if a.area_type == "structure":
                fail("passage %s connects structure %r" % (p.name, end))
            # both nodes on one wall (edge) of the area's corner polygon, and consecutive in its ring
            on_wall = False
            for i in range(len(a.corners)):
                c0, c1 = a.corners[i], a.corners[(i + 1) % len(a.corners)]
                if all(k in (c0, c1) or on_segment_interior(k, c0, c1) for k in (p.a, p.b)):
                    on_wall = True
            if not on_wall:
                fail("passage %s does not lie on a wall of %r" % (p.name, end))
            ring = a.ring[:-1]
            if p.a not in ring or p.b not in ring:
                fail("passage %s nodes are not vertices of %r" % (p.name, end))
            i, j = ring.index(p.a), ring.index(p.b)
            if (i - j) % len(ring) not in (1, len(ring) - 1):
                fail("passage %s nodes are not consecutive in the ring of %r" % (p.name, end))
        if p.frm == p.to:
            fail("passage %s connects %r to itself" % (p.name, p.frm))


def _check_partition(m):
    # type: (DemoMap) -> None
    """On each level, the level's rooms (incl. multi-level ones) tile the floor outline exactly."""
    for lv in ("1", "2"):
        floor = m.area("floor_%s" % lv, lv)
        rooms = [a for a in m.areas if a.is_room and lv in a.levels]
        outside = [a for a in m.areas if a.area_type == "outside" and lv in a.levels]
        total = sum(r.area_m2() for r in rooms)
        if abs(total - floor.area_m2()) > 1e-6:
            fail("rooms on level %s cover %.3f m2, the floor %.3f m2" % (lv, total, floor.area_m2()))
        x = -5.875
        while x < 35.0:
            y = -5.875
            while y < 20.0:
                hits = [r.name for r in rooms if point_in_polygon((x, y), r.poly)]
                in_floor = point_in_polygon((x, y), floor.poly)
                if in_floor and len(hits) != 1:
                    fail("level %s point (%.3f, %.3f) lies in %d rooms %s" % (lv, x, y, len(hits), hits))
                if not in_floor and hits:
                    fail("level %s point (%.3f, %.3f) is in %s but outside the floor" % (lv, x, y, hits))
                if in_floor and any(point_in_polygon((x, y), o.poly) for o in outside):
                    fail("an outside area overlaps floor %s" % lv)
                y += 0.25
            x += 0.25


def _check_hierarchy(m):
    # type: (DemoMap) -> None
    for a in m.areas:
        if a.parent is None:
            if a.area_type == "room":
                fail("room %r has no parent" % a.name)
            continue
        parents = [m.by_name.get((a.parent, lv)) for lv in a.levels]
        if any(p is None for p in parents):
            fail("parent %r of %r is missing on one of its levels" % (a.parent, a.name))
        for p in parents:
            if p.area_type != "structure":
                fail("parent %r of %r is not a structure" % (a.parent, a.name))
            if not all(point_in_or_on((x, y), p.poly, 1e-9)
                       for x, y in a.poly):
                fail("%r is not inside its parent %r" % (a.name, a.parent))
        if a.is_room and len(a.levels) == 1 and a.parent != "floor_%s" % a.level:
            fail("room %r on level %s must have parent floor_%s" % (a.name, a.level, a.level))
        if a.is_room and len(a.levels) > 1 and a.parent != m.layout.building:
            fail("multi-level room %r must have parent %s" % (a.name, m.layout.building))


def _check_semantics(m):
    # type: (DemoMap) -> None
    seen = {}  # type: Dict[Tuple[str, int, int], str]
    n_obj = n_vp = 0
    vp_rooms = set()  # type: Set[str]
    obj_rooms = set()  # type: Set[str]
    for s in m.semantics:
        a = m.room_for(s.room)
        d = boundary_distance((s.u, s.v), a.poly)
        if not point_in_polygon((s.u, s.v), a.poly):
            fail("%s at (%.2f, %.2f) lies outside its room %r" % (s.kind, s.u, s.v, s.room))
        key = (s.level, int(round(s.u * 1000)), int(round(s.v * 1000)))
        if key in seen:
            fail("two semantic nodes at (%.2f, %.2f) on level %s" % (s.u, s.v, s.level))
        seen[key] = s.room
        if s.kind == "object":
            n_obj += 1
            obj_rooms.add(s.room)
            if d < 0.1:
                fail("object %r is %.2f m from a wall of %r (>= 0.1 m)" % (
                    s.tags["semantic_osmAG:object_name"], d, s.room))
        else:
            n_vp += 1
            vp_rooms.add(s.room)
            if d < 0.5:
                fail("viewpoint at (%.2f, %.2f) is %.2f m from a wall of %r (>= 0.5 m)" % (s.u, s.v, d, s.room))
            items = [x.strip() for x in s.tags["semantic_osmAG:observed_object"].split(",")]
            if not 8 <= len(items) <= 20 or any(not x for x in items) or len(set(items)) != len(items):
                fail("viewpoint in %r lists %d items (8-20, distinct, non-empty)" % (s.room, len(items)))
    for room, u, v, lu, lv, _ in m.layout.viewpoints:
        if math.hypot(lu - u, lv - v) < 0.5:
            fail("viewpoint in %r looks at a point too close to it" % room)
    if n_obj < 40 or n_vp < 15:
        fail("need >= 40 object nodes and >= 15 viewpoints (have %d, %d)" % (n_obj, n_vp))
    rooms = [a for a in m.areas if a.is_room]
    if not any(r.name not in obj_rooms and r.name not in vp_rooms and len(r.levels) == 1
               and r.usage != "corridor" for r in rooms):
        fail("need one room without semantic nodes")


def _check_reachability(m):
    # type: (DemoMap) -> None
    rooms = [a for a in m.areas if a.is_room]
    adj = {}  # type: Dict[str, Set[str]]
    doors = {}  # type: Dict[str, int]
    for p in m.passages:
        adj.setdefault(p.frm, set()).add(p.to)
        adj.setdefault(p.to, set()).add(p.frm)
        doors[p.frm] = doors.get(p.frm, 0) + 1
        doors[p.to] = doors.get(p.to, 0) + 1
    seen = {m.layout.entry_room}
    todo = [m.layout.entry_room]
    while todo:
        cur = todo.pop()
        for nxt in sorted(adj.get(cur, ())):
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    for r in rooms:
        if r.name not in seen:
            fail("room %r is not reachable from the %s" % (r.name, m.layout.entry_room))
    # per level through that level's passages only: every room reaches its level's corridor
    for lv in ("1", "2"):
        corridor = "%sF corridor" % lv
        ladj = {}  # type: Dict[str, Set[str]]
        for p in m.passages:
            if p.level == lv:
                ladj.setdefault(p.frm, set()).add(p.to)
                ladj.setdefault(p.to, set()).add(p.frm)
        seen = {corridor}
        todo = [corridor]
        while todo:
            cur = todo.pop()
            for nxt in sorted(ladj.get(cur, ())):
                if nxt not in seen:
                    seen.add(nxt)
                    todo.append(nxt)
        for r in rooms:
            if lv in r.levels and r.name not in seen:
                fail("room %r does not reach %s on level %s" % (r.name, corridor, lv))
    if not any(doors.get(r.name, 0) >= 2 and len(r.levels) == 1 for r in rooms):
        fail("need a room with two doors")
    inner, via = m.layout.through_room
    if adj.get(inner) != {via}:
        fail("%r must be reachable only through %r" % (inner, via))
    for name in ("stairs", "elevator"):
        for lv in ("1", "2"):
            if not any(p.level == lv and name in (p.frm, p.to) and "%sF corridor" % lv in (p.frm, p.to)
                       for p in m.passages):
                fail("%s has no passage to the corridor on level %s" % (name, lv))


def _check_geodesy(m):
    # type: (DemoMap) -> None
    worst = 0.0
    for k in m.node_order + [None]:  # None = root
        x, y = (0.0, 0.0) if k is None else m.frame_xy(k[0] / 1000.0, k[1] / 1000.0)
        lat, lon = m.latlon(x, y)
        e, n = m.enu.forward(float(lat), float(lon))
        worst = max(worst, math.hypot(e - x, n - y))
    for s in m.semantics:
        x, y = m.frame_xy(s.u, s.v)
        lat, lon = m.latlon(x, y)
        e, n = m.enu.forward(float(lat), float(lon))
        worst = max(worst, math.hypot(e - x, n - y))
    if worst >= 1e-3:
        fail("lat/lon round trip error %.6f m >= 1 mm" % worst)
    m.geo_worst = worst
    # and the inverse is more than a spherical approximation: compare against one at the far corner
    x, y = m.frame_xy(30.0, 16.0)
    lat, lon = m.enu.inverse(x, y)
    e, n = m.enu.forward(lat, lon)
    if math.hypot(e - x, n - y) > 1e-6:
        fail("ENU inverse is inaccurate")


def all_text(m):
    # type: (DemoMap) -> List[str]
    """Every name, description, usage, object name and viewpoint list, lower-case."""
    out = []
    for a in m.areas:
        out += [a.name, a.desc or "", a.usage or ""]
    for p in m.passages:
        out.append(p.name)
    for s in m.semantics:
        out += [v for k, v in s.tags.items() if k in ("semantic_osmAG:object_name",
                                                      "semantic_osmAG:observed_object")]
    return [t.lower() for t in out]


def _check_queries(m):
    # type: (DemoMap) -> None
    objects_in = {}  # type: Dict[str, Set[str]]
    for s in m.semantics:
        if s.kind == "object":
            objects_in.setdefault(s.tags["semantic_osmAG:object_name"], set()).add(s.room)
    vp_lists = [(s.room, s.tags["semantic_osmAG:observed_object"].lower()) for s in m.semantics
                if s.kind == "viewpoint"]
    texts = all_text(m)
    non_vp_text = [a.name.lower() for a in m.areas] + [(a.desc or "").lower() for a in m.areas] + \
        [o.lower() for o in objects_in]
    kinds = {}  # type: Dict[str, int]
    seen_q = set()  # type: Set[str]
    for q, kind, obj, rooms, level in m.layout.queries:
        kinds[kind] = kinds.get(kind, 0) + 1
        if q in seen_q:
            fail("query %r repeats" % q)
        seen_q.add(q)
        if not rooms or len(set(rooms)) != len(rooms):
            fail("query %r: rooms must be non-empty and distinct" % q)
        for r in rooms:
            a = m.area_named.get(r)
            if a is None or not a.is_room:
                fail("query %r names unknown room %r" % (q, r))
        if level is not None and level not in ("1", "2"):
            fail("query %r: bad level %r" % (q, level))
        pat = re.compile(r"\b" + re.escape(obj.lower()) + r"(s|es)?\b")
        if kind == "static":
            if set(rooms) != objects_in.get(obj, set()):
                fail("static query %r: rooms %s != rooms holding %r %s" % (
                    q, rooms, obj, sorted(objects_in.get(obj, set()))))
        elif kind == "constrained":
            if len(rooms) != 1 or rooms[0] not in objects_in.get(obj, set()):
                fail("constrained query %r: %r is not in %s" % (q, obj, rooms))
            if level is None or m.area_named[rooms[0]].level != level:
                fail("constrained query %r: level must be the room's level" % q)
            same = [r for r in objects_in[obj] if m.area_named[r].level == level]
            if ("floor" in q or "level" in q) and "room" not in q and "office" not in q and same != rooms:
                fail("constrained query %r: %r is on level %s in %s" % (q, obj, level, sorted(same)))
        elif kind == "viewpoint_only":
            if any(obj.lower() in t for t in non_vp_text):
                fail("viewpoint_only %r appears outside viewpoint lists" % obj)
            listed = {r for r, t in vp_lists if pat.search(t)}
            if set(rooms) != listed:
                fail("viewpoint_only %r: rooms %s != rooms whose viewpoints list it %s" % (
                    obj, rooms, sorted(listed)))
        elif kind == "unmapped":
            if any(obj.lower() in t for t in texts):
                fail("unmapped %r appears in the map" % obj)
        else:
            fail("query %r has unknown kind %r" % (q, kind))
    need = {"static": 20, "constrained": 10, "viewpoint_only": 10, "unmapped": 10}
    for k, n in need.items():
        if kinds.get(k, 0) < n:
            fail("need >= %d %s queries (have %d)" % (n, k, kinds.get(k, 0)))

