"""Views that cover a room (ROS-free): where the robot stops to look when it searches a whole room (the sweep).

One stop at the room's centre sees a small room; a 20 x 14 m open office needs several.  :func:`room_views`
lays a square grid over the room's bounding box with spacing ``radius * sqrt(2)`` (every point of a cell is within
``radius`` of its centre), keeps the cell centres inside the room's outline, and widens the spacing until at most
``per_room`` are left.  The views are kind ``room`` nodes of that room at those points (the approach pose goes to
a free spot near each); the first keeps the room's own node id, the others get ``<room id>/<k>``.  A room whose
grid has no centre inside it (narrow, L-shaped) keeps its one view, and so does a corridor (``osmAG:area_usage``
``corridor``): the robot drives through corridors watching ahead, and stopping along one is not searching a room.
"""
import math
from dataclasses import replace
from typing import List, Sequence, Tuple

from . import types as t

Point = Tuple[float, float]
ONE_VIEW_USAGES = ('corridor',)
MAX_WIDEN = 40          # spacing steps of x 1.15 before giving up on fewer views (a degenerate outline)


def grid_points(polygon: Sequence[Point], radius: float, per_room: int) -> List[Point]:
    """Cell centres of the covering grid inside ``polygon``, at most ``per_room`` of them (row by row)."""
    from osmag_llm.map.geometry import point_in_polygon
    if per_room <= 1 or radius <= 0 or len(polygon) < 3:
        return []
    xs = [p[0] for p in polygon]
    ys = [p[1] for p in polygon]
    w, h = max(xs) - min(xs), max(ys) - min(ys)
    if not (math.isfinite(w) and math.isfinite(h)) or w <= 0 or h <= 0:
        return []
    step = radius * math.sqrt(2.0)
    for _ in range(MAX_WIDEN):
        nx, ny = max(1, int(math.ceil(w / step))), max(1, int(math.ceil(h / step)))
        pts = [(min(xs) + (i + 0.5) * w / nx, min(ys) + (j + 0.5) * h / ny) for j in range(ny) for i in range(nx)]
        pts = [p for p in pts if point_in_polygon(p, polygon)]
        if len(pts) <= per_room:
            return pts
        step *= 1.15
    return []


def room_views(area, node: t.ResponseNode, radius: float, per_room: int) -> List[t.ResponseNode]:
    """The views of ``area`` that search it (``node``: its one room node); ``[node]`` when one is enough."""
    if area is None or getattr(area, 'usage', '') in ONE_VIEW_USAGES:
        return [node]
    pts = grid_points(area.polygon, radius, per_room)
    if len(pts) <= 1:
        return [node]
    return [replace(node, node_id=node.node_id if k == 0 else '%s/%d' % (node.node_id, k + 1), x=p[0], y=p[1])
            for k, p in enumerate(pts)]
