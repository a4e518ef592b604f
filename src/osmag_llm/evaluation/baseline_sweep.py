"""The baseline sweep (ROS-free): no retrieval; visit the nearest unvisited room of the query's most plausible kind
first, then the nearest unvisited room of any kind, until the object is seen or the room budget is spent.

The kinds come from the query's own room constraint or from the evaluation's generator-independent table
(:mod:`.room_prior`), the rooms' kinds from their names, usage tags and descriptions.  "Nearest" is the straight
line from the robot to the room's visit point (``MapApproacher`` on the room: a free point facing its centre);
the drive itself is the planner's path, with the same pinned detector as the executive's episodes (head sweep at
each room, forward checks on the way).  Rooms the planner cannot reach are dropped (not counted).  Run on the same
episodes as the executive, it shows when a longer search merely sweeps more rooms.
"""
import math
from typing import List, Tuple

from .room_prior import plausible_kinds, room_kinds


def _rooms(world, level: str, approacher):
    from ..executive import types as t
    out = []
    for a in world.osm_map.areas.values():
        if a.is_structure or a.area_type == "outside" or len(a.polygon) < 3 or level not in a.levels:
            continue
        try:
            pose = approacher.approach(t.ResponseNode(a.sid, a.name, level, a.sid, "room", a.name, 0.0, 0.0))
        except t.StepError:
            continue
        out.append((a, pose))
    return out


def run_sweep(world, approacher, nav, det, robot, query: str, object_name: str, budget_rooms: int) \
        -> Tuple[bool, int, bool, str]:
    """(found, rooms visited, found on the way, message); the robot's odometer holds the distance driven."""
    kinds = plausible_kinds(query, object_name)
    todo = _rooms(world, robot.level, approacher)
    first = [(a, p) for a, p in todo if set(room_kinds(a)) & set(kinds)]
    visited = 0
    order = []  # type: List[str]
    while todo and (budget_rooms <= 0 or visited < budget_rooms):
        pool = first if first else todo
        a, pose = min(pool, key=lambda ap: (math.hypot(ap[1].x - robot.x, ap[1].y - robot.y), ap[0].id))
        todo = [x for x in todo if x[0] is not a]
        first = [x for x in first if x[0] is not a]
        det.watch_start(object_name, 120.0)
        nav_res = nav.navigate(pose, 120.0, lambda: det.watch_hit() is not None)
        hit = det.watch_hit()
        det.watch_stop()
        if hit is not None:
            return True, visited + 1, True, "seen on the way to %s (%s)" % (a.name, ", ".join(order[-3:]))
        if not nav_res.ok:
            continue
        visited += 1
        order.append(a.name)
        if det.detect(object_name, None, 60.0, lambda: False).found:
            return True, visited, False, "found in %s after %d room(s)" % (a.name, visited)
    return False, visited, False, "not found in %d room(s)%s" % (visited, " (budget)" if todo else "")
