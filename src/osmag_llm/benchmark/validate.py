"""The generator's self-check against the map it wrote (reloaded from its bytes): a failure is a generator bug and
stops the run with a :class:`BenchmarkError` naming the object or query.

Checked: every thing (mapped, moved-to, never mapped, small) lies in its room (the smallest area there, as the map
model resolves it); every object / viewpoint node resolved to the room it was placed in, with its label; every query
has goals that are world objects of its label, in its rooms, and its rooms exist on their levels; ``relocated``:
stale ids are object nodes of the label in another room than the goal; ``unmapped``: the label is named by no node
and no viewpoint item; ``viewpoint_only``: named by a viewpoint item and by no object node; ``static`` /
``constrained``: every goal is an unmoved, not removed mapped object.
"""
from typing import Dict, List, Sequence

from ..evaluation.metrics import label_matches
from .content import Obj, Viewpoint
from .errors import BenchmarkError


def _where_now(o: Obj):
    if o.moved_to is not None:
        room, p, _ = o.moved_to
        return room, p
    return o.room, (o.x, o.y)


def validate(m, mapped: Sequence[Obj], small: Sequence[Obj], added: Sequence[Obj],
             vps: Sequence[Viewpoint], queries: List[Dict]) -> None:
    nodes = {sn.id: sn for sn in m.semantic_nodes.values()}
    for o in list(mapped) + list(small) + list(added):
        room, p = _where_now(o)
        a = m.area_at(p, room.level)
        if a is None or a.id != room.id:
            raise BenchmarkError("generator check: %s %r at (%.2f, %.2f) level %s is not in room %s (%s)"
                                 % (o.id, o.label, p[0], p[1], room.level, room.name,
                                    a.label() if a is not None else "no area"))
    for o in mapped:
        sn = nodes.get(o.osm_id)
        if sn is None or sn.kind != "object" or sn.label != o.label or sn.room != o.room.id:
            raise BenchmarkError("generator check: object node of %r (%s) did not resolve to room %s"
                                 % (o.label, o.osm_id, o.room.name))
    for v in vps:
        sn = nodes.get(v.osm_id)
        if sn is None or sn.kind != "viewpoint" or sn.room != v.room.id or sn.observed != v.observed:
            raise BenchmarkError("generator check: viewpoint %s did not resolve to room %s with %r"
                                 % (v.osm_id, v.room.name, v.label))
    world = {}  # type: Dict[str, Obj]
    for o in list(mapped) + list(small) + list(added):
        if not o.removed:
            world[o.id] = o
    by_sid = {o.id: o for o in mapped}
    node_labels = [sn.label for sn in m.semantic_nodes.values() if sn.kind == "object"]
    vp_items = [it for sn in m.semantic_nodes.values() if sn.kind == "viewpoint" for it in sn.observed]
    area_keys = set((a.name, lv) for a in m.areas.values() for lv in a.levels)
    for i, q in enumerate(queries):
        w = "generator check: query %d (%r, %s)" % (i, q["query"], q["kind"])
        if not q["goals"] or not q["rooms"]:
            raise BenchmarkError("%s: no goal or no room" % w)
        rooms_q = set((r["name"], r["level"]) for r in q["rooms"])
        if not rooms_q <= area_keys:
            raise BenchmarkError("%s: a room is not an area of the map: %r" % (w, q["rooms"]))
        for gid in q["goals"]:
            o = world.get(gid)
            if o is None or o.label != q["object"]:
                raise BenchmarkError("%s: goal %s is not a world object %r" % (w, gid, q["object"]))
            room, _ = _where_now(o)
            if (room.name, room.level) not in rooms_q:
                raise BenchmarkError("%s: goal %s is in %s, not in the query's rooms" % (w, gid, room.name))
            if "level" in q and room.level != q["level"]:
                raise BenchmarkError("%s: goal %s is on level %s" % (w, gid, room.level))
            if q["kind"] in ("static", "constrained") and (o.source != "map" or o.moved_to is not None):
                raise BenchmarkError("%s: goal %s is not where the map has it" % (w, gid))
        if q["kind"] == "relocated":
            for sid in q.get("stale", []):
                o = by_sid.get(sid)
                if o is None or o.label != q["object"] or o.moved_to is None or o.moved_to[0] is o.room:
                    raise BenchmarkError("%s: stale node %s is not a moved object node of the label" % (w, sid))
        if q["kind"] == "unmapped" and any(label_matches(q["object"], x) for x in node_labels + vp_items):
            raise BenchmarkError("%s: the never-mapped label is named in the map" % w)
        if q["kind"] == "viewpoint_only":
            if not any(label_matches(q["object"], x) for x in vp_items) or \
                    any(label_matches(q["object"], x) for x in node_labels):
                raise BenchmarkError("%s: not named by viewpoints only" % w)
    if len(set(q["query"] for q in queries)) != len(queries):
        raise BenchmarkError("generator check: repeated query text")
