"""Build an :class:`OsmagMap` from an osmAG / semantic-osmAG OSM XML file.

Conventions (docs/osmag_map_model.md; the C++ model implements the same):
- metric frame ``osmag``: ENU tangent plane at the node tagged ``name=root`` (first node otherwise, with a warning);
- references resolved by id, then name (same level first), then inferred from geometry (see :mod:`.resolve`);
- an element without ``level`` inherits its parent's (passages: their areas'), else ``"0"``;
- semantic nodes belong to the room their ``osmAG:parent`` names, else the smallest area containing them.
"""
import contextlib
import gc
import hashlib
import math
from itertools import chain
from operator import attrgetter
from typing import Dict, List, Optional, Tuple

from . import errors as W
from . import semantic_keys as K
from .checks import check_map
from .errors import MapError
from .geo import LocalTangentPlane
from .geometry import polygon_area, point_in_polygon
from .levels import DEFAULT_LEVEL, split_levels
from .model import (BY_ID, BY_NAME, CONTAINED, INFERRED, NONE, OBJECT, UNRESOLVED, VIEWPOINT, Area, Furniture, Node,
                    OsmagMap, Passage, SemanticNode)
from .resolve import describe_failure, resolve_parents, resolve_passages, resolve_ref
from .stable_id import area_key, assign_ids, node_key
from .records import NodeRec, Records, records_from_tree, stream_records
from .xml_io import DEFAULT_MAX_BYTES, check_osm_bytes, parse_osm_bytes, read_osm_bytes


# One clear error for maps with projected coordinates (the C++ loader says the same: kProjectedXY).
PROJECTED_XY = ("has projected x/y (UTM metres) instead of lat/lon: a file of the osmAG authors' tools in a projected "
                "frame, which this model does not read; convert every node's x/y to WGS84 lat/lon attributes with the "
                "map's UTM zone (e.g. pyproj EPSG:326<zone> -> EPSG:4326) and load the converted file")


def load_map(path: str, max_bytes: int = DEFAULT_MAX_BYTES) -> OsmagMap:
    """Load an osmAG file.  Raises :class:`MapError` for unusable input; untidy input gives ``map.warnings``."""
    return load_map_bytes(read_osm_bytes(path, max_bytes), path)


def load_map_bytes(data: bytes, path: str = "<bytes>") -> OsmagMap:
    """The map of a file's bytes, read by streaming (:func:`.records.stream_records`); its ``tree`` is parsed on
    first use.  Input the streaming reader leaves to the whole-tree reader is parsed whole (same errors)."""
    with _no_gc():
        check_osm_bytes(data, path)
        recs = stream_records(data, path)
        if recs is None:
            return build_map(parse_osm_bytes(data, path), path, data)
        return _build(recs, path, data, None)


def build_map(tree, path: str, data: bytes = b"") -> OsmagMap:
    """The map of a parsed tree (e.g. one merged with observations); ``m.tree`` is that tree."""
    with _no_gc():
        return _build(records_from_tree(tree), path, data, tree)


@contextlib.contextmanager
def _no_gc():
    """The cyclic garbage collector paused while a map is built: loading makes millions of objects and no cycles
    to collect, and every full collection walks all of them (a 50,000-room map: 1.1 s of a 3.7 s build)."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def _coord(rec: NodeRec, attr: str, lo: float, hi: float, path: str) -> float:
    raw = rec.lat if attr == "lat" else rec.lon
    if raw is None:
        if rec.lat is None and rec.lon is None and rec.xy:
            raise MapError(PROJECTED_XY, path, rec.line, "node %s" % rec.id)
        raise MapError("missing %s" % attr, path, rec.line, "node %s" % rec.id)
    try:
        v = float(raw)
    except ValueError:
        raise MapError("%s '%s' is not a number" % (attr, raw), path, rec.line, "node %s" % rec.id)
    if not math.isfinite(v) or v < lo or v > hi:
        raise MapError("%s %s is out of range [%g, %g]" % (attr, raw, lo, hi), path, rec.line, "node %s" % rec.id)
    return v


def _node_coordinates(recs: List[NodeRec], path: str) -> Tuple[List[str], List[float], List[float]]:
    """Node ids, latitudes and longitudes, checked: every node has an id, no id twice, lat/lon numbers in range.
    Checked for all nodes at once; when a check fails, node by node for the first error in file order."""
    ids = [r.id for r in recs]
    try:
        lats = list(map(float, [r.lat for r in recs]))
        lons = list(map(float, [r.lon for r in recs]))
        ok = (all(ids) and len(set(ids)) == len(ids) and -90.0 <= min(lats) and max(lats) <= 90.0
              and -180.0 <= min(lons) and max(lons) <= 180.0
              and not any(map(math.isnan, lats)) and not any(map(math.isnan, lons)))
    except (TypeError, ValueError):
        ok = False
    if ok:
        return ids, lats, lons
    seen = set()
    for rec in recs:
        if not rec.id:
            raise MapError("node without id", path, rec.line, "node")
        if rec.id in seen:
            raise MapError("duplicate node id", path, rec.line, "node %s" % rec.id)
        seen.add(rec.id)
        _coord(rec, "lat", -90.0, 90.0, path)
        _coord(rec, "lon", -180.0, 180.0, path)
    raise AssertionError("node checks disagree")        # the bulk check failed, so one node fails above


def _float_tag(m: OsmagMap, tags: Dict[str, str], key: str, element: str, line) -> Optional[float]:
    if key not in tags:
        return None
    try:
        v = float(tags[key])
        if math.isfinite(v):
            return v
    except ValueError:
        pass
    m.warnings.append(W.MapWarning(W.BAD_VALUE, "%s='%s' is not a number; ignored" % (key, tags[key]), element, line))
    return None


def _build(recs: Records, path: str, data: bytes, tree) -> OsmagMap:
    if not recs.nodes:
        raise MapError("no <node> elements: not an osmAG map", path, recs.root_line, "<osm>")

    # ---- nodes and origin -------------------------------------------------------------------------------------
    ids, lats, lons = _node_coordinates(recs.nodes, path)
    origin_el = None
    for rec, lat, lon in zip(recs.nodes, lats, lons):
        if rec.tags and rec.tags.get(K.NAME) == K.ROOT_NAME:
            origin_el = (lat, lon)
            break
    m = OsmagMap(path=path, origin_lat=0.0, origin_lon=0.0, origin_source="root", _tree=tree,
                 _tree_data=data if tree is None else b"",
                 content_hash=hashlib.sha256(data).hexdigest() if data else "")
    if origin_el is None:
        origin_el = (lats[0], lons[0])
        m.origin_source = "first_node"
        m.warnings.append(W.MapWarning(W.NO_ROOT, "no node tagged name=root; the first node (%s) is the origin"
                                       % ids[0], "<osm>", recs.root_line))
    m.origin_lat, m.origin_lon = origin_el
    ltp = LocalTangentPlane(m.origin_lat, m.origin_lon)
    xs, ys = zip(*ltp.forward_many(list(zip(lats, lons))))
    # every node through map() in C: only Node's own __init__ runs in Python (207,000 nodes at 50,000 rooms)
    m.nodes = dict(zip(ids, map(Node, ids, lats, lons, xs, ys, map(attrgetter("tags"), recs.nodes),
                                map(attrgetter("line"), recs.nodes))))

    # ---- ways -------------------------------------------------------------------------------------------------
    ring_means = {}  # type: Dict[str, tuple]
    nodes = m.nodes
    has_node = nodes.__contains__
    wids = [rec.id for rec in recs.ways]
    referenced = set(chain.from_iterable([rec.refs for rec in recs.ways]))
    # every way has an id, no id twice, every reference a node: checked for all ways at once; else way by way, in
    # file order with the building (the first error is the same either way)
    checked = all(wids) and len(set(wids)) == len(wids) and all(map(has_node, referenced))
    way_ids = set()
    for w, rec in enumerate(recs.ways):
        wid = rec.id
        tags = rec.tags
        refs = rec.refs
        if not checked:
            _check_way(recs, w, way_ids, nodes, path)
        name = tags.get(K.NAME, "")
        wtype = tags.get(K.TYPE, "")
        line = rec.line
        if wtype == "area":
            _add_area(m, wid, name, refs, tags, line, path, ring_means)
        elif wtype == "passage":
            _add_passage(m, wid, name, refs, tags, line, path)
        elif any(k.startswith(K.FURNITURE_PREFIX) for k in tags):
            pts = [(m.nodes[r].x, m.nodes[r].y) for r in refs]
            closed = len(refs) > 2 and refs[0] == refs[-1]
            if closed:
                pts = pts[:-1]
            m.furniture[wid] = Furniture(wid, tags.get("osmAG:furniture_name", name),
                                         tags.get("osmAG:furniture_type", ""), refs, pts, closed, tags,
                                         tags.get(K.PARENT, ""), line)

    loose = nodes.keys() - referenced
    for nid in filter(loose.__contains__, ids):         # file order, the scan in C
        node = nodes[nid]
        if not node.tags:
            m.warnings.append(W.MapWarning(W.UNREFERENCED_NODE, "untagged node used by no way", "node %s" % nid,
                                           node.line))

    # ---- references, levels -----------------------------------------------------------------------------------
    resolve_parents(m)
    _inherit_area_levels(m)
    resolve_passages(m)
    _passage_levels(m)
    _duplicate_names(m)
    _area_ids(m, ring_means)
    _semantic_nodes(m, path)
    check_map(m)
    return m


def _check_way(recs: Records, w: int, way_ids: set, nodes: Dict[str, Node], path: str) -> None:
    """Way ``w`` has an id, not one of ``way_ids`` (it is added), and each of its references is a node."""
    rec = recs.ways[w]
    wid = rec.id
    if not wid:
        raise MapError("way without id", path, rec.line, "way")
    if wid in way_ids:
        raise MapError("duplicate way id", path, rec.line, "way %s" % wid)
    way_ids.add(wid)
    if not all(map(nodes.__contains__, rec.refs)):
        k = next(k for k, ref in enumerate(rec.refs) if ref not in nodes)
        raise MapError("references node %s which does not exist" % rec.refs[k], path, recs.nd_line(w, k),
                       "way %s" % wid)


def _way_label(wid: str, name: str) -> str:
    """A way as messages name it (built only for a message: 100,000 ways at 50,000 rooms)."""
    return "way %s '%s'" % (wid, name) if name else "way %s" % wid


def _add_area(m: OsmagMap, wid, name, refs, tags, line, path, ring_means: Dict[str, tuple]) -> None:
    """Adds the area of a way; ``ring_means[wid]``: the mean lat / lon of its distinct ring nodes (its stable id's
    key)."""
    if len(refs) >= 2 and refs[0] == refs[-1]:
        ring = refs[:-1]
    else:
        ring = list(refs)
        if ring:
            m.warnings.append(W.MapWarning(W.UNCLOSED_RING, "area ring is not closed; closed it",
                                           _way_label(wid, name), line))
    if len(set(ring)) == len(ring):
        distinct = ring                      # nearly every ring: no node twice
    else:
        distinct = [r for i, r in enumerate(ring) if not i or ring[i - 1] != r]  # repeated nodes in a row: once
        if len(distinct) > 1 and distinct[0] == distinct[-1]:
            distinct.pop()
    nodes = m.nodes
    ring_nodes = [nodes[r] for r in distinct]
    pts = [(q.x, q.y) for q in ring_nodes]
    if len(set(pts)) < 3:
        raise MapError("area has %d distinct points, needs at least 3" % len(set(pts)), path, line,
                       _way_label(wid, name))
    get = tags.get
    level = get(K.LEVEL, "")
    height = _float_tag(m, tags, K.HEIGHT, _way_label(wid, name), line) if K.HEIGHT in tags else None
    # positional, in Area's field order (a keyword call costs more, 50,000 times)
    m.areas[wid] = Area(wid, name, level.strip(), split_levels(level), get(K.AREA_TYPE, ""), get(K.AREA_USAGE, ""),
                        height, distinct, pts, tags, line, get(K.PARENT, "").strip(), None, NONE, "",
                        get(K.DESCRIPTION, ""), polygon_area(pts))
    n = len(ring_nodes)           # summed in ring order: the key's digits depend on it
    ring_means[wid] = (sum([q.lat for q in ring_nodes]) / n, sum([q.lon for q in ring_nodes]) / n)


def _add_passage(m: OsmagMap, wid, name, refs, tags, line, path) -> None:
    if len(refs) < 2 or refs[0] == refs[-1] and len(set(refs)) < 2:
        raise MapError("passage has %d distinct nodes, needs 2" % len(set(refs)), path, line,
                       _way_label(wid, name))
    if len(refs) > 2:
        m.warnings.append(W.MapWarning(W.PASSAGE_EXTRA_NODES, "passage has %d nodes; its end points are used"
                                       % len(refs), _way_label(wid, name), line))
    a, b = m.nodes[refs[0]], m.nodes[refs[-1]]
    get = tags.get
    level = get(K.LEVEL, "")
    # positional, in Passage's field order (a keyword call costs more, 50,000 times)
    m.passages[wid] = Passage(wid, name, level.strip(), split_levels(level), get(K.PASSAGE_TYPE, ""),
                              [refs[0], refs[-1]], (a.x, a.y), (b.x, b.y), tags, line, get(K.FROM, "").strip(),
                              get(K.TO, "").strip())


def _inherit_area_levels(m: OsmagMap) -> None:
    """An area without ``level`` takes the nearest ancestor's, else ``"0"``.  Iterative (no depth limit: parent
    chains are acyclic after :func:`resolve_parents`), each area resolved once."""
    done = {}  # type: Dict[str, List[str]]
    for aid in m.areas:
        chain = []
        cur = aid  # type: Optional[str]
        while cur is not None and cur not in done and not m.areas[cur].levels:
            chain.append(cur)
            cur = m.areas[cur].parent
        if cur is None:
            lv = [DEFAULT_LEVEL]
        elif cur in done:
            lv = done[cur]
        else:
            lv = done[cur] = list(m.areas[cur].levels)
        for x in chain:
            done[x] = list(lv)
    for aid in m.areas:
        m.areas[aid].levels = done[aid]


def _passage_levels(m: OsmagMap) -> None:
    """A passage's levels as the areas spell them ("1.0" on a map of level "1" is "1", so the passage is on that
    level for every consumer: the passages of a level, the grid's doors, ``levels()``); untagged: its areas'."""
    spell = m.level_speller()
    for p in m.passages.values():
        if p.levels:
            spelled = []  # type: List[str]
            for lv in p.levels:
                lv = spell(lv)
                if lv not in spelled:
                    spelled.append(lv)
            p.levels = spelled
            continue
        fa = m.areas[p.from_area].levels if p.from_area else []
        ta = m.areas[p.to_area].levels if p.to_area else []
        both = [lv for lv in fa if lv in ta]
        p.levels = both or list(fa or ta or [DEFAULT_LEVEL])


def _duplicate_names(m: OsmagMap) -> None:
    seen = {}  # type: Dict[tuple, Area]
    for a in m.areas.values():
        if not a.name:
            continue
        for lv in a.levels:
            other = seen.get((a.name, lv))
            if other is not None and other.id != a.id:
                m.warnings.append(W.MapWarning(W.DUPLICATE_NAME, "area name '%s' on level %s is also used by way %s"
                                               % (a.name, lv, other.id), a.label(), a.line))
                break
            seen[(a.name, lv)] = a


def _area_ids(m: OsmagMap, ring_means: Dict[str, tuple]) -> None:
    keys = {a.id: area_key(a.name, a.level_raw, *ring_means[a.id]) for a in m.areas.values()}
    prefixes = dict.fromkeys(keys, "r")
    ids = assign_ids(keys, prefixes)
    explicit = _explicit_ids(m, [(a.id, a.tags, a.label(), a.line) for a in m.areas.values()
                                 if K.STABLE_ID in a.tags])
    for a in m.areas.values():
        a.sid = explicit.get(a.id, ids[a.id])


def _explicit_ids(m: OsmagMap, elems) -> Dict[str, str]:
    out, used = {}, {}
    for eid, tags, label, line in elems:
        v = tags.get(K.STABLE_ID, "").strip()
        if not v:
            continue
        if v in used:
            m.warnings.append(W.MapWarning(W.DUPLICATE_STABLE_ID, "%s '%s' is also used by %s; derived id used"
                                           % (K.STABLE_ID, v, used[v]), label, line))
            continue
        used[v] = label
        out[eid] = v
    return out


def _split_observed(text: str) -> List[str]:
    items = []
    for part in text.replace(";", ",").replace("\n", ",").split(","):
        part = part.strip().strip(".").strip()
        if part and part not in items:
            items.append(part)
    return items


def _semantic_nodes(m: OsmagMap, path: str) -> None:
    found = []
    for n in m.nodes.values():
        if K.OBJECT_NAME in n.tags:
            found.append((n, OBJECT, n.tags[K.OBJECT_NAME].strip()))
        elif K.OBSERVED_OBJECT in n.tags:
            found.append((n, VIEWPOINT, n.tags[K.OBSERVED_OBJECT].strip()))
    keys = {n.id: node_key(kind, label, n.tags.get(K.LEVEL, "").strip(), n.lat, n.lon) for n, kind, label in found}
    prefixes = {n.id: ("o" if kind == OBJECT else "v") for n, kind, _ in found}
    ids = assign_ids(keys, prefixes)
    explicit = _explicit_ids(m, [(n.id, n.tags, "node %s" % n.id, n.line) for n, _, _ in found
                                 if K.STABLE_ID in n.tags])
    used = set(a.sid for a in m.areas.values())
    spell = m.level_speller()       # "1.0" lies on level "1"
    for n, kind, label in found:
        elabel = "node %s '%s'" % (n.id, label[:40])
        if not label:
            m.warnings.append(W.MapWarning(W.BAD_VALUE, "%s is empty: the node names nothing" % (
                K.OBJECT_NAME if kind == OBJECT else K.OBSERVED_OBJECT), elabel, n.line))
        sid = explicit.get(n.id, ids[n.id])
        if sid in used:
            m.warnings.append(W.MapWarning(W.DUPLICATE_STABLE_ID, "stable id '%s' clashes; derived id used" % sid,
                                           elabel, n.line))
            sid = ids[n.id]
            if sid in used:  # the derived id is taken too (by an explicit id): keep the node under a unique id
                sid = "%s~%s" % (sid, n.id)
        used.add(sid)
        levels = split_levels(n.tags.get(K.LEVEL, ""))
        room, how = resolve_ref(m, n.tags.get(K.PARENT, "").strip(), levels)
        p = (n.x, n.y)
        if room is not None:
            if not m.areas[room].contains(p):
                m.warnings.append(W.MapWarning(W.SEMANTIC_OUTSIDE_ROOM, "lies outside its osmAG:parent %s"
                                               % m.areas[room].label(), elabel, n.line))
        else:
            cand = None
            for lv in (levels or [None]):
                cand = m.area_at(p, spell(lv))
                if cand is not None:
                    break
            if cand is not None:
                if n.tags.get(K.PARENT):
                    m.warnings.append(W.MapWarning(W.REF_INFERRED, "osmAG:parent '%s' %s; room %s inferred by "
                                                   "containment" % (n.tags[K.PARENT],
                                                                    describe_failure(m, n.tags[K.PARENT]),
                                                                    cand.label()),
                                                   elabel, n.line))
                room, how = cand.id, INFERRED if n.tags.get(K.PARENT) else CONTAINED
            else:
                how = UNRESOLVED
                m.warnings.append(W.MapWarning(W.SEMANTIC_NO_ROOM, "lies in no area%s" %
                                               (" on level %s" % ";".join(levels) if levels else ""), elabel, n.line))
        if n.tags.get(K.PARENT):
            m.ref_stats.add(how)
        level = levels[0] if levels else (m.areas[room].levels[0] if room else DEFAULT_LEVEL)
        observed = [label] if kind == OBJECT else _split_observed(label)
        s = SemanticNode(id=n.id, sid=sid, kind=kind, label=label, observed=observed, x=n.x, y=n.y, lat=n.lat,
                         lon=n.lon, level=level, room=room, room_how=how, tags=n.tags, line=n.line)
        s.z = _float_tag(m, n.tags, K.Z, elabel, n.line)
        s.yaw = _float_tag(m, n.tags, K.YAW, elabel, n.line)
        m.semantic_nodes[sid] = s
