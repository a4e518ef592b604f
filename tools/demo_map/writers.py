"""The generator's outputs besides the description: the OSM XML (JOSM style) and the retrieval ground truth JSON."""
import json
from typing import Dict, List

from .builder import DemoMap
from .geodesy import fmt_num


def esc(s):
    # type: (str) -> str
    return (s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")
            .replace("'", "&apos;"))


def node_xml(nid, lat, lon, tags):
    # type: (int, str, str, Dict[str, str]) -> List[str]
    head = "  <node id='%d' action='modify' visible='true' lat='%s' lon='%s'" % (nid, lat, lon)
    if not tags:
        return [head + " />"]
    return [head + ">"] + ["    <tag k='%s' v='%s' />" % (esc(k), esc(tags[k])) for k in sorted(tags)] + ["  </node>"]


def way_xml(wid, refs, tags):
    # type: (int, List[int], Dict[str, str]) -> List[str]
    return (["  <way id='%d' action='modify' visible='true'>" % wid] + ["    <nd ref='%d' />" % r for r in refs] +
            ["    <tag k='%s' v='%s' />" % (esc(k), esc(tags[k])) for k in sorted(tags)] + ["  </way>"])


def osm_text(m):
    # type: (DemoMap) -> str
    lines = ["<?xml version='1.0' encoding='UTF-8'?>", "<osm version='0.6' generator='JOSM'>"]
    lat, lon = m.latlon(0.0, 0.0)
    lines += node_xml(m.root_id, lat, lon, {"name": "root"})
    for k in m.node_order:
        lat, lon = m.latlon(*m.frame_xy(k[0] / 1000.0, k[1] / 1000.0))
        lines += node_xml(m.node_ids[k], lat, lon, {})
    for s in m.semantics:
        lat, lon = m.latlon(*m.frame_xy(s.u, s.v))
        lines += node_xml(s.node_id, lat, lon, s.tags)
    for a in m.areas:
        tags = {"osmAG:type": "area", "osmAG:areaType": a.area_type, "name": a.name, "level": a.level}
        if a.height is not None:
            tags["height"] = fmt_num(a.height)
        if a.area_type == "room":
            tags["indoor"] = "room"
        elif a.area_type == "structure":
            tags["indoor"] = "area"
        if a.parent:
            tags["osmAG:parent"] = a.parent
        if a.usage:
            tags["osmAG:area_usage"] = a.usage
        if a.desc:
            tags["semantic_osmAG:description"] = a.desc
        lines += way_xml(a.way_id, [m.node_ids[k] for k in a.ring], tags)
    for p in m.passages:
        tags = {"osmAG:type": "passage", "osmAG:from": p.frm, "osmAG:to": p.to, "level": p.level,
                "osmAG:passage_type": p.ptype, "name": p.name}
        lines += way_xml(p.way_id, [m.node_ids[p.a], m.node_ids[p.b]], tags)
    lines.append("</osm>")
    return "\n".join(lines) + "\n"


def queries_json(m):
    # type: (DemoMap) -> str
    out = []
    for q, kind, obj, rooms, level in m.layout.queries:
        d = {"query": q, "kind": kind, "object": obj, "rooms": list(rooms)}
        if level is not None:
            d["level"] = level
        out.append(d)
    # one query per line: readable, and diffs stay small
    return "[\n" + ",\n".join("  " + json.dumps(d, ensure_ascii=False) for d in out) + "\n]\n"
