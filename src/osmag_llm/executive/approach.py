"""Fallback approach poses from the map alone, for when no ``osmag/approach_pose`` service runs (ROS-free).

* **viewpoint** node: its own position and heading (``semantic_osmAG:yaw``; none: facing the room's interior);
  when it is closer than ``clearance`` to a wall, the nearest free spot within ``max_distance`` keeping the heading.
* **object** node: a free point ``distance`` (1 m) from the object, preferably towards its room's interior,
  facing the object.  Candidates lie on rings from ``min_distance`` to ``max_distance`` (0.1 m apart, every 15
  deg), scored by |r - distance| + 0.5 * (angle off the direction to the room's interior) / pi; a candidate must be
  inside the object's room, at least ``clearance`` from every wall, at least ``object_clearance`` from every other
  object node of the room (a crude stand-in for furniture), and see the object (the segment to it crosses no wall
  except in its last 0.3 m).
* **room** (a response node that is the room itself, or one of the views that cover it): the node's own position
  when it is a free point of the room, else the room's centroid when inside, else an interior point; facing the
  room's centroid (or east).

The navigator's approach-pose service knows the occupancy grid (furniture, inflation, reachability); this fallback
knows only the osmAG walls and the semantic nodes, so it is meant for the simulator and for robots without it.
"""
import math
from typing import Dict, List, Optional, Tuple

from osmag_llm.map.geometry import interior_point, point_in_polygon, polygon_centroid
from osmag_llm.map.walls import distance_to_walls, level_walls, segment_blocked
from osmag_llm.pose import angle_diff

from .interfaces import Approacher
from .types import Pose2D, ResponseNode, StepError


def _angdiff(a: float, b: float) -> float:
    return abs(angle_diff(a, b))


class MapApproacher(Approacher):

    def __init__(self, osm_map, distance: float = 1.0, min_distance: float = 0.6, max_distance: float = 1.5,
                 clearance: float = 0.4, object_clearance: float = 0.35, frame_id: str = 'osmag'):
        self.map = osm_map
        self.distance = float(distance)
        self.min_distance = float(min_distance)
        self.max_distance = float(max_distance)
        self.clearance = float(clearance)
        self.object_clearance = float(object_clearance)
        self.frame_id = frame_id
        self._walls = {}   # type: Dict[str, object]

    def use_map(self, osm_map) -> None:
        """Approach the nodes of ``osm_map`` from now on (a moved node where it was seen last)."""
        if osm_map is not self.map:
            self.map, self._walls = osm_map, {}

    def walls(self, level: str):
        if level not in self._walls:
            self._walls[level] = level_walls(self.map, level)
        return self._walls[level]

    # ------------------------------------------------------------------
    def _room(self, node: ResponseNode, sem=None):
        area = self.map.area_by_sid(node.room_id) if node.room_id else None
        if area is None and sem is not None and sem.room in self.map.areas:
            area = self.map.areas[sem.room]
        if area is None:
            area = self.map.area_at((node.x, node.y), (node.levels() or [None])[0])
        return area

    @staticmethod
    def _inside_point(area) -> Tuple[float, float]:
        c = polygon_centroid(area.polygon)
        if point_in_polygon(c, area.polygon):
            return c
        return interior_point(area.polygon)

    def _free(self, p, walls, area, others, target=None) -> bool:
        if area is not None and not point_in_polygon(p, area.polygon):
            return False
        if distance_to_walls(walls, p) < self.clearance:
            return False
        if any(math.hypot(p[0] - o[0], p[1] - o[1]) < self.object_clearance for o in others):
            return False
        if target is not None and segment_blocked(walls, p, target, 0.3):
            return False
        return True

    def _rings(self) -> List[float]:
        n = int(round((self.max_distance - self.min_distance) / 0.1)) + 1
        radii = [self.min_distance + 0.1 * k for k in range(max(1, n))]
        return sorted(radii, key=lambda r: abs(r - self.distance))

    def approach(self, node: ResponseNode, timeout_s: float = 0.0) -> Pose2D:
        sem = self.map.semantic_nodes.get(node.node_id)
        level = (sem.level if sem is not None else '') or (node.levels() or [''])[0]
        walls = self.walls(level)
        area = self._room(node, sem)
        x, y = (sem.x, sem.y) if sem is not None else (node.x, node.y)
        others = [(s.x, s.y) for s in self.map.semantic_nodes.values()
                  if s.kind == 'object' and s.sid != node.node_id and area is not None and s.room == area.id]

        if node.kind == 'room':
            if area is None:
                raise StepError('room %s (%s) is not an area of the map' % (node.room_id, node.room_name))
            p = (x, y) if self._free((x, y), walls, area, []) else self._inside_point(area)   # a view's own spot
            c = polygon_centroid(area.polygon)
            yaw = math.atan2(c[1] - p[1], c[0] - p[0]) if math.hypot(c[0] - p[0], c[1] - p[1]) > 0.1 else 0.0
            return Pose2D(p[0], p[1], yaw, self.frame_id, 'room', 'a free point of room %s' % area.name)

        inner = self._inside_point(area) if area is not None else None
        if node.kind == 'viewpoint':
            yaw = sem.yaw if sem is not None and sem.yaw is not None else (
                math.atan2(inner[1] - y, inner[0] - x) if inner is not None else 0.0)
            if self._free((x, y), walls, area, []):
                return Pose2D(x, y, yaw, self.frame_id, 'viewpoint', 'the viewpoint itself')
            best = None
            for r in sorted(self._rings() + [0.1 * k for k in range(1, 6)]):
                for k in range(24):
                    a = 2 * math.pi * k / 24
                    p = (x + r * math.cos(a), y + r * math.sin(a))
                    if self._free(p, walls, area, []):
                        best = p
                        break
                if best is not None:
                    break
            if best is None:
                raise StepError('viewpoint %s: no free spot within %.1f m' % (node.node_id, self.max_distance))
            return Pose2D(best[0], best[1], yaw, self.frame_id, 'viewpoint',
                          'viewpoint moved %.2f m off a wall' % math.hypot(best[0] - x, best[1] - y))

        # object (or unknown kind): a free point around it, towards the room's interior
        prefer = math.atan2(inner[1] - y, inner[0] - x) if inner is not None else None
        best, best_score = None, float('inf')
        for r in self._rings():
            if best is not None and abs(r - self.distance) > best_score:
                break
            for k in range(24):
                a = 2 * math.pi * k / 24
                score = abs(r - self.distance) + (0.5 * _angdiff(a, prefer) / math.pi if prefer is not None else 0.0)
                if score >= best_score:
                    continue
                p = (x + r * math.cos(a), y + r * math.sin(a))
                if self._free(p, walls, area, others, (x, y)):
                    best, best_score = p, score
        if best is None:
            raise StepError('object %s (%s): no free point %.1f-%.1f m away in %s with a view of it'
                            % (node.node_id, node.label, self.min_distance, self.max_distance,
                               area.name if area is not None else 'its room'))
        yaw = math.atan2(y - best[1], x - best[0])
        return Pose2D(best[0], best[1], yaw, self.frame_id, 'object',
                      '%.2f m from the object' % math.hypot(x - best[0], y - best[1]))


class NodeApproacher(Approacher):
    """Without a map: the node's own position (the navigator snaps it to free space, or fails)."""

    def __init__(self, frame_id: Optional[str] = None):
        self.frame_id = frame_id

    def approach(self, node: ResponseNode, timeout_s: float = 0.0) -> Pose2D:
        return Pose2D(node.x, node.y, 0.0, self.frame_id or node.frame_id, 'node', 'the node itself (no map)')
