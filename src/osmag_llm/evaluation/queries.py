"""Query sets: load and validate the ground-truth format of ``maps/demo_building_queries.json``.

A query file is a JSON list of entries::

    {"query": "pillow in the lounge on floor 1", "kind": "constrained", "object": "pillow",
     "rooms": ["lounge"], "level": "1"}
    {"query": "find the kettle", "kind": "relocated", "object": "kettle", "rooms": [{"name": "pantry", "level": "1"}],
     "goals": ["ocf410c"], "stale": ["ocf410c"]}

* ``query`` (non-empty string): what the user says;
* ``kind``: ``static`` (mapped as object node(s)), ``constrained`` (object + room and/or floor),
  ``viewpoint_only`` (named only in viewpoint lists), ``unmapped`` (named nowhere in the map) or ``relocated``
  (mapped, but moved since: its nodes in the map are stale);
* ``object`` (non-empty string): the object itself (used by the node-level hit; a display label otherwise);
* ``rooms`` (non-empty list of distinct entries): acceptable rooms, best first; each a room name, or
  ``{"name": NAME, "level": LEVEL}`` to pin a name that is used on several levels;
* ``level`` (optional string, or a number written as a string): the level the right room must be on;
* ``goals`` (optional non-empty list of distinct non-empty strings): the world-object ids that end a search
  (``osmag_llm.sim.world`` ids; without it a search is ended by any world object whose label names ``object``);
* ``stale`` (optional list of node stable ids, ``relocated`` only): the map's nodes of the object that are out of
  date.

Unknown fields are errors (a typo such as ``"room"`` would otherwise silently drop the ground truth).  Every error
is a :class:`QueryFileError` (a ``ValueError``) naming the file, the entry (0-based index and its query) and the
field.
"""
import json
from typing import Any, Dict, List, Optional, Sequence

KINDS = ("static", "constrained", "viewpoint_only", "unmapped", "relocated")
_FIELDS = ("query", "kind", "object", "rooms", "level", "goals", "stale")


class QueryFileError(ValueError):
    """A query file that cannot be used: ``file: entry N ('query'): field 'x': what``."""


class Query(object):
    """One entry.  ``rooms``: the acceptable room names; ``room_specs``: ``(name, level or None)`` per room (the
    level of a ``{name, level}`` entry); ``goals`` / ``stale``: lists (empty when absent)."""
    __slots__ = ("query", "kind", "object", "rooms", "room_specs", "level", "goals", "stale", "index", "_raw_rooms")

    def __init__(self, query: str, kind: str, object: str, rooms: Sequence[Any], level: Optional[str] = None,
                 index: int = -1, goals: Sequence[str] = (), stale: Sequence[str] = ()):
        self.query = query
        self.kind = kind
        self.object = object
        self._raw_rooms = [dict(r) if isinstance(r, dict) else r for r in rooms]
        self.room_specs = [(r["name"], str(r["level"])) if isinstance(r, dict) else (r, None) for r in rooms]
        self.rooms = [n for n, _ in self.room_specs]
        self.level = level
        self.goals = list(goals)
        self.stale = list(stale)
        self.index = index

    def to_dict(self) -> Dict[str, Any]:
        d = {"query": self.query, "kind": self.kind, "object": self.object,
             "rooms": [dict(r) if isinstance(r, dict) else r for r in self._raw_rooms]}
        if self.level is not None:
            d["level"] = self.level
        if self.goals:
            d["goals"] = list(self.goals)
        if self.stale:
            d["stale"] = list(self.stale)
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


def _strings(v: Any):
    """Every string in a field's value (a string, or lists / room objects of them)."""
    if isinstance(v, str):
        yield v
    elif isinstance(v, list):
        for x in v:
            for t in _strings(x):
                yield t
    elif isinstance(v, dict):
        for x in v.values():
            for t in _strings(x):
                yield t


def _check_text(w: str, e: dict) -> None:
    """Every text of the entry encodes as UTF-8 (JSON's "\\ud800" decodes to a lone surrogate, which does not)."""
    for key, v in e.items():
        for t in _strings(v):
            try:
                t.encode("utf-8")
            except UnicodeEncodeError as err:
                raise QueryFileError("%s: field %r: %r holds %r, not a character (a lone surrogate)"
                                     % (w, key, t, t[err.start]))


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
        _check_text(w, e)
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
        keys = []
        for r in rooms:
            if isinstance(r, dict):
                bad = sorted(k for k in r if k not in ("name", "level"))
                if bad or not _nonempty_str(r.get("name")) or "level" not in r:
                    raise QueryFileError("%s: field 'rooms': a room object is {\"name\": NAME, \"level\": LEVEL}, "
                                         "got %r" % (w, r))
                lv = r["level"]
                if isinstance(lv, bool) or not isinstance(lv, (str, int, float)) or not str(lv).strip():
                    raise QueryFileError("%s: field 'rooms': level of %r must be a string such as \"1\"" % (w, r))
                keys.append((r["name"], str(lv).strip()))
            elif not _nonempty_str(r):
                raise QueryFileError("%s: field 'rooms': every room must be a non-empty string or "
                                     "{\"name\", \"level\"}, got %r" % (w, r))
            else:
                keys.append((r, None))
        if len(set(keys)) != len(keys):
            raise QueryFileError("%s: field 'rooms': repeated room name in %r" % (w, rooms))
        level = e.get("level")
        if level is not None:
            if isinstance(level, bool) or not isinstance(level, (str, int, float)):
                raise QueryFileError("%s: field 'level': must be a string such as \"1\", got %r" % (w, level))
            level = ("%g" % level) if not isinstance(level, str) else level.strip()
            if not level:
                raise QueryFileError("%s: field 'level': empty" % w)
        lists = {}
        for key in ("goals", "stale"):
            v = e.get(key)
            if v is None:
                lists[key] = []
                continue
            if not isinstance(v, list) or not v or not all(_nonempty_str(x) for x in v):
                raise QueryFileError("%s: field %r: must be a non-empty list of ids, got %r" % (w, key, v))
            if len(set(v)) != len(v):
                raise QueryFileError("%s: field %r: repeated id in %r" % (w, key, v))
            lists[key] = [x.strip() for x in v]
        if lists["stale"] and e["kind"] != "relocated":
            raise QueryFileError("%s: field 'stale': only a 'relocated' query has stale nodes" % w)
        rooms = [{"name": r["name"], "level": str(r["level"]).strip()} if isinstance(r, dict) else r for r in rooms]
        out.append(Query(e["query"], e["kind"], e["object"], rooms, level, i, lists["goals"], lists["stale"]))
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
    named = set((a.name, lv) for a in m.areas.values() if a.name for lv in a.levels)
    levels = set()
    for lv in m.levels():
        levels.update(str(lv).split(";"))
    nodes = set(sn.sid for sn in m.semantic_nodes.values())
    for q in queries:
        w = "%s: entry %d (%r)" % (source, q.index, q.query)
        for r, lv in q.room_specs:
            if r not in names:
                raise QueryFileError("%s: field 'rooms': %r is not an area name of the map" % (w, r))
            if lv is not None and (r, lv) not in named:
                raise QueryFileError("%s: field 'rooms': the map has no area %r on level %s" % (w, r, lv))
        if q.level is not None and q.level not in levels:
            raise QueryFileError("%s: field 'level': %r is not a level of the map (%s)"
                                 % (w, q.level, ", ".join(sorted(levels))))
        for sid in q.stale:
            if sid not in nodes:
                raise QueryFileError("%s: field 'stale': %r is not a semantic node of the map" % (w, sid))
