"""Planar geometry on the osmag frame (metres): polygons as lists of (x, y), rings open (last != first)."""
import math
from typing import List, Sequence, Tuple

Point = Tuple[float, float]


def signed_area(poly: Sequence[Point]) -> float:
    """Shoelace area, positive when the ring runs counter-clockwise (exact for integer coordinates)."""
    s = 0.0
    n = len(poly)
    for i in range(n):
        x1, y1 = poly[i]
        x2, y2 = poly[(i + 1) % n]
        s += x1 * y2 - x2 * y1
    return s * 0.5


def polygon_area(poly: Sequence[Point]) -> float:
    """Unsigned shoelace area (the terms summed in ring order)."""
    s = 0.0
    for (x1, y1), (x2, y2) in zip(poly, poly[1:] + poly[:1]):
        s += x1 * y2 - x2 * y1
    return abs(s) * 0.5


def polygon_centroid(poly: Sequence[Point]) -> Point:
    """Area centroid; falls back to the vertex mean for degenerate polygons."""
    a = 0.0
    cx = cy = 0.0
    n = len(poly)
    for i in range(n):
        x1, y1 = poly[i]
        x2, y2 = poly[(i + 1) % n]
        c = x1 * y2 - x2 * y1
        a += c
        cx += (x1 + x2) * c
        cy += (y1 + y2) * c
    if abs(a) < 1e-12:
        return (sum(p[0] for p in poly) / n, sum(p[1] for p in poly) / n)
    return (cx / (3.0 * a), cy / (3.0 * a))


def point_in_polygon(p: Point, poly: Sequence[Point]) -> bool:
    """Even-odd rule (ray casting).  Points exactly on the boundary may go either way: use distance for those."""
    x, y = p
    inside = False
    n = len(poly)
    j = n - 1
    for i in range(n):
        xi, yi = poly[i]
        xj, yj = poly[j]
        if (yi > y) != (yj > y):
            xc = xi + (y - yi) * (xj - xi) / (yj - yi)
            if x < xc:
                inside = not inside
        j = i
    return inside


def point_segment_distance(p: Point, a: Point, b: Point) -> float:
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    L2 = dx * dx + dy * dy
    t = 0.0 if L2 <= 0.0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / L2))
    return math.hypot(p[0] - (ax + t * dx), p[1] - (ay + t * dy))


def boundary_distance(p: Point, poly: Sequence[Point]) -> float:
    n = len(poly)
    return min(point_segment_distance(p, poly[i], poly[(i + 1) % n]) for i in range(n))


def point_in_or_on(p: Point, poly: Sequence[Point], tol: float) -> bool:
    return point_in_polygon(p, poly) or boundary_distance(p, poly) <= tol


def interior_point(poly: Sequence[Point]) -> Point:
    """A point strictly inside the polygon: the centroid when inside, else the midpoint of the widest horizontal
    chord through the vertex-mean height."""
    c = polygon_centroid(poly)
    if point_in_polygon(c, poly):
        return c
    ys = sorted(set(p[1] for p in poly))
    best = None
    best_w = -1.0
    for k in range(len(ys) - 1):
        y = 0.5 * (ys[k] + ys[k + 1])
        xs = []  # type: List[float]
        n = len(poly)
        for i in range(n):
            (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % n]
            if (y1 > y) != (y2 > y):
                xs.append(x1 + (y - y1) * (x2 - x1) / (y2 - y1))
        xs.sort()
        for i in range(0, len(xs) - 1, 2):
            w = xs[i + 1] - xs[i]
            if w > best_w:
                best_w, best = w, (0.5 * (xs[i] + xs[i + 1]), y)
    return best if best is not None else c


def bbox(points: Sequence[Point]) -> Tuple[float, float, float, float]:
    xs = [p[0] for p in points]
    ys = [p[1] for p in points]
    return (min(xs), min(ys), max(xs), max(ys))
