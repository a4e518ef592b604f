"""The simulated robot's body as drawn in rviz (ROS-free geometry): a disc of the base radius and a heading
wedge, in the robot's own frame (base_link), so a latched, frame-locked marker follows the robot through tf."""
import math
from typing import List, Tuple

Point = Tuple[float, float]


def disc(radius: float, segments: int = 32) -> List[Point]:
    """Closed outline of the base (first point repeated at the end)."""
    if not radius > 0.0:
        raise ValueError('robot radius %r: must be > 0' % radius)
    n = max(8, int(segments))
    pts = [(radius * math.cos(2 * math.pi * i / n), radius * math.sin(2 * math.pi * i / n)) for i in range(n)]
    return pts + [pts[0]]


def heading_wedge(radius: float) -> List[Point]:
    """Triangle (3 points) pointing along +x, inside the disc: tip at 0.9 r, base at -0.4 r, half-width 0.45 r."""
    if not radius > 0.0:
        raise ValueError('robot radius %r: must be > 0' % radius)
    return [(0.9 * radius, 0.0), (-0.4 * radius, 0.45 * radius), (-0.4 * radius, -0.45 * radius)]
