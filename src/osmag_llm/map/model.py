"""Data classes of the osmAG map model (ROS-free).  Built by :mod:`osmag_llm.map.loader`."""
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

from .geometry import Point, point_in_polygon, polygon_area, boundary_distance
from .levels import level_speller, levels_overlap, sorted_levels

# How a reference (parent / from / to / room) was resolved.
BY_ID = "id"
BY_NAME = "name"
INFERRED = "inferred"
UNRESOLVED = "unresolved"
NONE = "none"          # no reference tag and nothing to infer
CONTAINED = "contained"  # semantic node without osmAG:parent: room = the smallest area containing it


@dataclass
class Node:
    id: str
    lat: float
    lon: float
    x: float
    y: float
    tags: Dict[str, str]
    line: Optional[int] = None


@dataclass
class Area:
    id: str
    name: str
    level_raw: str                  # the `level` tag as written ("" when absent)
    levels: List[str]               # effective levels (inherited from the parent, else ["0"])
    area_type: str                  # osmAG:areaType: room | structure | outside | ""
    usage: str                      # osmAG:area_usage
    height: Optional[float]
    node_ids: List[str]             # ring without the closing repeat
    polygon: List[Point]            # metres, osmag frame, open ring
    tags: Dict[str, str]
    line: Optional[int] = None
    parent_ref: str = ""            # raw osmAG:parent
    parent: Optional[str] = None    # resolved parent area id
    parent_how: str = NONE
    sid: str = ""                   # stable short id
    description: str = ""
    area_m2: float = 0.0

    @property
    def level(self) -> str:
        """Effective level string; ';'-joined when the area spans several levels."""
        return ";".join(self.levels)

    @property
    def is_structure(self) -> bool:
        return self.area_type == "structure"

    def contains(self, p: Point) -> bool:
        return point_in_polygon(p, self.polygon)

    def label(self) -> str:
        return "way %s '%s'" % (self.id, self.name) if self.name else "way %s" % self.id


@dataclass
class Passage:
    id: str
    name: str
    level_raw: str
    levels: List[str]
    passage_type: str
    node_ids: List[str]
    a: Point
    b: Point
    tags: Dict[str, str]
    line: Optional[int] = None
    from_ref: str = ""
    to_ref: str = ""
    from_area: Optional[str] = None
    to_area: Optional[str] = None
    from_how: str = NONE
    to_how: str = NONE

    @property
    def level(self) -> str:
        return ";".join(self.levels)

    @property
    def midpoint(self) -> Point:
        return (0.5 * (self.a[0] + self.b[0]), 0.5 * (self.a[1] + self.b[1]))

    @property
    def width(self) -> float:
        return ((self.a[0] - self.b[0]) ** 2 + (self.a[1] - self.b[1]) ** 2) ** 0.5

    def label(self) -> str:
        return "way %s '%s'" % (self.id, self.name) if self.name else "way %s" % self.id


@dataclass
class Furniture:
    id: str
    name: str
    furniture_type: str
    node_ids: List[str]
    polygon: List[Point]
    closed: bool
    tags: Dict[str, str]
    parent_ref: str = ""
    line: Optional[int] = None


OBJECT = "object"
VIEWPOINT = "viewpoint"


@dataclass
class SemanticNode:
    id: str                         # OSM node id
    sid: str                        # stable short id (o… / v…)
    kind: str                       # "object" | "viewpoint"
    label: str                      # object name, or the viewpoint's observed list as written
    observed: List[str]             # viewpoint: the list items; object: [label]
    x: float
    y: float
    lat: float
    lon: float
    level: str
    room: Optional[str]             # area id
    room_how: str
    tags: Dict[str, str]
    z: Optional[float] = None
    yaw: Optional[float] = None
    line: Optional[int] = None


@dataclass
class RefStats:
    by_id: int = 0
    by_name: int = 0
    inferred: int = 0
    unresolved: int = 0

    def add(self, how: str) -> None:
        if how == BY_ID:
            self.by_id += 1
        elif how == BY_NAME:
            self.by_name += 1
        elif how == INFERRED:
            self.inferred += 1
        elif how == UNRESOLVED:
            self.unresolved += 1

    def as_dict(self) -> Dict[str, int]:
        return {"by_id": self.by_id, "by_name": self.by_name, "inferred": self.inferred,
                "unresolved": self.unresolved}


@dataclass
class OsmagMap:
    """A loaded osmAG / semantic-osmAG map.  Element dicts keep file order."""

    path: str
    origin_lat: float
    origin_lon: float
    origin_source: str                              # "root" | "first_node"
    nodes: Dict[str, Node] = field(default_factory=dict)
    areas: Dict[str, Area] = field(default_factory=dict)
    passages: Dict[str, Passage] = field(default_factory=dict)
    furniture: Dict[str, Furniture] = field(default_factory=dict)
    semantic_nodes: Dict[str, SemanticNode] = field(default_factory=dict)   # keyed by stable id
    warnings: list = field(default_factory=list)
    ref_stats: RefStats = field(default_factory=RefStats)
    _tree: object = field(default=None, repr=False, compare=False)         # see ``tree``
    _tree_data: bytes = field(default=b"", repr=False, compare=False)     # the bytes ``tree`` is parsed from
    content_hash: str = ""                          # sha256 of the file bytes

    @property
    def tree(self):
        """The file's lxml ElementTree (for the editors' round-trip writing).  A map read by streaming
        (:func:`.loader.load_map`) parses it on first use, once; ``None`` for a map built without one."""
        if self._tree is None and self._tree_data:
            from .xml_io import parse_osm_bytes
            self._tree = parse_osm_bytes(self._tree_data, self.path)
            self._tree_data = b""
        return self._tree

    @tree.setter
    def tree(self, tree) -> None:
        self._tree = tree
        self._tree_data = b""

    # ---- queries -------------------------------------------------------------------------------------------
    def levels(self) -> List[str]:
        lv = set()  # type: set
        for a in self.areas.values():
            lv.update(a.levels)
        for p in self.passages.values():
            lv.update(p.levels)
        return sorted_levels(lv)

    def level_speller(self):
        """A level as the areas spell it now ("1.0" -> "1"; :func:`.levels.level_speller`), for containment."""
        return level_speller(lv for a in self.areas.values() for lv in a.levels)

    def areas_on_level(self, level: str) -> List[Area]:
        return [a for a in self.areas.values() if level in a.levels]

    def passages_on_level(self, level: str) -> List[Passage]:
        return [p for p in self.passages.values() if level in p.levels]

    def children(self, area_id: str) -> List[Area]:
        return [a for a in self.areas.values() if a.parent == area_id]

    def top_areas(self) -> List[Area]:
        return [a for a in self.areas.values() if a.parent is None]

    def ancestors(self, area_id: str) -> List[Area]:
        out = []
        seen = set()
        cur = self.areas[area_id].parent
        while cur is not None and cur not in seen:
            seen.add(cur)
            out.append(self.areas[cur])
            cur = self.areas[cur].parent
        return out

    def leaf_areas(self) -> List[Area]:
        parents = set(a.parent for a in self.areas.values() if a.parent)
        return [a for a in self.areas.values() if a.id not in parents]

    def find_areas(self, name_or_id: str, level: Optional[str] = None) -> List[Area]:
        """Areas whose id, stable id or name equals ``name_or_id`` (optionally on ``level``)."""
        out = [a for a in self.areas.values() if name_or_id in (a.id, a.sid, a.name)]
        if level is not None:
            out = [a for a in out if level in a.levels]
        return out

    def area_by_sid(self, sid: str) -> Optional[Area]:
        for a in self.areas.values():
            if a.sid == sid:
                return a
        return None

    def area_at(self, p: Point, level: Optional[str] = None, rooms_first: bool = True) -> Optional[Area]:
        """The smallest area containing ``p`` (non-structure areas first when ``rooms_first``)."""
        cands = [a for a in self.areas.values()
                 if (level is None or level in a.levels) and a.contains(p)]
        if not cands:
            return None
        cands.sort(key=lambda a: ((a.is_structure if rooms_first else False), a.area_m2, a.id))
        return cands[0]

    def semantic_in(self, area_id: str) -> List[SemanticNode]:
        return [s for s in self.semantic_nodes.values() if s.room == area_id]

    def passage_graph(self) -> Dict[str, List[Tuple[str, str]]]:
        """Area id -> [(passage id, neighbour area id)], for passages whose both ends resolved."""
        g = {aid: [] for aid in self.areas}  # type: Dict[str, List[Tuple[str, str]]]
        for p in self.passages.values():
            if p.from_area and p.to_area and p.from_area != p.to_area:
                g[p.from_area].append((p.id, p.to_area))
                g[p.to_area].append((p.id, p.from_area))
        return g

    def graph_edges(self) -> List[Tuple[str, str, str]]:
        return [(p.from_area, p.to_area, p.id) for p in self.passages.values()
                if p.from_area and p.to_area and p.from_area != p.to_area]

    def bbox(self) -> Tuple[float, float, float, float]:
        pts = [pt for a in self.areas.values() for pt in a.polygon]
        if not pts:
            pts = [(n.x, n.y) for n in self.nodes.values()]
        xs = [p[0] for p in pts]
        ys = [p[1] for p in pts]
        return (min(xs), min(ys), max(xs), max(ys))

    def warning_codes(self) -> Dict[str, int]:
        out = {}  # type: Dict[str, int]
        for w in self.warnings:
            out[w.code] = out.get(w.code, 0) + 1
        return out
