"""Deterministic randomness and point sampling of the benchmark generator.

Everything random goes through :class:`Rng`, which draws only ``random.Random(seed).random()`` (the Mersenne
Twister's doubles, the same on every Python version and platform) and builds choices, shuffles and ranges on it by
hand: ``random.choice`` / ``randrange`` / ``sample`` changed between Python versions and are not used.
"""
import math
import random
from typing import List, Optional, Sequence, Tuple, TypeVar

from ..map.geometry import boundary_distance, point_in_polygon

T = TypeVar("T")
Point = Tuple[float, float]


class Rng(object):
    def __init__(self, seed: int):
        self._r = random.Random(int(seed))

    def random(self) -> float:
        return self._r.random()

    def uniform(self, lo: float, hi: float) -> float:
        return lo + (hi - lo) * self._r.random()

    def below(self, n: int) -> int:
        """An integer in [0, n)."""
        if n <= 0:
            raise ValueError("below(%d)" % n)
        return min(n - 1, int(self._r.random() * n))

    def between(self, lo: int, hi: int) -> int:
        """An integer in [lo, hi]."""
        return lo + self.below(hi - lo + 1)

    def chance(self, p: float) -> bool:
        return self._r.random() < p

    def pick(self, seq: Sequence[T]) -> T:
        return seq[self.below(len(seq))]

    def weighted(self, items: Sequence[T], weights: Sequence[float]) -> T:
        total = float(sum(weights))
        x = self._r.random() * total
        acc = 0.0
        for it, w in zip(items, weights):
            acc += w
            if x < acc:
                return it
        return items[-1]

    def shuffled(self, seq: Sequence[T]) -> List[T]:
        out = list(seq)
        for i in range(len(out) - 1, 0, -1):
            j = self.below(i + 1)
            out[i], out[j] = out[j], out[i]
        return out

    def sample(self, seq: Sequence[T], k: int) -> List[T]:
        return self.shuffled(seq)[:max(0, k)]


def bbox(poly: Sequence[Point]) -> Tuple[float, float, float, float]:
    xs = [p[0] for p in poly]
    ys = [p[1] for p in poly]
    return min(xs), min(ys), max(xs), max(ys)


def rect_dims(area_m2: float, poly: Sequence[Point]) -> Tuple[float, float]:
    """(width, length) of the rectangle with the polygon's area and perimeter (w L = A, 2 (w + L) = P); a shape
    with no such rectangle counts as a square."""
    n = len(poly)
    per = sum(math.hypot(poly[i][0] - poly[(i + 1) % n][0], poly[i][1] - poly[(i + 1) % n][1]) for i in range(n))
    disc = per * per / 4.0 - 4.0 * area_m2
    if disc <= 0.0:
        side = math.sqrt(max(area_m2, 0.0))
        return side, side
    w = (per / 2.0 - math.sqrt(disc)) / 2.0
    return w, (area_m2 / w if w > 0 else 0.0)


def sample_point(rng: Rng, poly: Sequence[Point], clearance: float, accept=None, tries: int = 60,
                 away: Sequence[Point] = (), min_sep: float = 0.0) -> Optional[Point]:
    """A point inside ``poly`` at least ``clearance`` from its boundary (and ``min_sep`` from every ``away``
    point, when possible), for which ``accept(p)`` holds; None after ``tries`` draws."""
    x0, y0, x1, y1 = bbox(poly)
    fallback = None
    for _ in range(tries):
        p = (round(rng.uniform(x0, x1), 3), round(rng.uniform(y0, y1), 3))
        if not point_in_polygon(p, poly) or boundary_distance(p, poly) < clearance:
            continue
        if accept is not None and not accept(p):
            continue
        if all(math.hypot(p[0] - q[0], p[1] - q[1]) >= min_sep for q in away):
            return p
        if fallback is None:
            fallback = p
    return fallback


def interior_point(poly: Sequence[Point], accept=None, step: float = 0.25) -> Optional[Point]:
    """The grid point (``step`` m) inside ``poly`` farthest from its boundary (for which ``accept`` holds):
    a deterministic 'centre' that lies inside concave rooms too."""
    x0, y0, x1, y1 = bbox(poly)
    nx = max(1, int((x1 - x0) / step))
    ny = max(1, int((y1 - y0) / step))
    if nx * ny > 40000:         # huge areas: coarser grid
        f = math.sqrt(nx * ny / 40000.0)
        nx, ny = max(1, int(nx / f)), max(1, int(ny / f))
    best, best_d = None, -1.0
    for i in range(nx + 1):
        for j in range(ny + 1):
            p = (round(x0 + (x1 - x0) * i / nx, 3), round(y0 + (y1 - y0) * j / ny, 3))
            if not point_in_polygon(p, poly):
                continue
            d = boundary_distance(p, poly)
            if d > best_d and (accept is None or accept(p)):
                best, best_d = p, d
    return best
