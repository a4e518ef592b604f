"""Reference resolution: osmAG:parent / osmAG:from / osmAG:to hold an area name or a way id, often stale.

Order: by way id, then by name (same level first), then geometric inference:
- a passage joins the areas either side of its midpoint (the smallest area containing a probe point just off
  the segment on each side), else the areas whose walls both its end points lie on;
- an area's parent is the smallest larger area containing it (structure areas preferred for rooms).
Every inference and every failure is a warning naming the element.
"""
from typing import Callable, Dict, List, Optional, Tuple

from . import errors as W
from .geometry import boundary_distance, interior_point, point_in_or_on, point_in_polygon
from .levels import levels_overlap, split_levels
from .model import BY_ID, BY_NAME, INFERRED, NONE, UNRESOLVED, Area, OsmagMap, Passage

ON_BOUNDARY_TOL = 0.15      # m: passage end point counts as on an area's wall
CONTAIN_TOL = 0.05          # m: child vertex counts as inside its parent


def _by_name(m: OsmagMap) -> Dict[str, List[str]]:
    """Area name -> area ids in file order, built once per map (rebuilt when areas were added): a reference by name
    is a dict lookup, not a scan of every area (20,000 rooms by name took 93 s)."""
    cached = getattr(m, "_by_name_index", None)
    if cached is None or cached[0] != len(m.areas):
        index = {}  # type: Dict[str, List[str]]
        for a in m.areas.values():
            index.setdefault(a.name, []).append(a.id)
        cached = (len(m.areas), index)
        m._by_name_index = cached  # type: ignore[attr-defined]
    return cached[1]


def resolve_ref(m: OsmagMap, value: str, levels: List[str], exclude: Optional[str] = None) -> Tuple[Optional[str], str]:
    """(area id, how) for a reference value, without inference."""
    if not value:
        return None, NONE
    if value in m.areas and value != exclude:
        return value, BY_ID
    named = [m.areas[i] for i in _by_name(m).get(value, ()) if i != exclude]
    if len(named) == 1:
        return named[0].id, BY_NAME
    if len(named) > 1 and levels:
        same = [a for a in named if levels_overlap(split_levels(a.level_raw) or a.levels, levels)]
        if len(same) == 1:
            return same[0].id, BY_NAME
    return None, UNRESOLVED


def describe_failure(m: OsmagMap, value: str) -> str:
    """Why ``value`` did not resolve: it names nothing, or it names several areas none of them on the level."""
    n = len(_by_name(m).get(value, ()))
    if n > 1:
        return "matches %d areas named '%s' and the level does not single one out" % (n, value)
    return "matches no area"


def _warn(m: OsmagMap, code: str, msg: str, element: str, line) -> None:
    m.warnings.append(W.MapWarning(code, msg, element, line))


def resolve_parents(m: OsmagMap) -> None:
    for a in m.areas.values():
        if not a.parent_ref:
            continue
        pid, how = resolve_ref(m, a.parent_ref, split_levels(a.level_raw), exclude=a.id)
        if pid is None:
            pid = infer_parent(m, a)
            if pid is not None:
                how = INFERRED
                _warn(m, W.REF_INFERRED, "osmAG:parent '%s' %s; inferred parent %s by containment"
                      % (a.parent_ref, describe_failure(m, a.parent_ref), m.areas[pid].label()), a.label(), a.line)
            else:
                _warn(m, W.REF_UNRESOLVED, "osmAG:parent '%s' %s and no containing area was found"
                      % (a.parent_ref, describe_failure(m, a.parent_ref)), a.label(), a.line)
        a.parent, a.parent_how = pid, how
        m.ref_stats.add(how)
    _break_cycles(m)


def _break_cycles(m: OsmagMap) -> None:
    """An area on a parent cycle loses its parent (the member that comes first in file order); an area whose chain
    only runs into a cycle keeps its own parent.  Linear time: every area is walked once (colouring)."""
    order = {aid: i for i, aid in enumerate(m.areas)}
    state = {}  # type: Dict[str, int]   # absent: not seen, 1: on the current chain, 2: done
    dropped = []
    for aid in m.areas:
        if aid in state:
            continue
        chain = []
        cur = aid  # type: Optional[str]
        while cur is not None and cur not in state:
            state[cur] = 1
            chain.append(cur)
            cur = m.areas[cur].parent
        if cur is not None and state[cur] == 1:   # the chain closed on itself: a new cycle
            cycle = chain[chain.index(cur):]
            dropped.append(min(cycle, key=lambda x: order[x]))
        for x in chain:
            state[x] = 2
    for aid in sorted(dropped, key=lambda x: order[x]):
        a = m.areas[aid]
        _warn(m, W.REF_UNRESOLVED, "parent chain forms a cycle; parent dropped", a.label(), a.line)
        a.parent, a.parent_how = None, UNRESOLVED


def infer_parent(m: OsmagMap, child: Area) -> Optional[str]:
    lv = split_levels(child.level_raw)
    probe = interior_point(child.polygon)
    cands = []
    for a in m.areas.values():
        if a.id == child.id or a.area_m2 <= child.area_m2 * 1.0001:
            continue
        if lv and a.level_raw and not levels_overlap(split_levels(a.level_raw), lv):
            continue
        if not point_in_polygon(probe, a.polygon):
            continue
        inside = sum(1 for p in child.polygon if point_in_or_on(p, a.polygon, CONTAIN_TOL))
        if inside < 0.9 * len(child.polygon):
            continue
        # rooms prefer a structure parent (floor); structures only take structures
        if child.is_structure and not a.is_structure:
            continue
        cands.append(((0 if a.is_structure else 1) if not child.is_structure else 0, a.area_m2, a.id))
    if not cands:
        return None
    cands.sort()
    return cands[0][2]


def _wall_candidates(m: OsmagMap, p: Passage) -> List[Tuple[tuple, str]]:
    out = []
    nodes = set(p.node_ids)
    for a in m.areas.values():
        if p.level_raw and a.levels and not levels_overlap(a.levels if not a.level_raw else split_levels(a.level_raw),
                                                           split_levels(p.level_raw)):
            continue
        da = boundary_distance(p.a, a.polygon)
        db = boundary_distance(p.b, a.polygon)
        if max(da, db) > ON_BOUNDARY_TOL:
            continue
        shares = len(nodes.intersection(a.node_ids))
        out.append(((-shares, 1 if a.is_structure else 0, a.area_m2, a.id), a.id))
    out.sort()
    return out


SIDE_PROBES = (0.05, 0.2, 0.5)   # m: probe distances either side of a passage's midpoint


def _side_areas(m: OsmagMap, p: Passage, spell: Callable[[Optional[str]], Optional[str]]) -> List[str]:
    """The smallest area on each side of the passage (probes at the midpoint +- the normal).  In real maps a
    passage lies on a room's wall and the other side is either the neighbour room (shared wall) or the floor
    structure around the rooms (corridor space that is not an area of its own)."""
    dx, dy = p.b[0] - p.a[0], p.b[1] - p.a[1]
    L = (dx * dx + dy * dy) ** 0.5
    if L <= 0.0:
        return []
    nx, ny = -dy / L, dx / L
    mx, my = p.midpoint
    lv = split_levels(p.level_raw)
    out = []  # type: List[str]
    for sgn in (1.0, -1.0):
        for d in SIDE_PROBES:
            q = (mx + sgn * d * nx, my + sgn * d * ny)
            hit = None
            for level in (lv or [None]):
                hit = m.area_at(q, spell(level))
                if hit is not None:
                    break
            if hit is not None:
                if hit.id not in out:
                    out.append(hit.id)
                break
    return out


def resolve_passages(m: OsmagMap) -> None:
    spell = m.level_speller()
    for p in m.passages.values():
        lv = split_levels(p.level_raw)
        fid, fhow = resolve_ref(m, p.from_ref, lv)
        tid, thow = resolve_ref(m, p.to_ref, lv, exclude=fid)
        if fid is None or tid is None:
            cands = _side_areas(m, p, spell)
            cands += [aid for _, aid in _wall_candidates(m, p) if aid not in cands]
            if fid is None:
                pick = [c for c in cands if c != tid]
                if pick:
                    fid, fhow = pick[0], INFERRED
            if tid is None:
                pick = [c for c in cands if c != fid]
                if pick:
                    tid, thow = pick[0], INFERRED
            for side, ref, aid, how in (("from", p.from_ref, fid, fhow), ("to", p.to_ref, tid, thow)):
                what = ("osmAG:%s '%s' %s" % (side, ref, describe_failure(m, ref))) if ref else "no osmAG:%s" % side
                if how == INFERRED:
                    _warn(m, W.REF_INFERRED, "%s; inferred %s from the areas either side of the passage"
                          % (what, m.areas[aid].label()), p.label(), p.line)
                elif aid is None:
                    if side == "from":
                        fhow = UNRESOLVED
                    else:
                        thow = UNRESOLVED
                    _warn(m, W.REF_UNRESOLVED, "%s and no area beside the passage is left to infer it"
                          % what, p.label(), p.line)
        p.from_area, p.from_how = fid, fhow
        p.to_area, p.to_how = tid, thow
        m.ref_stats.add(fhow)
        m.ref_stats.add(thow)
