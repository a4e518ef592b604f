"""The scan frame -> osmag frame transform of the enrichment pipeline, and per-level floor heights.

A scan (the RGB-D reconstruction LabelMaker / Mask3D ran on) has its own frame.  It relates to the osmag frame by a
2D rigid transform plus a z offset::

    (x, y)_osmag = R(yaw) (x, y)_scan + (tx, ty)          # osmag_llm.align.Transform2D (scale 1 unless given)
    z_world      = z_scan + z_offset
    yaw_osmag    = yaw_scan + yaw                           # headings (radians, CCW from +x)

Floor heights (``{"1": 0.0, "2": 3.5}``, z_world of each level's floor) pick the level of a point (the highest floor
at or below z + ``level_tolerance_m``) and give ``semantic_osmAG:z`` = z_world - floor height.  Without them every
point is on the level of the room it falls into and ``z`` = z_world.

The transform comes from ``--transform x,y,yaw[,scale]`` or from point correspondences (``--transform-pairs FILE``,
``scan_x scan_y osmag_x osmag_y`` per line, least squares via :func:`osmag_llm.align.estimate`).
"""
import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

from ..align import Transform2D, estimate, read_pairs as _read_pairs


def wrap_angle(a: float) -> float:
    """Into (-pi, pi]."""
    a = math.fmod(a, 2.0 * math.pi)
    if a <= -math.pi:
        a += 2.0 * math.pi
    elif a > math.pi:
        a -= 2.0 * math.pi
    return a


@dataclass
class ScanAlignment:
    transform: Transform2D = field(default_factory=lambda: Transform2D(0.0, 0.0, 0.0))
    z_offset: float = 0.0
    floor_heights: Dict[str, float] = field(default_factory=dict)   # level -> z_world of its floor
    level_tolerance_m: float = 0.3

    def xy(self, x: float, y: float) -> Tuple[float, float]:
        return self.transform.apply((x, y))

    def yaw(self, yaw_scan: float) -> float:
        return wrap_angle(yaw_scan + self.transform.yaw)

    def z_world(self, z_scan: float) -> float:
        return z_scan + self.z_offset

    def level_of(self, z_scan: float) -> Optional[str]:
        """The level whose floor is the highest at or below the point (None without floor heights or below all)."""
        if not self.floor_heights:
            return None
        z = self.z_world(z_scan) + self.level_tolerance_m
        best = None  # type: Optional[Tuple[float, str]]
        for lv, h in self.floor_heights.items():
            if h <= z and (best is None or h > best[0]):
                best = (h, lv)
        return best[1] if best else None

    def height_above_floor(self, z_scan: float, level: Optional[str]) -> float:
        z = self.z_world(z_scan)
        if level is not None and level in self.floor_heights:
            return z - self.floor_heights[level]
        return z


def parse_transform(text: str) -> Transform2D:
    """``"x,y,yaw"`` or ``"x,y,yaw,scale"`` (metres, radians) -> :class:`Transform2D` (p_osmag = T(p_scan))."""
    parts = [p for p in text.replace(" ", ",").split(",") if p]
    if len(parts) not in (3, 4):
        raise ValueError("--transform: expected 'x,y,yaw' or 'x,y,yaw,scale' (m, m, rad), got '%s'" % text)
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        raise ValueError("--transform: not a number in '%s'" % text)
    if not all(math.isfinite(v) for v in vals):
        raise ValueError("--transform: non-finite value in '%s'" % text)
    if len(vals) == 4 and vals[3] <= 0:
        raise ValueError("--transform: scale must be > 0, got %g" % vals[3])
    return Transform2D(vals[0], vals[1], vals[2], vals[3] if len(vals) == 4 else 1.0)


def parse_floor_heights(text: str) -> Dict[str, float]:
    """``"1=0,2=3.5"`` -> ``{"1": 0.0, "2": 3.5}``."""
    out = {}  # type: Dict[str, float]
    for item in [p.strip() for p in text.split(",") if p.strip()]:
        if "=" not in item:
            raise ValueError("--floor-heights: expected LEVEL=HEIGHT items such as '1=0,2=3.5', got '%s'" % item)
        lv, h = item.split("=", 1)
        try:
            out[lv.strip()] = float(h)
        except ValueError:
            raise ValueError("--floor-heights: height of level '%s' is not a number: '%s'" % (lv.strip(), h))
    return out


def read_pairs(path: str) -> List[Tuple[Tuple[float, float], Tuple[float, float]]]:
    """``scan_x scan_y osmag_x osmag_y`` per line (see :func:`osmag_llm.align.read_pairs`)."""
    return _read_pairs(path, "scan")


def transform_from_pairs(pairs: Sequence[Tuple[Tuple[float, float], Tuple[float, float]]],
                         with_scale: bool = False) -> Tuple[Transform2D, List[float]]:
    """Least-squares scan -> osmag transform from >= 2 correspondences (residuals in m)."""
    return estimate([a for a, _ in pairs], [b for _, b in pairs], with_scale=with_scale)
