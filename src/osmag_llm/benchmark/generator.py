"""``make_benchmark(map, seed)``: a semantic benchmark from any osmAG map (ROS-free, deterministic).

Steps (one :class:`~.sampling.Rng` in this order, every collection iterated sorted or in file order): type the rooms
(:mod:`.rooms`), place objects and the distinctive movable things (:mod:`.content`), viewpoints and the small things
they see, the world truth (moved, removed, never mapped: :mod:`.truth`), write the semantic map with the map model's
editor (existing semantic nodes of the input are dropped, typed rooms get descriptions), reload it for the nodes'
stable ids (= the world object ids of mapped objects), the queries (:mod:`.querygen`), then check everything against
the written map (:mod:`.validate`).  Same map bytes + seed + options = the same bytes out, on any Python >= 3.8 and
any ``PYTHONHASHSEED``.
"""
import hashlib
import json
from typing import Any, Dict, List, Optional

from ..map import load_map, load_map_bytes
from ..map import semantic_keys as K
from ..map.editor import add_semantic_node, remove_semantic_nodes, set_area_tags
from ..map.xml_io import read_osm_bytes, tree_to_bytes
from . import phrasings, querygen, truth
from .content import Obj, place_movables, place_objects, place_viewpoints
from .errors import BenchmarkError
from .rooms import Locator, find_rooms, hubs
from .sampling import Rng
from .validate import validate

GENERATOR_VERSION = 1


class Benchmark(object):
    """The generated files as bytes (``files``: name -> bytes, in writing order) and the manifest."""

    def __init__(self, files: Dict[str, bytes], manifest: Dict[str, Any]):
        self.files = files
        self.manifest = manifest


def _plural(label: str, n: int) -> str:
    if n == 1:
        return ("an " if label[0] in "aeiou" else "a ") + label
    if label.endswith(("s", "x", "ch", "sh")):
        word = label + "es"
    elif label.endswith("y") and label[-2:-1] not in "aeiou":
        word = label[:-1] + "ies"
    else:
        word = label + "s"
    return "%d %s" % (n, word)


def _description(rng: Rng, room, objs: List[Obj]) -> str:
    counts = {}  # type: Dict[str, int]
    for o in objs:
        counts[o.label] = counts.get(o.label, 0) + 1
    first = rng.pick(phrasings.DESCRIPTION_TYPE).format(r=room.rtype, f=room.level)
    if not counts:
        return first
    items = [_plural(lab, counts[lab]) for lab in sorted(counts)]
    text = items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]
    return first + " " + rng.pick(phrasings.DESCRIPTION_CONTENTS).format(items=text)


def _layout(root) -> None:
    """One element per line under <osm>: lxml versions differ in where ``addnext`` leaves the tail text, and the
    output must be the same bytes everywhere."""
    kids = list(root)
    root.text = "\n  "
    for k in kids:
        k.tail = "\n  "
    if kids:
        kids[-1].tail = "\n"


def _num(v: float) -> float:
    return float("%.3f" % v)


def _dump_json(obj) -> bytes:
    return (json.dumps(obj, indent=1, sort_keys=False, ensure_ascii=False) + "\n").encode("utf-8")


def _world_yaml(start: Dict[str, Any], moved: List[Obj], removed: List[Obj], added: List[Obj],
                seed: int) -> bytes:
    """The simulator's world file (osmag_llm.sim.world format); every entry a JSON flow mapping (valid YAML)."""
    lines = ["# osmag benchmark make, seed %d: world truth (docs/evaluation.md, \"Benchmarks\")" % seed,
             "map: map.osm",
             "robot: " + json.dumps(start, sort_keys=True),
             "map_objects: true"]
    lines.append("remove:" + ("" if removed else " []"))
    lines += ["  - " + json.dumps({"id": o.id}) for o in sorted(removed, key=lambda o: o.id)]
    lines.append("move:" + ("" if moved else " []"))
    for o in sorted(moved, key=lambda o: o.id):
        room, p, z = o.moved_to
        e = {"id": o.id, "x": _num(p[0]), "y": _num(p[1]), "level": room.level}
        if z is not None:
            e["z"] = _num(z)
        lines.append("  - " + json.dumps(e))
    lines.append("add:" + ("" if added else " []"))
    for o in sorted(added, key=lambda o: o.id):
        e = {"id": o.id, "label": o.label, "x": _num(o.x), "y": _num(o.y), "level": o.level}
        if o.z is not None:
            e["z"] = _num(o.z)
        lines.append("  - " + json.dumps(e))
    return ("\n".join(lines) + "\n").encode("utf-8")


def _obj_id(prefix: str, label: str, used: set) -> str:
    base = prefix + "_" + "_".join(label.split())
    oid, k = base, 1
    while oid in used:
        k += 1
        oid = "%s_%d" % (base, k)
    used.add(oid)
    return oid


class World(object):
    """What a seed puts into a map before it is written (make_benchmark's first half): the rooms with their types,
    the mapped objects and viewpoints, and the truth that differs from the map.  ``rng`` is where the draws stand."""

    def __init__(self, **kw):
        self.__dict__.update(kw)


def make_world(map_path: str, seed: int, per_kind: int = 20, n_moved: Optional[int] = None,
               n_added: Optional[int] = None, p_removed: float = 0.05, max_bytes: int = 200 * 1024 * 1024) -> World:
    """The world of ``map_path`` for ``seed`` (the same draws as :func:`make_benchmark`'s); a seed must be >= 0
    (Python's generator seeds with its absolute value: -N would repeat N)."""
    if int(seed) < 0:
        raise BenchmarkError("the seed must be >= 0, got %d (-N would give the benchmark of N)" % int(seed))
    m = load_map(map_path, max_bytes=max_bytes)
    rng = Rng(seed)
    locator = Locator(m)
    rooms = find_rooms(m, rng, locator)
    if not [r for r in rooms if not r.is_structural()]:
        raise BenchmarkError("%s: no room to fill (no non-structure area of >= 2 m^2 on one level)" % map_path)
    objs = place_objects(rng, rooms, locator)
    objs += place_movables(rng, rooms, locator, objs)
    vps, small = place_viewpoints(rng, rooms, locator, objs)
    moved = truth.move_objects(rng, rooms, locator, objs, per_kind + 5 if n_moved is None else n_moved)
    removed = truth.remove_objects(rng, objs, p_removed)
    added = truth.add_unmapped(rng, rooms, locator, per_kind + 5 if n_added is None else n_added)
    return World(map=m, rng=rng, rooms=rooms, objects=objs, viewpoints=vps, viewpoint_only=small, moved=moved,
                 removed=removed, added=added)


def make_benchmark(map_path: str, seed: int, per_kind: int = 20, n_moved: Optional[int] = None,
                   n_added: Optional[int] = None, p_removed: float = 0.05,
                   max_bytes: int = 200 * 1024 * 1024) -> Benchmark:
    """Generate the benchmark of ``map_path`` for ``seed``; raises MapError (bad map) or BenchmarkError."""
    if per_kind < 1:
        raise BenchmarkError("queries per kind must be >= 1, got %d" % per_kind)
    if not 0.0 <= p_removed < 1.0:
        raise BenchmarkError("the removed share must be in [0, 1), got %r" % p_removed)
    src_bytes = read_osm_bytes(map_path, max_bytes)     # a regular file within the limit (MapError otherwise)
    w = make_world(map_path, seed, per_kind, n_moved, n_added, p_removed, max_bytes)
    m, rng, rooms, objs, vps, small = w.map, w.rng, w.rooms, w.objects, w.viewpoints, w.viewpoint_only
    moved, removed, added = w.moved, w.removed, w.added

    # ---- the semantic map
    remove_semantic_nodes(m, [sn.id for sn in m.semantic_nodes.values()])
    by_room = {}  # type: Dict[str, List[Obj]]
    for o in objs:
        by_room.setdefault(o.room.id, []).append(o)
    for r in rooms:
        if not r.is_structural() or by_room.get(r.id):
            set_area_tags(m, r.id, {K.DESCRIPTION: _description(rng, r, by_room.get(r.id, []))})
    for o in objs:
        extra = {K.Z: "%.2f" % o.z} if o.z is not None else {}
        o.osm_id = add_semantic_node(m, "object", o.label, o.x, o.y, o.level, extra=extra)
    for v in vps:
        v.osm_id = add_semantic_node(m, "viewpoint", v.label, v.x, v.y, v.room.level,
                                     extra={K.YAW: "%.3f" % v.yaw, K.Z: "1.20"})
    _layout(m.tree.getroot())
    map_bytes = tree_to_bytes(m.tree)
    out_map = load_map_bytes(map_bytes, "map.osm")
    sid_of = {sn.id: sn.sid for sn in out_map.semantic_nodes.values()}
    for o in objs:
        o.id = sid_of[o.osm_id]
    for v in vps:
        v.id = sid_of[v.osm_id]
    used = set(o.id for o in objs)
    for o in small:
        o.id = _obj_id("vp", o.label, used)
    for o in added:
        o.id = _obj_id("nm", o.label, used)

    hub = hubs(rooms)
    first = [lv for lv in m.levels() if lv in hub][0]
    start = {"x": _num(hub[first].centre[0]), "y": _num(hub[first].centre[1]), "yaw": 0.0, "level": first}
    queries = querygen.make_queries(rng, objs, small, added, vps, per_kind)
    world = _world_yaml(start, moved, removed, added + small, seed)
    validate(out_map, objs, small, added, vps, queries)

    files = {"map.osm": map_bytes, "world.yaml": world, "queries.json": _dump_json(queries)}
    types = {}  # type: Dict[str, int]
    for r in rooms:
        types[r.rtype] = types.get(r.rtype, 0) + 1
    manifest = {
        "generator": "osmag benchmark make", "version": GENERATOR_VERSION, "seed": int(seed),
        "options": {"per_kind": per_kind, "n_moved": n_moved, "n_added": n_added, "p_removed": p_removed},
        "input_map": {"name": map_path.replace("\\", "/").split("/")[-1],
                      "sha256": hashlib.sha256(src_bytes).hexdigest()},
        "levels": m.levels(),
        "rooms": {"filled": len(rooms), "by_type": dict(sorted(types.items()))},
        "objects": {"mapped": len(objs), "moved": len(moved), "removed": len(removed), "never_mapped": len(added),
                    "viewpoint_only": len(small)},
        "viewpoints": len(vps),
        "queries": querygen.counts(queries),
        "start": start,
        "starts": {lv: {"x": _num(r.centre[0]), "y": _num(r.centre[1]), "room": r.name}
                   for lv, r in sorted(hub.items())},
        "files": {name: hashlib.sha256(data).hexdigest() for name, data in sorted(files.items())},
    }
    files["manifest.json"] = _dump_json(manifest)
    return Benchmark(files, manifest)
