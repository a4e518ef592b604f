"""The same thing elsewhere (ROS-free): other instances of an answer's object, for the cost order.

An answer names at most 3 rooms, the best matches; for a thing many rooms hold ("a monitor", "the coffee table")
those are ties broken by the retriever, not the rooms nearest the robot.  An object node of the answer whose label
*is* the object ("monitor" for "find the monitor") has **twins**: object nodes of the map with the same label, on
its level, in rooms of its room's most likely type (an office's monitor stands for the monitors of other offices,
not of the meeting rooms).  They are as likely as it; the cost order then goes to the nearest.  A query with a
room phrase ("the desk in office 204", "a mug in a kitchen") has none: a room of the same most likely type need not
be the room asked for.  Only the ``max_rooms`` twin rooms nearest the robot (straight line) are kept.
"""
import math
from typing import Dict, List, Optional, Sequence, Tuple

from osmag_llm.map.observations import label_words

from . import types as t


def twins(osm_map, nodes: Sequence[t.ResponseNode], object_name: str, query: str, room_types: Dict[str, str],
          robot: Optional[Tuple[float, float]], max_rooms: int, skip_rooms: Sequence[str] = ()) \
        -> List[Tuple[t.ResponseNode, str]]:
    """``[(twin node, the answer room id it is a twin for)]``, nearest rooms first (one node per room)."""
    want = label_words(object_name)
    if not want or max_rooms <= 0 or osm_map is None or room_phrase(query):
        return []
    skip = set(skip_rooms) | set(n.room_id for n in nodes)
    have = set(n.node_id for n in nodes)
    sources = [n for n in nodes if n.kind == 'object' and label_words(n.label) == want and n.room_id in room_types]
    if not sources:
        return []
    best = {}   # type: Dict[str, Tuple[float, t.ResponseNode, str]]
    for sid, s in osm_map.semantic_nodes.items():
        if s.kind != 'object' or sid in have or not s.room or label_words(s.label) != want:
            continue
        a = osm_map.areas.get(s.room)
        if a is None or not a.sid or a.sid in skip:
            continue
        for n in sources:
            if room_types.get(a.sid) != room_types[n.room_id] or \
                    not any(n.on_level(lv.strip()) for lv in (s.level or '').split(';')):
                continue
            d = math.hypot(s.x - robot[0], s.y - robot[1]) if robot is not None else 0.0
            if a.sid not in best or d < best[a.sid][0]:
                best[a.sid] = (d, t.ResponseNode(a.sid, a.name or a.sid, s.level, sid, 'object', s.label, s.x, s.y,
                                                 s.z or 0.0, 0), n.room_id)
            break
    out = sorted(best.values(), key=lambda e: (e[0], e[1].room_id))[:max_rooms]
    return [(node, src) for _, node, src in out]


def room_phrase(query: str) -> bool:
    """True when the query has a room phrase ("... in the kitchen", also "cup of coffee": kept, to be safe)."""
    from osmag_llm.retrieval.query import BadQuery, parse_query
    try:
        return bool(parse_query(query).candidates)
    except BadQuery:
        return True


def with_twins(nodes: Sequence[t.ResponseNode], found: Sequence[Tuple[t.ResponseNode, str]], decay: float) \
        -> Tuple[List[t.ResponseNode], Optional[Dict[str, float]]]:
    """The round's nodes with the twins after them, and the room likelihoods of the cost order: the answer's
    rooms ``decay ** k`` by its order, a twin's room that of the answer room it stands for (None: no twins)."""
    if not found:
        return list(nodes), None
    room_p = {}     # type: Dict[str, float]
    for n in nodes:
        room_p.setdefault(n.room_id, decay ** len(room_p))
    for n, src in found:
        room_p[n.room_id] = room_p[src]
    return list(nodes) + [n for n, _ in found], room_p
