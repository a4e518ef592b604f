"""The views of a search: pan angles (head pan, or body yaw offsets) in the order they are
visited.  Look hint first, then the schedule nearest first: each next view is the unvisited one
closest to the previous view (greedy nearest neighbour from the current pan), which for the
default 0, +-45 deg, +-90 deg from pan 0 gives 0, +45, +90, -45, -90."""
import math
from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

ORDERS = ('nearest', 'given')


@dataclass
class View:
    """One view of the search.  ``pan`` in rad (head pan joint angle, or body yaw offset from the
    heading at the start); ``tilt`` in rad or None (the head interface decides: from the target
    height); ``target`` = ``(frame_id, (x, y, z))`` to look at (a look hint) or None."""

    pan: float
    tilt: Optional[float] = None
    target: Optional[Tuple[str, Tuple[float, float, float]]] = None
    source: str = 'schedule'   # 'schedule' or 'look_hint'


def clamp(value, limits):
    lo, hi = limits
    return min(max(value, lo), hi)


def order_nearest(pans, start):
    """Greedy nearest-neighbour order of ``pans`` starting from pan ``start``; ties go to the
    larger angle (left on a ROS robot) so the order is deterministic."""
    left = list(pans)
    out = []
    cur = start
    while left:
        best = min(range(len(left)), key=lambda i: (round(abs(left[i] - cur), 9), -left[i]))
        cur = left.pop(best)
        out.append(cur)
    return out


def build_schedule(pan_angles, current_pan=0.0, limits=(-math.pi, math.pi), order='nearest',
                   tilt=None, look_hint=None, merge_tolerance=0.1, duplicate_tolerance=1e-3):
    # type: (Sequence[float], float, Tuple[float, float], str, Optional[float], Optional[View], float, float) -> List[View]
    """The views to visit.

    ``pan_angles`` (rad) are clamped to ``limits``; duplicates (closer than
    ``duplicate_tolerance``) are dropped; ``order`` is ``'nearest'`` (greedy nearest neighbour
    from ``current_pan``) or ``'given'``.  A ``look_hint`` view comes first (its pan clamped too),
    and schedule views within ``merge_tolerance`` rad of it are dropped; the rest are ordered
    nearest first starting from the hint's pan.  Raises ValueError for an unknown order, NaN /
    inf angles or inverted limits.
    """
    if order not in ORDERS:
        raise ValueError('unknown schedule order %r (one of %s)' % (order, ', '.join(ORDERS)))
    lo, hi = float(limits[0]), float(limits[1])
    if not (lo <= hi):
        raise ValueError('pan limits [%g, %g] are inverted' % (lo, hi))
    pans = []
    for a in pan_angles:
        a = float(a)
        if not math.isfinite(a):
            raise ValueError('pan angle %r is not finite' % (a,))
        a = clamp(a, (lo, hi))
        if all(abs(a - p) > duplicate_tolerance for p in pans):
            pans.append(a)
    views = []
    start = float(current_pan)
    if look_hint is not None:
        hint = View(clamp(float(look_hint.pan), (lo, hi)), look_hint.tilt, look_hint.target, 'look_hint')
        views.append(hint)
        pans = [p for p in pans if abs(p - hint.pan) > merge_tolerance]
        start = hint.pan
    if order == 'nearest':
        pans = order_nearest(pans, start)
    views.extend(View(p, tilt) for p in pans)
    return views
