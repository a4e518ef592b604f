"""Editing and writing semantic-osmAG maps (round-trip safe).

Edits go into the lxml tree the map was loaded from, so saving keeps every element, attribute and unknown tag.
New elements get negative ids below every existing id and ``action='modify'``, as JOSM does for new elements.
After edits, reload (``load_map``) to get a consistent model.
"""
from typing import Dict, Iterable, Optional

from lxml import etree

from . import semantic_keys as K
from .errors import MapError
from .geo import LocalTangentPlane
from .model import OsmagMap
from .xml_io import tree_to_bytes, write_atomic


def _min_id(root) -> int:
    lo = 0
    for el in root:
        if el.tag in ("node", "way", "relation"):
            try:
                lo = min(lo, int(el.get("id", "0")))
            except ValueError:
                pass
    return lo


def _set_tag(el, key: str, value: str) -> None:
    for t in el.findall("tag"):
        if t.get("k") == key:
            t.set("v", value)
            return
    t = etree.SubElement(el, "tag")
    t.set("k", key)
    t.set("v", value)


def _mark_modified(el) -> None:
    el.set("action", "modify")


def add_semantic_node(m: OsmagMap, kind: str, label: str, x: float, y: float, level: str,
                      room_name: Optional[str] = None, extra: Optional[Dict[str, str]] = None) -> str:
    """Add an object node (``kind='object'``, label = object name) or a viewpoint node (``kind='viewpoint'``,
    label = the comma-separated observed list) at (x, y) metres in the osmag frame.  Returns the new OSM id."""
    if kind not in ("object", "viewpoint"):
        raise MapError("kind must be 'object' or 'viewpoint', not '%s'" % kind, m.path)
    if not label.strip():
        raise MapError("empty label for a new %s node" % kind, m.path)
    root = m.tree.getroot()
    nid = str(_min_id(root) - 1)
    lat, lon = LocalTangentPlane(m.origin_lat, m.origin_lon).inverse(x, y)
    el = etree.Element("node")
    el.set("id", nid)
    el.set("action", "modify")
    el.set("visible", "true")
    el.set("lat", "%.11f" % lat)
    el.set("lon", "%.11f" % lon)
    tags = {K.OBJECT_NAME if kind == "object" else K.OBSERVED_OBJECT: label.strip(), K.LEVEL: level}
    if room_name:
        tags[K.PARENT] = room_name
    tags.update(extra or {})
    for k, v in tags.items():
        _set_tag(el, k, v)
    # Insert after the last node so that nodes stay before ways (JOSM order).
    nodes = root.findall("node")
    if nodes:
        nodes[-1].addnext(el)
    else:
        root.insert(0, el)
    _indent_like_josm(el)
    return nid


def set_area_tags(m: OsmagMap, area_id: str, tags: Dict[str, str]) -> None:
    """Set tags on an area (e.g. ``{semantic_keys.DESCRIPTION: "..."}``)."""
    for el in m.tree.getroot().findall("way"):
        if el.get("id") == area_id:
            for k, v in tags.items():
                _set_tag(el, k, v)
            _mark_modified(el)
            _indent_like_josm(el)
            return
    raise MapError("no area with id %s" % area_id, m.path, element="way %s" % area_id)


def remove_semantic_nodes(m: OsmagMap, osm_ids: Iterable[str]) -> int:
    ids = set(osm_ids)
    n = 0
    root = m.tree.getroot()
    for el in list(root.findall("node")):
        if el.get("id") in ids:
            root.remove(el)
            n += 1
    return n


def save_map(m: OsmagMap, path: Optional[str] = None) -> str:
    """Write the (edited) map atomically to ``path`` (default: where it was loaded from)."""
    out = path or m.path
    write_atomic(out, tree_to_bytes(m.tree))
    return out


def _indent_like_josm(el) -> None:
    """Keep JOSM's two-space layout for inserted elements and tags (cosmetic only)."""
    children = list(el)
    if not children:
        el.tail = el.tail or "\n  "
        return
    el.text = "\n    "
    for c in children:
        c.tail = "\n    "
    children[-1].tail = "\n  "
    if not el.tail or not el.tail.strip(" ") == "\n":
        el.tail = "\n  "
