"""Estimate the ``map -> osmag`` transform from point correspondences (least squares).

The robot's ``map`` frame (AMCL/SLAM) and the osmAG metric frame differ by a 2D rigid transform (x, y, yaw), and
optionally a scale.  Given pairs (p_map, p_osmag) of the same physical points, find T with p_osmag = T(p_map).
Closed form (Umeyama / Procrustes in 2D).  Needs >= 2 distinct points.
"""
import math
from dataclasses import dataclass
from typing import List, Sequence, Tuple

Point = Tuple[float, float]


@dataclass
class Transform2D:
    """p_osmag = scale * R(yaw) * p_map + (x, y)."""

    x: float
    y: float
    yaw: float
    scale: float = 1.0

    def apply(self, p: Point) -> Point:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return (self.scale * (c * p[0] - s * p[1]) + self.x, self.scale * (s * p[0] + c * p[1]) + self.y)

    def inverse(self) -> "Transform2D":
        c, s = math.cos(-self.yaw), math.sin(-self.yaw)
        k = 1.0 / self.scale
        return Transform2D(-k * (c * self.x - s * self.y), -k * (s * self.x + c * self.y), -self.yaw, k)


def estimate(map_pts: Sequence[Point], osmag_pts: Sequence[Point],
             with_scale: bool = False) -> Tuple[Transform2D, List[float]]:
    """Least-squares T with osmag ~ T(map).  Returns (T, residuals in metres per pair)."""
    if len(map_pts) != len(osmag_pts):
        raise ValueError("need the same number of map and osmag points (%d vs %d)" % (len(map_pts), len(osmag_pts)))
    n = len(map_pts)
    if n < 2:
        raise ValueError("need at least 2 point correspondences, got %d" % n)
    mx = sum(p[0] for p in map_pts) / n
    my = sum(p[1] for p in map_pts) / n
    ox = sum(p[0] for p in osmag_pts) / n
    oy = sum(p[1] for p in osmag_pts) / n
    sxx = sxy = var = 0.0
    for (ax, ay), (bx, by) in zip(map_pts, osmag_pts):
        ax, ay, bx, by = ax - mx, ay - my, bx - ox, by - oy
        sxx += ax * bx + ay * by
        sxy += ax * by - ay * bx
        var += ax * ax + ay * ay
    if var < 1e-12:
        raise ValueError("the map points are all the same point: the rotation is undetermined")
    yaw = math.atan2(sxy, sxx)
    scale = math.hypot(sxx, sxy) / var if with_scale else 1.0
    c, s = math.cos(yaw), math.sin(yaw)
    t = Transform2D(ox - scale * (c * mx - s * my), oy - scale * (s * mx + c * my), yaw, scale)
    res = [math.hypot(q[0] - t.apply(p)[0], q[1] - t.apply(p)[1]) for p, q in zip(map_pts, osmag_pts)]
    return t, res


def read_pairs(path: str, source: str = "map") -> List[Tuple[Point, Point]]:
    """Point correspondences from a text file: one ``<source>_x <source>_y osmag_x osmag_y`` per line (spaces or
    commas; ``#`` comments).  Errors name the file and line."""
    pairs = []
    try:
        f = open(path, encoding="utf-8")
    except OSError as e:
        raise ValueError("%s: cannot read the transform pairs file: %s" % (path, e.strerror or e))
    with f:
        for n, line in enumerate(f, 1):
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            parts = line.replace(",", " ").split()
            if len(parts) != 4:
                raise ValueError("%s:%d: expected 4 numbers '%s_x %s_y osmag_x osmag_y', got %d fields"
                                 % (path, n, source, source, len(parts)))
            try:
                v = [float(p) for p in parts]
            except ValueError:
                raise ValueError("%s:%d: not a number in '%s'" % (path, n, line))
            pairs.append(((v[0], v[1]), (v[2], v[3])))
    return pairs
