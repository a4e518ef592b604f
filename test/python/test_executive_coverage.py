"""The views that cover a swept room (executive/coverage.py, ROS-free): inside the outline, at most the limit,
spread over the room, one view for a small or degenerate room and for a corridor."""
import math

from osmag_llm.executive import ResponseNode
from osmag_llm.executive.coverage import grid_points, room_views
from osmag_llm.map.geometry import point_in_polygon

OFFICE = [(0.0, 0.0), (20.0, 0.0), (20.0, 14.0), (0.0, 14.0)]
L_ROOM = [(0.0, 0.0), (12.0, 0.0), (12.0, 3.0), (3.0, 3.0), (3.0, 12.0), (0.0, 12.0)]


class Area(object):
    def __init__(self, polygon, usage=''):
        self.polygon, self.usage = polygon, usage


def _covered(poly, pts, radius, step=0.25):
    """Share of a fine sample of the room within ``radius`` of some view."""
    xs, ys = [p[0] for p in poly], [p[1] for p in poly]
    n = hit = 0
    y = min(ys) + step / 2
    while y < max(ys):
        x = min(xs) + step / 2
        while x < max(xs):
            if point_in_polygon((x, y), poly):
                n += 1
                hit += any(math.hypot(x - p[0], y - p[1]) <= radius + 1e-9 for p in pts)
            x += step
        y += step
    return hit / float(n)


def test_enough_views_cover_every_point_of_the_room_within_the_radius():
    for poly in (OFFICE, L_ROOM):
        pts = grid_points(poly, 3.5, 100)
        assert pts and all(point_in_polygon(p, poly) for p in pts)
        assert _covered(poly, pts, 3.5) > 0.97, poly    # the L's inner corner cells have their centre outside


def test_the_limit_widens_the_grid_and_keeps_the_views_spread():
    pts = grid_points(OFFICE, 3.5, 4)
    assert 2 <= len(pts) <= 4 and all(point_in_polygon(p, OFFICE) for p in pts)
    assert min(math.hypot(a[0] - b[0], a[1] - b[1]) for i, a in enumerate(pts) for b in pts[i + 1:]) > 5.0
    assert _covered(OFFICE, pts, 7.0) > 0.99            # four views of a 20 x 14 m room: nothing 7 m from all
    assert len(grid_points(OFFICE, 3.5, 100)) > len(pts)
    assert all(point_in_polygon(p, L_ROOM) for p in grid_points(L_ROOM, 3.5, 4))


def test_one_view_for_small_rooms_one_view_limits_and_degenerate_outlines():
    node = ResponseNode('r1', 'store', '1', 'r1', 'room', 'store', 1.5, 1.5)
    assert room_views(Area([(0, 0), (3, 0), (3, 3), (0, 3)]), node, 3.5, 4) == [node]
    assert room_views(Area(OFFICE), node, 3.5, 1) == [node]
    assert room_views(None, node, 3.5, 4) == [node]
    assert room_views(Area([(0, 0), (30, 0), (30, 6), (0, 6)], 'corridor'), node, 3.5, 4) == [node]
    assert len(room_views(Area([(0, 0), (30, 0), (30, 6), (0, 6)], 'lab'), node, 3.5, 4)) > 1
    for bad in ([(0, 0), (5, 0), (10, 0)], [(0, 0), (float('nan'), 1), (2, 2)], [(0, 0), (1, 1)]):
        assert room_views(Area(bad), node, 3.5, 4) == [node], bad


def test_views_are_room_nodes_of_that_room_with_their_own_ids():
    node = ResponseNode('r9', 'open office', '2', 'r9', 'room', 'open office', 10.0, 7.0, rank=3)
    views = room_views(Area(OFFICE), node, 3.5, 4)
    assert len(views) > 1 and views[0].node_id == 'r9'
    assert [v.node_id for v in views[1:]] == ['r9/%d' % k for k in range(2, len(views) + 1)]
    assert all(v.kind == 'room' and v.room_id == 'r9' and v.level == '2' and v.rank == 3 for v in views)
    assert len(set((v.x, v.y) for v in views)) == len(views)
