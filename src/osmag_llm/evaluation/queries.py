"""Query sets: load and validate the ground-truth format of ``maps/demo_building_queries.json``.

A query file is a JSON list of entries::

    {"query": "pillow in the lounge on floor 1", "kind": "constrained", "object": "pillow",
     "rooms": ["lounge"], "level": "1"}

* ``query`` (non-empty string): what the user says;
* ``kind``: ``static`` (mapped as object node(s)), ``constrained`` (object + room and/or floor),
  ``viewpoint_only`` (named only in viewpoint lists) or ``unmapped`` (named nowhere in the map);
* ``object`` (non-empty string): the object itself (used by the node-level hit);
* ``rooms`` (non-empty list of distinct non-empty strings): acceptable room names, best first;
* ``level`` (optional string, or a number written as a string): the level the right room must be on.

Unknown fields are errors (a typo such as ``"room"`` would otherwise silently drop the ground truth).  Every error
is a :class:`QueryFileError` (a ``ValueError``) naming the file, the entry (0-based index and its query) and the
field.
"""
import json
from typing import Any, Dict, List, Optional, Sequence

KINDS = ("static", "constrained", "viewpoint_only", "unmapped")
_FIELDS = ("query", "kind", "object", "rooms", "level")


class QueryFileError(ValueError):
    """A query file that cannot be used: ``file: entry N ('query'): field 'x': what``."""


class Query(object):
    __slots__ = ("query", "kind", "object", "rooms", "level", "index")

    def __init__(self, query: str, kind: str, object: str, rooms: Sequence[str], level: Optional[str] = None,
                 index: int = -1):
        self.query = query
        self.kind = kind
        self.object = object
        self.rooms = list(rooms)
        self.level = level
        self.index = index

    def to_dict(self) -> Dict[str, Any]:
        d = {"query": self.query, "kind": self.kind, "object": self.object, "rooms": list(self.rooms)}
        if self.level is not None:
            d["level"] = self.level
        return d

    def __repr__(self) -> str:
        return "Query(%r, kind=%r, rooms=%r%s)" % (self.query, self.kind, self.rooms,
                                                  ", level=%r" % self.level if self.level is not None else "")

    def __eq__(self, other) -> bool:
        return isinstance(other, Query) and self.to_dict() == other.to_dict()


def _where(src: str, i: int, entry: Any) -> str:
    q = entry.get("query") if isinstance(entry, dict) else None
    return "%s: entry %d%s" % (src, i, " (%r)" % q if isinstance(q, str) and q.strip() else "")


def _nonempty_str(v: Any) -> bool:
    return isinstance(v, str) and bool(v.strip())


def parse_queries(data: Any, source: str = "<queries>") -> List[Query]:
    """Validate already-parsed JSON ``data`` (a list of entries) and return the queries in file order."""
    if not isinstance(data, list):
        raise QueryFileError("%s: expected a JSON list of query entries, got %s" % (source, type(data).__name__))
    if not data:
        raise QueryFileError("%s: no queries" % source)
    out = []  # type: List[Query]
    for i, e in enumerate(data):
        w = _where(source, i, e)
        if not isinstance(e, dict):
            raise QueryFileError("%s: expected an object, got %s" % (w, type(e).__name__))
        for key in e:
            if key not in _FIELDS:
                raise QueryFileError("%s: field %r: unknown field (allowed: %s)" % (w, key, ", ".join(_FIELDS)))
        for key in ("query", "kind", "object", "rooms"):
            if key not in e:
                raise QueryFileError("%s: field %r: missing" % (w, key))
        for key in ("query", "object"):
            if not _nonempty_str(e[key]):
                raise QueryFileError("%s: field %r: must be a non-empty string, got %r" % (w, key, e[key]))
        if e["kind"] not in KINDS:
            raise QueryFileError("%s: field 'kind': %r is not one of %s" % (w, e["kind"], ", ".join(KINDS)))
        rooms = e["rooms"]
        if not isinstance(rooms, list) or not rooms:
            raise QueryFileError("%s: field 'rooms': must be a non-empty list of room names, got %r" % (w, rooms))
        for r in rooms:
            if not _nonempty_str(r):
                raise QueryFileError("%s: field 'rooms': every room must be a non-empty string, got %r" % (w, r))
        if len(set(rooms)) != len(rooms):
            raise QueryFileError("%s: field 'rooms': repeated room name in %r" % (w, rooms))
        level = e.get("level")
        if level is not None:
            if isinstance(level, bool) or not isinstance(level, (str, int, float)):
                raise QueryFileError("%s: field 'level': must be a string such as \"1\", got %r" % (w, level))
            level = ("%g" % level) if not isinstance(level, str) else level.strip()
            if not level:
                raise QueryFileError("%s: field 'level': empty" % w)
        out.append(Query(e["query"], e["kind"], e["object"], rooms, level, i))
    return out


def load_queries(path: str) -> List[Query]:
    """Read and validate a query file; raises :class:`QueryFileError` (unreadable file, bad JSON, bad entry)."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except (OSError, UnicodeDecodeError) as e:
        raise QueryFileError("%s: cannot read: %s" % (path, e))
    try:
        data = json.loads(text)
    except ValueError as e:
        raise QueryFileError("%s: not valid JSON: %s" % (path, e))
    return parse_queries(data, path)


def check_against_map(queries: Sequence[Query], m, source: str = "<queries>") -> None:
    """Every acceptable room must name an area of the map ``m`` (an OsmagMap) and every level must be one of its
    levels; raises :class:`QueryFileError` naming the first bad entry."""
    names = set(a.name for a in m.areas.values() if a.name)
    levels = set()
    for lv in m.levels():
        levels.update(str(lv).split(";"))
    for q in queries:
        w = "%s: entry %d (%r)" % (source, q.index, q.query)
        for r in q.rooms:
            if r not in names:
                raise QueryFileError("%s: field 'rooms': %r is not an area name of the map" % (w, r))
        if q.level is not None and q.level not in levels:
            raise QueryFileError("%s: field 'level': %r is not a level of the map (%s)"
                                 % (w, q.level, ", ".join(sorted(levels))))
