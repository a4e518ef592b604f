"""Read the demo building's layout data (tools/demo_map/layout.json) into plain tuples the builder consumes.

The file's own ``_about`` entry describes every field. Errors name the file, the entry and the field; a field
that is unknown, missing or of the wrong type is an error (a typo must not silently drop a door or a room).
"""
import json
import os
from typing import Any, Dict, List, Optional, Tuple

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_LAYOUT = os.path.join(HERE, "layout.json")

Pt = Tuple[float, float]
_NUM = (int, float)


class LayoutError(Exception):
    """The layout data, or the map built from it, breaks a rule; the message says which entry and why."""


def fail(msg):
    # type: (str) -> None
    raise LayoutError(msg)


def rect(u0, v0, u1, v1):
    # type: (float, float, float, float) -> List[Pt]
    return [(u0, v0), (u1, v0), (u1, v1), (u0, v1)]


class Layout(object):
    """The layout as tuples (building-local metres):

    areas:      (name, areaType, level, corners, parent, usage, height, code, label point or None, description)
    passages:   (level, from, to, (u0, v0), (u1, v1), passage_type)
    objects:    (room, object name, u, v, z)
    viewpoints: (room, u, v, look-at u, look-at v, observed objects)
    queries:    (query, kind, object, rooms, level or None)
    """

    def __init__(self, path=DEFAULT_LAYOUT):
        # type: (str) -> None
        self.path = path
        try:
            with open(path, encoding="utf-8") as f:
                d = json.load(f)
        except (IOError, OSError) as e:
            fail("%s: cannot read: %s" % (path, e))
        except ValueError as e:
            fail("%s: not valid JSON: %s" % (path, e))
        self._where = path
        if not isinstance(d, dict):
            fail("%s: the top level must be an object" % path)
        _keys(d, path, {"_about", "root_lat", "root_lon", "building_offset", "floor_height", "camera_z",
                        "building", "through_room", "entry_room", "shapes", "areas", "passages", "objects",
                        "viewpoints", "queries"}, optional={"_about"})
        self.root_lat = _num(d, "root_lat", path)
        self.root_lon = _num(d, "root_lon", path)
        self.building_offset = _pt(d, "building_offset", path)
        self.floor_height = _num(d, "floor_height", path)
        self.camera_z = _num(d, "camera_z", path)
        self.building = _str(d, "building", path)
        through = d["through_room"]
        if not (isinstance(through, list) and len(through) == 2 and all(isinstance(x, str) for x in through)):
            fail("%s: through_room must be [room, the only room it is reachable through]" % path)
        self.through_room = (through[0], through[1])
        self.entry_room = _str(d, "entry_room", path)
        shapes = _get(d, "shapes", dict, path)
        self.shapes = {}  # type: Dict[str, List[Pt]]
        for name, s in shapes.items():
            where = "%s: shapes.%s" % (path, name)
            _keys(s, where, {"corners", "note"}, optional={"note"})
            self.shapes[name] = _corners(s, "corners", where)
        self.areas = [self._area(i, a) for i, a in enumerate(_get(d, "areas", list, path))]
        self.passages = [self._passage(i, p) for i, p in enumerate(_get(d, "passages", list, path))]
        self.objects = [self._object(i, o) for i, o in enumerate(_get(d, "objects", list, path))]
        self.viewpoints = [self._viewpoint(i, v) for i, v in enumerate(_get(d, "viewpoints", list, path))]
        self.queries = [self._query(i, q) for i, q in enumerate(_get(d, "queries", list, path))]

    def _area(self, i, a):
        where = "%s: areas[%d]" % (self.path, i)
        _keys(a, where, {"name", "type", "level", "rect", "corners", "shape", "parent", "usage", "floors", "code",
                         "label", "description", "note"}, optional={"rect", "corners", "shape", "note"})
        name = _str(a, "name", where)
        where = "%s (%s)" % (where, name)
        given = [k for k in ("rect", "corners", "shape") if k in a]
        if len(given) != 1:
            fail("%s: give exactly one of rect, corners, shape (got %s)" % (where, given or "none"))
        if "rect" in a:
            r = a["rect"]
            if not (isinstance(r, list) and len(r) == 4 and all(_is_num(x) for x in r)):
                fail("%s: rect must be [u0, v0, u1, v1]" % where)
            corners = rect(*r)
        elif "corners" in a:
            corners = _corners(a, "corners", where)
        else:
            shape = _str(a, "shape", where)
            if shape not in self.shapes:
                fail("%s: unknown shape %r (shapes: %s)" % (where, shape, ", ".join(sorted(self.shapes))))
            corners = self.shapes[shape]
        floors = a["floors"]
        if floors is not None and not (isinstance(floors, int) and floors > 0):
            fail("%s: floors must be a positive integer or null" % where)
        height = None if floors is None else floors * self.floor_height
        label = None if a["label"] is None else _pt(a, "label", where)
        return (name, _str(a, "type", where), _str(a, "level", where), corners, _opt_str(a, "parent", where),
                _opt_str(a, "usage", where), height, _str(a, "code", where), label,
                _opt_str(a, "description", where))

    def _passage(self, i, p):
        where = "%s: passages[%d]" % (self.path, i)
        _keys(p, where, {"level", "from", "to", "a", "b", "type", "note"}, optional={"note"})
        return (_str(p, "level", where), _str(p, "from", where), _str(p, "to", where), _pt(p, "a", where),
                _pt(p, "b", where), _str(p, "type", where))

    def _object(self, i, o):
        where = "%s: objects[%d]" % (self.path, i)
        _keys(o, where, {"room", "name", "u", "v", "z", "note"}, optional={"note"})
        return (_str(o, "room", where), _str(o, "name", where), _num(o, "u", where), _num(o, "v", where),
                _num(o, "z", where))

    def _viewpoint(self, i, v):
        where = "%s: viewpoints[%d]" % (self.path, i)
        _keys(v, where, {"room", "u", "v", "look_at", "observed", "note"}, optional={"note"})
        lu, lv = _pt(v, "look_at", where)
        return (_str(v, "room", where), _num(v, "u", where), _num(v, "v", where), lu, lv,
                _str(v, "observed", where))

    def _query(self, i, q):
        where = "%s: queries[%d]" % (self.path, i)
        _keys(q, where, {"query", "kind", "object", "rooms", "level", "note"}, optional={"note"})
        rooms = q["rooms"]
        if not (isinstance(rooms, list) and all(isinstance(r, str) for r in rooms)):
            fail("%s: rooms must be a list of room names" % where)
        return (_str(q, "query", where), _str(q, "kind", where), _str(q, "object", where), list(rooms),
                _opt_str(q, "level", where))


def _keys(d, where, allowed, optional=frozenset()):
    # type: (Any, str, set, Any) -> None
    if not isinstance(d, dict):
        fail("%s: must be an object" % where)
    unknown = sorted(set(d) - set(allowed))
    if unknown:
        fail("%s: unknown field(s) %s" % (where, ", ".join(unknown)))
    missing = sorted(set(allowed) - set(optional) - set(d))
    if missing:
        fail("%s: missing field(s) %s" % (where, ", ".join(missing)))


def _get(d, key, typ, where):
    v = d[key]
    if not isinstance(v, typ):
        fail("%s: %s must be a JSON %s" % (where, key, "list" if typ is list else "object"))
    return v


def _is_num(v):
    # type: (Any) -> bool
    return isinstance(v, _NUM) and not isinstance(v, bool)


def _num(d, key, where):
    # type: (Dict[str, Any], str, str) -> float
    v = d[key]
    if not _is_num(v):
        fail("%s: %s must be a number, not %r" % (where, key, v))
    return v


def _str(d, key, where):
    # type: (Dict[str, Any], str, str) -> str
    v = d[key]
    if not isinstance(v, str):
        fail("%s: %s must be a string, not %r" % (where, key, v))
    return v


def _opt_str(d, key, where):
    # type: (Dict[str, Any], str, str) -> Optional[str]
    return None if d[key] is None else _str(d, key, where)


def _pt(d, key, where):
    # type: (Dict[str, Any], str, str) -> Pt
    v = d[key]
    if not (isinstance(v, list) and len(v) == 2 and all(_is_num(x) for x in v)):
        fail("%s: %s must be [u, v] in metres, not %r" % (where, key, v))
    return (v[0], v[1])


def _corners(d, key, where):
    # type: (Dict[str, Any], str, str) -> List[Pt]
    v = d[key]
    if not isinstance(v, list) or len(v) < 3:
        fail("%s: %s must be a list of >= 3 [u, v] corners" % (where, key))
    return [_pt({key: c}, key, where) for c in v]
