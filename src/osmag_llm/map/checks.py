"""Geometry and connectivity warnings of a loaded map (the C++ model: src/lib/map/warnings.cpp, same rules, same
order, same messages).

- ``zero_area``: an area whose polygon encloses less than :data:`MIN_AREA_M2`;
- ``self_intersecting``: two non-adjacent edges of an area's ring cross (by more than :data:`CROSS_TOL` either side);
- ``room_disconnected``: a room (non-structure area) that no chain of passages joins to the largest group of areas
  of its level (levels with one area are not checked).
Warnings are emitted per area in file order: zero area and crossing first (all areas), then disconnection (rooms, each
of their levels in order).
"""
from typing import Dict, List, Optional, Tuple

from . import errors as W
from . import native
from .model import OsmagMap

MIN_AREA_M2 = 1e-3
CROSS_TOL = 1e-6   # m: a vertex this close to the other edge's line counts as touching, not crossing
SMALL_RING = 8     # rings up to this many vertices test every pair of edges (two edges that cross overlap in x)


def _side(a, b, c) -> float:
    """Signed distance of c from the line a->b (m); 0 for a degenerate edge."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    n = (dx * dx + dy * dy) ** 0.5
    if n == 0.0:
        return 0.0
    return (dx * (c[1] - a[1]) - dy * (c[0] - a[0])) / n


def _cross(p1, p2, q1, q2) -> bool:
    """The edges p1-p2 and q1-q2 cross: each one's end points strictly on both sides of the other's line.  The
    first test is :func:`_side` inlined (the same arithmetic, bit for bit: it runs for every pair of edges)."""
    dx, dy = p2[0] - p1[0], p2[1] - p1[1]
    n = (dx * dx + dy * dy) ** 0.5
    if n == 0.0:
        return False                       # both sides 0: not a crossing
    d1 = (dx * (q1[1] - p1[1]) - dy * (q1[0] - p1[0])) / n
    d2 = (dx * (q2[1] - p1[1]) - dy * (q2[0] - p1[0])) / n
    if not ((d1 > CROSS_TOL and d2 < -CROSS_TOL) or (d1 < -CROSS_TOL and d2 > CROSS_TOL)):
        return False
    d3, d4 = _side(q1, q2, p1), _side(q1, q2, p2)
    return (d3 > CROSS_TOL and d4 < -CROSS_TOL) or (d3 < -CROSS_TOL and d4 > CROSS_TOL)


def self_intersects(poly: List[Tuple[float, float]]) -> bool:
    """True when two non-adjacent edges cross.  Sweep over edges sorted by their smallest x: only edges whose x
    ranges overlap are compared (linear for room-like rings)."""
    n = len(poly)
    if n < 4:
        return False
    if n <= SMALL_RING:          # every non-adjacent pair: fewer tests than the sweep's set-up
        for i in range(n - 2):
            for j in range(i + 2, n if i else n - 1):
                if _cross(poly[i], poly[i + 1], poly[j], poly[(j + 1) % n]):
                    return True
        return False
    edges = []
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        edges.append((min(a[0], b[0]), max(a[0], b[0]), i))
    edges.sort()
    for k in range(n):
        x0, x1, i = edges[k]
        for m in range(k + 1, n):
            y0, _, j = edges[m]
            if y0 > x1:
                break
            if abs(i - j) in (1, n - 1):
                continue
            if _cross(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n]):
                return True
    return False


def _find(parent: Dict[str, str], x: str) -> str:
    root = x
    while parent[root] != root:
        root = parent[root]
    while parent[x] != root:
        parent[x], x = root, parent[x]
    return root


def _groups(m: OsmagMap, level: str, order: Dict[str, int]) -> Tuple[Dict[str, str], Optional[str], Dict[str, int]]:
    """Union-find of the areas on ``level`` over passages joining two of them: (area -> group root, the largest
    group's root (ties: the group with the area first in file order), group sizes)."""
    parent = {a.id: a.id for a in m.areas.values() if level in a.levels}
    for p in m.passages.values():
        if p.from_area in parent and p.to_area in parent and p.from_area != p.to_area:
            ra, rb = _find(parent, p.from_area), _find(parent, p.to_area)
            if ra != rb:
                if order[rb] < order[ra]:
                    ra, rb = rb, ra
                parent[rb] = ra            # the root first in file order stays the root
    size = {}  # type: Dict[str, int]
    for aid in parent:
        r = _find(parent, aid)
        size[r] = size.get(r, 0) + 1
    main = min(size, key=lambda r: (-size[r], order[r])) if size else None
    return parent, main, size


def check_map(m: OsmagMap) -> None:
    """Appends the warnings above to ``m.warnings``."""
    areas = list(m.areas.values())
    crossed = None
    if len(areas) > native.MIN_BATCH:
        crossed = native.self_intersecting([a.polygon for a in areas], CROSS_TOL, SMALL_RING)
    if crossed is None:
        crossed = [self_intersects(a.polygon) for a in areas]
    for a, crosses in zip(areas, crossed):
        if a.area_m2 < MIN_AREA_M2:
            m.warnings.append(W.MapWarning(W.ZERO_AREA, "polygon encloses (nearly) no area (under %g m2)"
                                           % MIN_AREA_M2, a.label(), a.line))
        if crosses:
            m.warnings.append(W.MapWarning(W.SELF_INTERSECTING, "polygon edges cross (self-intersecting ring)",
                                           a.label(), a.line))
    order = {aid: i for i, aid in enumerate(m.areas)}
    cache = {}  # type: Dict[str, tuple]
    for a in m.areas.values():
        if a.is_structure:
            continue
        for lv in a.levels:
            if lv not in cache:
                cache[lv] = _groups(m, lv, order)
            parent, main, size = cache[lv]
            if len(parent) < 2:
                continue
            r = _find(parent, a.id)
            if r != main:
                m.warnings.append(W.MapWarning(W.ROOM_DISCONNECTED, "no passage connects it to the rest of level %s "
                                               "(its group: %d of the level's %d areas)"
                                               % (lv, size[r], len(parent)), a.label(), a.line))
