"""The world truth that differs from the map: moved objects (their stale nodes stay in the map), removed objects
and never-mapped objects.

Distributions (docs/evaluation.md, "Benchmarks"):
* **moved**: up to ``n_moved`` mapped objects whose label is unique in the map (the distinctive things of
  :data:`tables.MOVABLE` and any other single instance), in random order; each goes to another room — with
  probability 0.5 one of a type that holds such things, else any other non-structural room — on the same level with
  probability 0.75 (when the level has another room), 0.35 m from the walls;
* **removed**: every other mapped object with probability ``p_removed`` (0.05), except the last instance of a label;
* **never mapped**: up to ``n_added`` labels of the tables' ``unmapped`` lists (each once), each in a room of a type
  that lists it, at a point 0.35 m from the walls.
"""
from typing import Dict, List

from . import tables
from .content import CLEARANCE_M, Obj
from .rooms import Locator, Room
from .sampling import Rng, sample_point


def _types_of(label: str) -> List[str]:
    out = [t for t in sorted(tables.ROOM_TYPES) if any(e[0] == label for e in tables.ROOM_TYPES[t]["objects"])]
    for lab, types in tables.MOVABLE:
        if lab == label:
            out += [t for t in types if t not in out]
    return out


def move_objects(rng: Rng, rooms: List[Room], locator: Locator, objs: List[Obj], n_moved: int) -> List[Obj]:
    counts = {}  # type: Dict[str, int]
    for o in objs:
        counts[o.label] = counts.get(o.label, 0) + 1
    cands = [o for o in objs if counts[o.label] == 1]
    targets = [r for r in rooms if not r.is_structural()]
    moved = []
    for o in rng.shuffled(cands):
        if len(moved) >= n_moved:
            break
        others = [r for r in targets if r is not o.room]
        same = [r for r in others if r.level == o.level]
        pool = same if same and rng.chance(0.75) else others
        typed = [r for r in pool if r.rtype in _types_of(o.label)]
        if typed and rng.chance(0.5):
            pool = typed
        if not pool:
            continue
        room = rng.pick(pool)
        p = sample_point(rng, room.area.polygon, CLEARANCE_M, locator.inside(room.area, room.level))
        if p is None:
            continue
        o.moved_to = (room, p, o.z)
        moved.append(o)
    return moved


def relocation_probabilities(o: Obj, rooms: List[Room]) -> Dict[str, float]:
    """The distribution :func:`move_objects` draws a moved object's room from, by room id (what a searcher that knew
    the generator could at best expect; ``bench/bench_truth_bounds.py``): the same level with probability 0.75
    when it has another room, and within the level's (or the building's) rooms, half of the mass on the rooms of a
    type that holds such things (when there is one), half spread over all of them."""
    others = [r for r in rooms if not r.is_structural() and r is not o.room]
    same = [r for r in others if r.level == o.level]
    types = _types_of(o.label)
    p = dict((r.id, 0.0) for r in others)
    for pool, w in (((same, 0.75), (others, 0.25)) if same else ((others, 1.0),)):
        typed = [r for r in pool if r.rtype in types]
        for r in pool:
            p[r.id] += w * (0.5 if typed else 1.0) / len(pool)
        for r in typed:
            p[r.id] += w * 0.5 / len(typed)
    return p


def remove_objects(rng: Rng, objs: List[Obj], p_removed: float) -> List[Obj]:
    left = {}  # type: Dict[str, int]
    for o in objs:
        left[o.label] = left.get(o.label, 0) + 1
    removed = []
    for o in objs:
        if o.moved_to is not None or left[o.label] <= 1:
            continue
        if rng.chance(p_removed):
            o.removed = True
            left[o.label] -= 1
            removed.append(o)
    return removed


def add_unmapped(rng: Rng, rooms: List[Room], locator: Locator, n_added: int) -> List[Obj]:
    pairs = []
    for rtype in sorted(tables.ROOM_TYPES):
        for label in tables.ROOM_TYPES[rtype]["unmapped"]:
            pairs.append((label, rtype))
    added, used = [], set()
    for label, rtype in rng.shuffled(pairs):
        if len(added) >= n_added:
            break
        if label in used:
            continue
        cands = [r for r in rooms if r.rtype == rtype]
        if not cands:
            continue
        room = rng.pick(cands)
        p = sample_point(rng, room.area.polygon, CLEARANCE_M, locator.inside(room.area, room.level))
        if p is None:
            continue
        used.add(label)
        added.append(Obj(label, p, None, room, "added"))
    return added
