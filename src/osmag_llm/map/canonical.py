"""A canonical JSON-able dump of the map model: the contract the C++ model's agreement test compares against.

Coordinates in metres, rounded to 0.1 mm; lists sorted so that two implementations produce identical output.
"""
from typing import Any, Dict

from .model import OsmagMap


def _r(v: float) -> float:
    return round(v, 4) + 0.0      # + 0.0: -0.0 dumps as 0.0 (both models)


def dump_model(m: OsmagMap) -> Dict[str, Any]:
    areas = []
    for a in m.areas.values():
        areas.append({"id": a.id, "sid": a.sid, "name": a.name, "levels": a.levels, "area_type": a.area_type,
                      "usage": a.usage, "height": a.height, "parent": a.parent, "parent_how": a.parent_how,
                      "polygon": [[_r(x), _r(y)] for x, y in a.polygon]})
    passages = []
    for p in m.passages.values():
        passages.append({"id": p.id, "name": p.name, "levels": p.levels, "passage_type": p.passage_type,
                         "from": p.from_area, "to": p.to_area, "from_how": p.from_how, "to_how": p.to_how,
                         "a": [_r(p.a[0]), _r(p.a[1])], "b": [_r(p.b[0]), _r(p.b[1])]})
    sem = []
    for s in m.semantic_nodes.values():
        sem.append({"sid": s.sid, "id": s.id, "kind": s.kind, "label": s.label, "observed": s.observed,
                    "x": _r(s.x), "y": _r(s.y), "level": s.level, "room": s.room, "room_how": s.room_how})
    nodes = {nid: [_r(n.x), _r(n.y)] for nid, n in m.nodes.items()}
    return {
        "origin": {"lat": m.origin_lat, "lon": m.origin_lon, "source": m.origin_source},
        "levels": m.levels(),
        "nodes": nodes,
        "areas": sorted(areas, key=lambda d: d["id"]),
        "passages": sorted(passages, key=lambda d: d["id"]),
        "semantic_nodes": sorted(sem, key=lambda d: d["sid"]),
        "graph_edges": sorted([sorted([f, t]) + [pid] for f, t, pid in m.graph_edges()]),
        "ref_stats": m.ref_stats.as_dict(),
        "warning_codes": m.warning_codes(),
    }
