"""Walls of one level of an osmAG map as 2D segments, with gaps where passages (doors) are.

Every edge of every area on the level (rooms, corridors, structures, outside areas) is a wall, except the part
covered by an open passage lying on it (both passage ends within ``on_wall_tol`` of the edge's line).  Edges shared
by two areas appear once.  Closed passages (``closed``) are not cut out, and full-height obstacle boxes of a world
file add their four sides.  The result is an ``(N, 4)`` float array ``x1 y1 x2 y2`` in the osmag frame (metres).

Ray casting and segment tests are vectorised with numpy: the camera renders a 320 x 240 depth image from a few
hundred ray casts, the laser casts one ray per beam, line of sight is one segment test.

Used by the simulator (rendering, laser, visibility, collisions), the executive (approach poses: clearance and
line of sight) and the evaluation of the simulated search. The C++ counterpart, for the occupancy grid, is the
rasterizer's wall pass (``src/lib/render/``, docs/rendering.md). numpy is imported here only: ``osmag_llm.map``
itself does not need it.
"""
import math
from typing import Iterable, List, Optional, Sequence, Tuple

import numpy as np

Point = Tuple[float, float]

#: walls shorter than this (m) are dropped (slivers between a passage end and a corner)
MIN_SEGMENT = 1e-3


def _cut(p: Point, q: Point, gaps: List[Tuple[float, float]]) -> List[Tuple[Point, Point]]:
    """The parts of segment p-q outside the parameter intervals ``gaps`` (in [0, 1])."""
    length = math.hypot(q[0] - p[0], q[1] - p[1])
    if length < MIN_SEGMENT:
        return []
    gaps = sorted((max(0.0, a), min(1.0, b)) for a, b in gaps if b > a)
    out = []
    t = 0.0
    for a, b in gaps:
        if a > t and (a - t) * length >= MIN_SEGMENT:
            out.append((t, a))
        t = max(t, b)
    if (1.0 - t) * length >= MIN_SEGMENT:
        out.append((t, 1.0))
    dx, dy = q[0] - p[0], q[1] - p[1]
    return [((p[0] + a * dx, p[1] + a * dy), (p[0] + b * dx, p[1] + b * dy)) for a, b in out]


def _gap_on_edge(p: Point, q: Point, a: Point, b: Point, tol: float) -> Optional[Tuple[float, float]]:
    """The parameter interval of passage a-b on edge p-q, or None when the passage does not lie on that edge."""
    dx, dy = q[0] - p[0], q[1] - p[1]
    l2 = dx * dx + dy * dy
    if l2 < MIN_SEGMENT ** 2:
        return None
    length = math.sqrt(l2)
    ts = []
    for c in (a, b):
        cross = (c[0] - p[0]) * dy - (c[1] - p[1]) * dx
        if abs(cross) / length > tol:
            return None
        ts.append(((c[0] - p[0]) * dx + (c[1] - p[1]) * dy) / l2)
    lo, hi = min(ts), max(ts)
    slack = tol / length
    if hi < -slack or lo > 1.0 + slack or (hi - lo) * length < MIN_SEGMENT:
        return None
    return (lo, hi)


def box_edges(x: float, y: float, sx: float, sy: float, yaw: float = 0.0) -> List[Tuple[Point, Point]]:
    """The four sides of an ``sx`` x ``sy`` rectangle centred at (x, y), turned by ``yaw``."""
    c, s = math.cos(yaw), math.sin(yaw)
    corners = []
    for ox, oy in ((-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)):
        lx, ly = ox * sx, oy * sy
        corners.append((x + c * lx - s * ly, y + s * lx + c * ly))
    return [(corners[i], corners[(i + 1) % 4]) for i in range(4)]


def level_walls(osm_map, level: str, closed: Iterable[str] = (), extra: Sequence[Tuple[Point, Point]] = (),
                on_wall_tol: float = 0.05) -> np.ndarray:
    """Wall segments of ``level`` (see the module doc).  ``closed``: passage ids (or names) drawn shut;
    ``extra``: more segments (obstacles)."""
    closed = set(closed)
    passages = [p for p in osm_map.passages_on_level(level) if p.id not in closed and p.name not in closed]
    seen = set()
    segs = []
    for area in osm_map.areas_on_level(level):
        poly = area.polygon
        n = len(poly)
        for i in range(n):
            p, q = tuple(poly[i]), tuple(poly[(i + 1) % n])
            key = tuple(sorted(((round(p[0], 3), round(p[1], 3)), (round(q[0], 3), round(q[1], 3)))))
            if key in seen:
                continue
            seen.add(key)
            gaps = []
            for ps in passages:
                g = _gap_on_edge(p, q, tuple(ps.a), tuple(ps.b), on_wall_tol)
                if g is not None:
                    gaps.append(g)
            segs.extend(_cut(p, q, gaps))
    segs.extend((tuple(a), tuple(b)) for a, b in extra)
    if not segs:
        return np.zeros((0, 4))
    return np.array([[a[0], a[1], b[0], b[1]] for a, b in segs], dtype=float)


def raycast(walls: np.ndarray, origin: Point, angles, max_range: float) -> np.ndarray:
    """Distance from ``origin`` along each angle (rad, CCW from +x) to the nearest wall; ``max_range`` where none
    is nearer."""
    angles = np.asarray(angles, dtype=float)
    out = np.full(angles.shape, float(max_range))
    if walls.shape[0] == 0 or angles.size == 0:
        return out
    ox, oy = float(origin[0]), float(origin[1])
    dx = np.cos(angles).reshape(-1, 1)
    dy = np.sin(angles).reshape(-1, 1)
    px, py = walls[:, 0] - ox, walls[:, 1] - oy          # (N,)
    ex, ey = walls[:, 2] - walls[:, 0], walls[:, 3] - walls[:, 1]
    # origin + t d = p + s e  ->  t (d x e) = p x e,  s (d x e) = p x d
    den = dx * ey - dy * ex                              # (K, N)
    with np.errstate(divide='ignore', invalid='ignore'):
        t = (px * ey - py * ex) / den
        s = (px * dy - py * dx) / den
    hit = (np.abs(den) > 1e-12) & (t > 1e-9) & (s >= 0.0) & (s <= 1.0)
    t = np.where(hit, t, np.inf)
    return np.minimum(out, t.min(axis=1)).reshape(angles.shape)


def segment_blocked(walls: np.ndarray, a: Point, b: Point, end_margin: float = 0.0) -> bool:
    """True when segment a-b crosses a wall, ignoring its last ``end_margin`` metres (an object standing against a
    wall is not hidden by that wall)."""
    if walls.shape[0] == 0:
        return False
    ax, ay = float(a[0]), float(a[1])
    dx, dy = float(b[0]) - ax, float(b[1]) - ay
    length = math.hypot(dx, dy)
    if length < 1e-9:
        return False
    t_max = max(0.0, 1.0 - end_margin / length)
    px, py = walls[:, 0] - ax, walls[:, 1] - ay
    ex, ey = walls[:, 2] - walls[:, 0], walls[:, 3] - walls[:, 1]
    den = dx * ey - dy * ex
    ok = np.abs(den) > 1e-12
    with np.errstate(divide='ignore', invalid='ignore'):
        t = (px * ey - py * ex) / den
        s = (px * dy - py * dx) / den
    return bool(np.any(ok & (t > 1e-9) & (t < t_max) & (s >= 0.0) & (s <= 1.0)))


def distance_to_walls(walls: np.ndarray, p: Point) -> float:
    """Distance from point ``p`` to the nearest wall segment (inf when there is none)."""
    if walls.shape[0] == 0:
        return float('inf')
    x, y = float(p[0]), float(p[1])
    ax, ay = walls[:, 0], walls[:, 1]
    ex, ey = walls[:, 2] - ax, walls[:, 3] - ay
    l2 = ex * ex + ey * ey
    with np.errstate(divide='ignore', invalid='ignore'):
        t = np.where(l2 > 0, ((x - ax) * ex + (y - ay) * ey) / l2, 0.0)
    t = np.clip(t, 0.0, 1.0)
    return float(np.sqrt((ax + t * ex - x) ** 2 + (ay + t * ey - y) ** 2).min())
