"""Expected-cost order of the search's candidates (ROS-free): rooms within an answer, nodes within a room.

A room's likelihood is ``rank_decay ** (k - 1)`` for the answer's k-th room (a sweep room: its type probability),
a node's within its room ``rank_decay ** (j - 1)``.  Searching candidate i costs ``d_i + c`` (planned path length
from the robot, plus ``room_search_cost_m`` for a room, a quarter of it for a node); for independent candidates the
order of decreasing ``p_i / cost_i`` minimises the expected cost of the search, and picking the next room greedily
from where the robot stands keeps the travel short.  A room is finished before the next is chosen.  One
:class:`~.interfaces.PathLengths` call per choice (all remaining candidates' approach poses at once).  A candidate on
another level than the robot's is not asked of the planner (it plans on the current level's grid only and would
answer unreachable): its length is the straight line plus ``level_change_cost_m``.
"""
from typing import Dict, List, Optional, Sequence, Tuple

from . import types as t
from .interfaces import EuclideanPathLengths, PathLengths, lengths_or_straight



class Candidate(object):
    """A node of the current round with its approach pose (None: no pose) and likelihood."""
    __slots__ = ('visit', 'pose', 'p', 'length')

    def __init__(self, visit: t.Visit, pose: Optional[t.Pose2D], p: float):
        self.visit, self.pose, self.p, self.length = visit, pose, p, None


class RoomGroup(object):
    """The candidates of one room, in the answer's order."""

    def __init__(self, room_id: str, p: float):
        self.room_id, self.p, self.items = room_id, p, []   # type: str, float, List[Candidate]


def group_rooms(visits: Sequence[t.Visit], decay: float, room_p: Optional[Dict[str, float]] = None) \
        -> List[RoomGroup]:
    """Rooms in the order they first appear; likelihoods by rank (or ``room_p`` per room id)."""
    groups, by_id = [], {}   # type: List[RoomGroup], Dict[str, RoomGroup]
    for v in visits:
        g = by_id.get(v.node.room_id)
        if g is None:
            p = room_p.get(v.node.room_id, 0.0) if room_p else decay ** len(groups)
            g = RoomGroup(v.node.room_id, p)
            by_id[v.node.room_id] = g
            groups.append(g)
        g.items.append(Candidate(v, v.pose, decay ** len(g.items)))
    return groups


class CostOrder(object):
    """Chooses the next room and orders its nodes (``order`` 'cost'), or keeps the answer's order ('rank')."""

    def __init__(self, path_lengths: Optional[PathLengths], order: str = 'cost', room_search_cost_m: float = 8.0,
                 level_change_cost_m: float = 30.0, timeout_s: float = 5.0):
        self.primary = path_lengths
        self.fallback = EuclideanPathLengths(level_change_cost_m)
        self.order = order
        self.room_cost = float(room_search_cost_m)
        self.timeout_s = timeout_s
        self.calls = 0

    def _lengths(self, start: t.Pose2D, items: List[Candidate], level: str) -> None:
        here = [c for c in items if c.visit.node.on_level(level)]
        other = [c for c in items if not c.visit.node.on_level(level)]
        if other:       # another level: straight line + level_change_cost_m (the planner plans this level only)
            for c, d in zip(other, self.fallback.lengths(start, [c.pose for c in other], level,
                                                         [_level_of(c.visit.node, level) for c in other])):
                c.length = float(d)
            if not here:
                self.calls += 1
                return
        items = here
        goals = [c.pose for c in items]
        levels = [_level_of(c.visit.node, level) for c in items]
        out = lengths_or_straight(self.primary, self.fallback, start, goals, level, levels, self.timeout_s)
        self.calls += 1
        for c, d in zip(items, out):
            c.length = float(d)

    def next_room(self, rooms: List[RoomGroup], start: Optional[t.Pose2D], level: str) -> Tuple[RoomGroup, bool]:
        """The room to search next (removed from ``rooms``), its nodes in search order; the flag is true when
        every candidate of it is unreachable by the planner."""
        if self.order != 'cost' or start is None or len(rooms) == 1 and len(rooms[0].items) == 1:
            g = rooms.pop(0)
            return g, False
        items = [c for g in rooms for c in g.items if c.pose is not None]
        if items:
            self._lengths(start, items, level)
        best, best_score = None, None
        for g in rooms:
            ds = [c.length for c in g.items if c.pose is not None and c.length is not None and c.length >= 0]
            score = g.p / (min(ds) + self.room_cost) if ds else -1.0
            if best_score is None or score > best_score:
                best, best_score = g, score
        rooms.remove(best)
        unreachable = bool(best.items) and all(c.pose is not None and c.length is not None and c.length < 0
                                               for c in best.items)
        node_cost = self.room_cost / 4.0
        best.items.sort(key=lambda c: (-(c.p / (c.length + node_cost)) if c.length is not None and c.length >= 0
                                       else 1.0))
        return best, unreachable


def _level_of(node: t.ResponseNode, robot_level: str) -> str:
    """'' when the node is on the robot's level, else its (first) level."""
    return '' if node.on_level(robot_level) else node.levels()[0]

