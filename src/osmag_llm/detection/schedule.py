"""The views of a search: pan angles (head pan, or body yaw offsets) in the order they are
visited.  Look hint first, then the schedule in one of three orders:

``nearest`` (default)
    by angular distance from the start (the current pan, or the look hint's): the directions
    closest to where the robot looks come first; the default 0, +-45 deg, +-90 deg from pan 0
    gives 0, +45, -45, +90, -90.
``sweep``
    greedy nearest neighbour (each next view is the unvisited one closest to the previous),
    less head travel: 0, +45, +90, -45, -90.
``given``
    as listed.

Ties go to the larger angle (left on a ROS robot) so the order is deterministic."""
import math
from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

ORDERS = ('nearest', 'sweep', 'given')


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


def _key(pan, ref):
    return (round(abs(pan - ref), 9), -pan)


def order_nearest(pans, start):
    """``pans`` by angular distance from ``start`` (ties: larger angle first)."""
    return sorted(pans, key=lambda p: _key(p, start))


def order_sweep(pans, start):
    """Greedy nearest-neighbour order of ``pans`` starting from ``start`` (ties: larger first)."""
    left = list(pans)
    out = []
    cur = start
    while left:
        best = min(range(len(left)), key=lambda i: _key(left[i], cur))
        cur = left.pop(best)
        out.append(cur)
    return out


_Limits = Tuple[float, float]


def build_schedule(pan_angles, current_pan=0.0, limits=(-math.pi, math.pi), order='nearest',
                   tilt=None, look_hint=None, merge_tolerance=0.1, duplicate_tolerance=1e-3):
    # type: (Sequence[float], float, _Limits, str, Optional[float], Optional[View], float, float) -> List[View]
    """The views to visit.

    ``pan_angles`` (rad) are clamped to ``limits``; duplicates (closer than
    ``duplicate_tolerance``) are dropped; ``order``: ``'nearest'``, ``'sweep'`` or ``'given'``
    (module doc), starting from ``current_pan``.  A ``look_hint`` view comes first (its pan
    clamped too), schedule views within ``merge_tolerance`` rad of it are dropped, and the rest
    are ordered starting from the hint's pan.  Raises ValueError for an unknown order, NaN /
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
    elif order == 'sweep':
        pans = order_sweep(pans, start)
    views.extend(View(p, tilt) for p in pans)
    return views
