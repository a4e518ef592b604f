"""A retrieval-oriented view of an :class:`~osmag_llm.map.OsmagMap`: searchable rooms, their semantic nodes, ids.

A *room* is any area that is not a structure (``osmAG:areaType`` room, outside or untyped): the places a robot can be
sent to.  Structures (building, floors) only give the hierarchy.
"""
from typing import Dict, List, Optional, Tuple

from ..map.geometry import interior_point
from ..map.levels import level_sort_key, on_level, same_level
from ..map.model import VIEWPOINT, Area, OsmagMap, SemanticNode


def node_text(s: SemanticNode) -> str:
    """The text of a semantic node as the prompt shows it (object name, or the viewpoint's list)."""
    if s.kind == VIEWPOINT:
        return ", ".join(s.observed) if s.observed else s.label
    return s.label


def room_type_text(a: Area) -> str:
    """Usage (``meeting_room`` -> ``meeting room``), else the area type; '' for plain rooms."""
    t = (a.usage or "").replace("_", " ").strip()
    if not t and a.area_type and a.area_type not in ("room",):
        t = a.area_type
    return t


class MapIndex:
    """Rooms, nodes and lookups of one map (built once per map)."""

    def __init__(self, m: OsmagMap):
        self.map = m
        self.rooms = [a for a in m.areas.values() if not a.is_structure]        # type: List[Area]
        self.room_by_sid = {a.sid: a for a in self.rooms}                       # type: Dict[str, Area]
        self.area_by_id = m.areas
        self.nodes = {}                                                          # type: Dict[str, List[SemanticNode]]
        self.unplaced = []                                                       # type: List[SemanticNode]
        for s in sorted(m.semantic_nodes.values(), key=lambda s: (s.kind, s.label.lower(), s.sid)):
            a = m.areas.get(s.room) if s.room else None
            if a is None or a.is_structure:
                self.unplaced.append(s)
                continue
            self.nodes.setdefault(a.id, []).append(s)
        self.node_by_sid = {s.sid: s for lst in self.nodes.values() for s in lst}   # type: Dict[str, SemanticNode]
        self._points = {}  # type: Dict[str, Tuple[float, float]]
        self.levels = m.levels()

    def room_of(self, s: SemanticNode) -> Area:
        return self.map.areas[s.room]  # type: ignore[index]

    def nodes_in(self, a: Area) -> List[SemanticNode]:
        return self.nodes.get(a.id, [])

    def room_point(self, a: Area) -> Tuple[float, float]:
        """A point inside the room (its centroid when inside, else an interior point)."""
        p = self._points.get(a.id)
        if p is None:
            p = interior_point(a.polygon) if len(a.polygon) >= 3 else (0.0, 0.0)
            self._points[a.id] = p
        return p

    def find_level(self, level: str) -> Optional[str]:
        """The map's level string equal to ``level`` ("2" == "2.0"), or None."""
        for lv in self.levels:
            if same_level(lv, level):
                return lv
        return None

    def node_level(self, s: SemanticNode) -> str:
        """The level section a node is listed under: its own level when its room is on it, else the room's first."""
        a = self.room_of(s)
        for lv in a.levels:
            if same_level(lv, s.level):
                return lv
        return a.levels[0] if a.levels else s.level

    def room_on(self, a: Area, level: str) -> bool:
        return on_level(a.levels, level)

    def rooms_sorted(self) -> List[Area]:
        return sorted(self.rooms, key=lambda a: (level_sort_key(a.levels[0] if a.levels else "0"), a.name, a.sid))

    def resolve_room(self, ref: str) -> Optional[Area]:
        """A room by stable id, else by exact (case-insensitive) name when unique."""
        if ref in self.room_by_sid:
            return self.room_by_sid[ref]
        low = ref.strip().lower()
        hits = [a for a in self.rooms if a.name.strip().lower() == low]
        return hits[0] if len(hits) == 1 else None


def response_nodes(ix: MapIndex, choices):
    """``[(room_sid, [node_sid, ...]), ...]`` -> ranked :class:`~.result.ResponseNode` list (a room without nodes
    becomes one node of kind ``room`` at a point inside it)."""
    from .result import KIND_OBJECT, KIND_ROOM, KIND_VIEWPOINT, ResponseNode
    out = []
    rank = 0
    for room_sid, node_sids in choices:
        a = ix.room_by_sid[room_sid]
        level = ";".join(a.levels)
        if not node_sids:
            rank += 1
            x, y = ix.room_point(a)
            out.append(ResponseNode(a.sid, a.name, level, a.sid, KIND_ROOM, a.name, float(x), float(y), 0.0, rank))
            continue
        for nid in node_sids:
            s = ix.node_by_sid[nid]
            rank += 1
            kind = KIND_VIEWPOINT if s.kind == VIEWPOINT else KIND_OBJECT
            out.append(ResponseNode(a.sid, a.name, level, s.sid, kind, node_text(s), float(s.x), float(s.y),
                                    float(s.z or 0.0), rank))
    return out
