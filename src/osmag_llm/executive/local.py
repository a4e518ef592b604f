"""The executive's retriever on an in-process :class:`osmag_llm.retrieval.Retriever` (ROS-free): used by the
evaluators and by ``search_executive`` for the sweep.

* :class:`LocalRetriever` answers rounds: the exclusions, searched rooms and robot level go to the retriever when
  it takes them; otherwise more rooms are asked for and the searched nodes are dropped here.
* :func:`sweep_nodes` turns ``{room stable id: p}`` (the retrieval part's ``room_type_probabilities``) into the
  sweep's room nodes: rooms not searched, most probable first, structure areas and outside left out;
  :func:`drop_transit` leaves out the corridors, stairs and elevators (:func:`transit_kinds`).
"""
import functools
import inspect
from typing import Dict, List, Optional, Sequence, Tuple

from osmag_llm.map.levels import on_level

from . import types as t
from .interfaces import RetrieveRequest, Retriever, drop_excluded, first_rooms

CONNECTORS = ('stairs', 'elevator')     # areas the sweep never searches (level connectors)
TRANSIT = ('corridor',) + CONNECTORS    # areas the robot passes through (corridors: swept only when asked)


@functools.lru_cache(maxsize=1024)
def usage_kind(usage: str) -> str:
    """The room type an ``osmAG:area_usage`` tag names, as the room typing reads it (``Stairs``, ``lift``,
    ``meeting_room``); '' when it names none."""
    if not usage:
        return ''
    from osmag_llm.retrieval.room_typing import named_type
    return named_type(usage, '') or ''


def transit_kinds(osm_map, room_types: Dict[str, str]) -> Dict[str, str]:
    """``{area stable id: kind}`` of the areas that are a corridor, stairs or an elevator: by the usage tag when it
    names a room type, else by the area's most likely room type (``room_types``, ``room_typing.most_likely_types``)."""
    out = {}
    for a in osm_map.areas.values():
        kind = usage_kind(a.usage) or room_types.get(a.sid, '')
        if a.sid and kind in TRANSIT:
            out[a.sid] = kind
    return out


def drop_transit(swept: Sequence[Tuple[t.ResponseNode, float]], transit: Dict[str, str], corridors: bool) \
        -> List[Tuple[t.ResponseNode, float]]:
    """The sweep's rooms without stairs and elevators, and without corridors unless ``corridors``."""
    skip = CONNECTORS if corridors else TRANSIT
    return [(n, p) for n, p in swept if transit.get(n.room_id) not in skip]


def _room_point(area) -> Tuple[float, float]:
    """A point of the room: its centroid when inside it, else the middle of its longest inside chord."""
    from osmag_llm.map.geometry import point_in_polygon
    poly = area.polygon
    cx = sum(p[0] for p in poly) / len(poly)
    cy = sum(p[1] for p in poly) / len(poly)
    if point_in_polygon((cx, cy), poly):
        return cx, cy
    best = poly[0]
    for i in range(len(poly)):
        for j in range(i + 2, len(poly)):
            m = (0.5 * (poly[i][0] + poly[j][0]), 0.5 * (poly[i][1] + poly[j][1]))
            if point_in_polygon(m, poly):
                return m
    return best


def room_response_node(area, rank: int = 0) -> t.ResponseNode:
    x, y = _room_point(area)
    return t.ResponseNode(area.sid, area.name or area.sid, area.level, area.sid, 'room', area.name or area.sid,
                          x, y, 0.0, rank)


def sweep_nodes(osm_map, probabilities: Dict[str, float], searched_room_ids: Sequence[str], robot_level: str = '',
                this_level_only: bool = False) -> List[Tuple[t.ResponseNode, float]]:
    """The sweep's rooms, most probable first (this level's before the others' unless ``this_level_only``)."""
    searched = set(searched_room_ids or ())
    out = []
    for a in osm_map.areas.values():
        if not a.sid or a.sid in searched or a.is_structure or a.area_type == 'outside' or len(a.polygon) < 3 \
                or a.sid not in probabilities or usage_kind(a.usage) in CONNECTORS:
            continue
        here = not robot_level or on_level(a.levels, robot_level)
        if this_level_only and not here:
            continue
        out.append((0 if here else 1, -float(probabilities[a.sid]), a))
    out.sort(key=lambda e: (e[0], e[1], e[2].sid))
    return [(room_response_node(a, i + 1), -negp) for i, (_, negp, a) in enumerate(out)]


def _accepts(fn, *names) -> Optional[str]:
    try:
        params = inspect.signature(fn).parameters
    except (TypeError, ValueError):
        return None
    for n in names:
        if n in params:
            return n
    return None


class LocalRetriever(Retriever):
    """``retrieval.Retriever`` in-process.  ``sweep``: use ``room_type_probabilities`` for the last round."""

    def __init__(self, rt, osm_map=None, sweep: bool = True, this_level_only: bool = False, max_rooms: int = 0,
                 max_nodes_per_room: int = 0):
        self.rt = rt
        self.map = osm_map if osm_map is not None else getattr(rt, 'map', None)
        self.sweep = sweep
        self.this_level_only = this_level_only
        self.max_rooms, self.max_nodes_per_room = int(max_rooms), int(max_nodes_per_room)
        self._sweep_error = ''

    @staticmethod
    def _nodes(res) -> List[t.ResponseNode]:
        return [t.ResponseNode(n.room_id, n.room_name, n.level, n.node_id, n.kind, n.label, n.x, n.y, n.z, n.rank)
                for n in res.nodes]

    def _call(self, query, mode, max_rooms, max_nodes, **extra):
        res = self.rt.retrieve(query, mode, max_rooms, max_nodes, **extra)
        if res.outcome == 3:        # BAD_QUERY
            raise t.BadQuery(res.message or 'bad query')
        if res.outcome not in (0, 1):
            raise t.RetrievalError('%s: %s' % (res.outcome_name, res.message))
        return res

    def retrieve(self, query, mode, timeout_s, should_stop):
        res = self._call(query, mode, self.max_rooms, self.max_nodes_per_room)
        return t.Answer(self._nodes(res), True, res.message, res.backend, res.fallback_used)

    def _backend_round(self, req: RetrieveRequest):
        """The offline backend's own answer with the exclusions, when the orchestrator cannot pass them."""
        cfg = getattr(self.rt, 'cfg', None)
        if cfg is None or getattr(cfg, 'backend', '') != 'offline' or not hasattr(self.rt, 'offline'):
            return None
        off = self.rt.offline()
        if not all(_accepts(off.retrieve, k) for k in ('robot_level', 'exclude', 'searched')):
            return None
        res = off.retrieve(req.query, req.max_rooms or self.max_rooms or cfg.max_rooms,
                           req.max_nodes_per_room or self.max_nodes_per_room or cfg.max_nodes_per_room,
                           robot_level=req.robot_level, exclude=list(req.exclude_node_ids),
                           searched=list(req.searched_room_ids))
        if res.outcome == 3:
            raise t.BadQuery(res.message or 'bad query')
        if res.outcome not in (0, 1):
            raise t.RetrievalError('%s: %s' % (res.outcome_name, res.message))
        return t.Answer(self._nodes(res), True, res.message, res.backend, res.fallback_used)

    def retrieve_round(self, req: RetrieveRequest, should_stop) -> t.Answer:
        fn = self.rt.retrieve
        if not _accepts(fn, 'exclude_node_ids', 'exclude'):
            ans = self._backend_round(req)
            if ans is not None:
                return drop_excluded(ans, req.exclude_node_ids)
        extra = {}
        k_ex = _accepts(fn, 'exclude_node_ids', 'exclude')
        k_se = _accepts(fn, 'searched_room_ids', 'searched')
        k_lv = _accepts(fn, 'robot_level')
        if k_lv:
            extra[k_lv] = req.robot_level
        max_rooms = req.max_rooms or self.max_rooms
        if k_ex and k_se:
            extra[k_ex], extra[k_se] = list(req.exclude_node_ids), list(req.searched_room_ids)
        elif req.exclude_node_ids:
            # the retriever cannot exclude: ask for the searched rooms more, and drop the searched nodes here
            base = max_rooms or int(getattr(getattr(self.rt, 'cfg', None), 'max_rooms', 3) or 3)
            max_rooms = min(50, base + len(set(req.searched_room_ids)) + 1)
        res = self._call(req.query, req.mode, max_rooms, req.max_nodes_per_room or self.max_nodes_per_room, **extra)
        ans = t.Answer(self._nodes(res), True, res.message, res.backend, res.fallback_used)
        ans = drop_excluded(ans, req.exclude_node_ids)
        if not (k_ex and k_se) and req.exclude_node_ids:
            ans.nodes = first_rooms(ans.nodes, req.searched_room_ids, req.max_rooms or self.max_rooms or 3)
        return ans

    def typing_model(self):
        cfg = getattr(self.rt, 'cfg', None)
        return (getattr(cfg, 'model_dir', '') or '', cfg.resolved_cache_dir() if cfg is not None else '')
