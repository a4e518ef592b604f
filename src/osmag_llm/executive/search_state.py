"""What one search has done so far and when it must stop (ROS-free; used by :mod:`.search`): :class:`Stop`
(preemption, the goal's deadline, the distance budget), :class:`SearchState` (nodes tried, rooms started / arrived
/ searched, poses searched per level, other-level visits, the room budget)."""
from typing import List

from osmag_llm.map.observations import label_words, names_object

from . import types as t


class Stop(object):
    """Preemption, the goal's deadline and the distance budget of one search."""

    def __init__(self, clock, deadline, requested, odo, budget_m):
        self.clock, self.deadline, self.requested, self.odo, self.budget_m = clock, deadline, requested, odo, budget_m
        self.odo0 = odo()

    def expired(self):
        return self.clock() >= self.deadline

    def __call__(self):
        return bool(self.requested()) or self.expired()

    def driven(self):
        return max(0.0, self.odo() - self.odo0)

    def over_distance(self):
        return self.budget_m > 0 and self.driven() >= self.budget_m

    def remaining(self, cap):
        return max(0.01, min(cap, self.deadline - self.clock()))


class SearchState(object):
    """What one search has done so far."""

    def __init__(self, budget_rooms):
        self.budget_rooms = budget_rooms
        self.tried = set()          # node ids answered in a round (never asked for again)
        self.rooms_searched = []    # room ids where a detection ran
        self.rooms_started = set()  # rooms the robot was sent to (the room budget)
        self.rooms_arrived = set()  # rooms where it arrived at a node
        self.searched = []          # (pose, level) where a detection ran to the end
        self.other_level = []       # visits skipped: another level
        self.other_level_rooms = set()  # their rooms (excluded from later rounds)
        self.last_pose = None

    def budget_spent(self, cfg, room_id=None, stop=None):
        if stop is not None and stop.over_distance():
            return True
        if self.budget_rooms > 0 and len(self.rooms_started) >= self.budget_rooms:
            return room_id is None or room_id not in self.rooms_started
        return False


def last_message(visits: List[t.Visit], *statuses) -> str:
    msgs = [v.message for v in visits if v.status in statuses and v.message]
    return msgs[-1] if msgs else '-'


def _is_the_object(items, object_name: str) -> bool:
    """One of ``items`` (a node's label or a viewpoint's list) is the object: its label names it and is at least as
    specific ("electric kettle" for "kettle", not "microphone" for "podium microphone")."""
    want = set(label_words(object_name))
    return any(names_object(x.strip(), object_name) and want <= set(label_words(x)) for x in items)


def map_node_missed(visits: List[t.Visit], object_name: str) -> bool:
    """True when a node of the map that is the object (an object node, or a viewpoint listing it) was searched
    without seeing it: the object was mapped and has moved."""
    return any(v.status == t.SEARCHED and v.node.kind in ('object', 'viewpoint') and
               _is_the_object([v.node.label] if v.node.kind == 'object' else v.node.label.split(','), object_name)
               for v in visits)


def map_exhausted(osm_map, visits: List[t.Visit], object_name: str) -> bool:
    """True when the map has nodes that are the object and every one of them was searched without seeing it: the
    object moved, and the map (and a retrieval round on it) has nothing more to say where it is."""
    if osm_map is None:
        return False
    mine = set(sid for sid, n in osm_map.semantic_nodes.items()
               if n.kind in ('object', 'viewpoint') and _is_the_object([n.label] if n.kind == 'object' else
                                                                       n.observed, object_name))
    return bool(mine) and mine <= set(v.node.node_id for v in visits if v.status == t.SEARCHED)
