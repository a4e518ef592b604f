"""Query files of a benchmark, with ground truth from the world truth (not from the map).

Kinds (the format of docs/evaluation.md, "Query files"):
* ``static`` (o): a mapped label; goals = every instance still there (removed ones are not goals);
* ``constrained`` (o, r): a label + a room type (rooms of other types hold the label too, when such pairs exist);
  goals = the instances in rooms of that type;
* ``constrained`` with ``level`` (o, r, f): + a floor (the label is in that room type on another floor too, when
  such triples exist);
* ``relocated``: a moved object; ``stale`` = its node in the map, goals = it, rooms = where it is now;
* ``unmapped``: a never-mapped object; rooms = where it is;
* ``viewpoint_only``: a small thing named only in viewpoint lists; goals = its instances.
A label is left out when its words are contained in another label of the benchmark (``lamp`` / ``lamp post``):
ground truth by label would then be ambiguous.
"""
from typing import Dict, List, Sequence

from ..evaluation.metrics import label_matches
from . import phrasings
from .content import Obj, Viewpoint
from .sampling import Rng


def _rooms_of(objs: Sequence[Obj]) -> List[Dict[str, str]]:
    seen, out = set(), []
    for o in objs:
        room = o.moved_to[0] if o.moved_to is not None else o.room
        if room.id not in seen:
            seen.add(room.id)
            out.append(room.ref())
    return sorted(out, key=lambda r: (r["name"], r["level"]))


def _entry(rng: Rng, templates: Sequence[str], kind: str, label: str, goals: Sequence[Obj], used: set,
           rtype: str = "", level: str = "") -> Dict:
    text = ""
    for t in rng.shuffled(templates):
        text = t.format(o=label, r=rtype, f=level)
        if text not in used:
            break
    used.add(text)
    e = {"query": text, "kind": kind, "object": label, "rooms": _rooms_of(goals),
         "goals": sorted(o.id for o in goals)}
    if level:
        e["level"] = level
    return e


class Vocabulary(object):
    """Every label of the benchmark (nodes, viewpoint items, world objects) for the ambiguity and 'named nowhere'
    checks."""

    def __init__(self, mapped: Sequence[Obj], others: Sequence[Obj], vps: Sequence[Viewpoint]):
        self.node_labels = sorted(set(o.label for o in mapped))
        self.vp_items = sorted(set(it for v in vps for it in v.observed))
        self.all = sorted(set(self.node_labels) | set(self.vp_items) | set(o.label for o in others))

    def ambiguous(self, label: str) -> bool:
        return any(other != label and label_matches(label, other) for other in self.all)

    def in_map(self, label: str) -> bool:
        return any(label_matches(label, x) for x in self.node_labels + self.vp_items)

    def as_node(self, label: str) -> bool:
        return any(label_matches(label, x) for x in self.node_labels)


def make_queries(rng: Rng, mapped: List[Obj], small: List[Obj], added: List[Obj], vps: List[Viewpoint],
                 n: int) -> List[Dict]:
    voc = Vocabulary(mapped, small + added, vps)
    used = set()   # query texts
    out = []       # type: List[Dict]
    present = [o for o in mapped if not o.removed and o.moved_to is None]
    by_label = {}  # type: Dict[str, List[Obj]]
    for o in present:
        by_label.setdefault(o.label, []).append(o)
    moved_labels = set(o.label for o in mapped if o.moved_to is not None)
    static = [lab for lab in sorted(by_label) if lab not in moved_labels and not voc.ambiguous(lab)]
    for lab in rng.sample(static, n):
        out.append(_entry(rng, phrasings.STATIC, "static", lab, by_label[lab], used))

    # (o, r) and (o, r, f): prefer pairs / triples where the constraint excludes other instances
    pairs, triples = [], []   # (discriminative?, label, type[, level])
    for lab in static:
        types = sorted(set(o.room.rtype for o in by_label[lab]))
        for t in types:
            pairs.append((len(types) > 1, lab, t))
            lv_t = sorted(set(o.level for o in by_label[lab] if o.room.rtype == t))
            for lv in lv_t:
                triples.append((len(lv_t) > 1 or len(types) > 1, lab, t, lv))
    for pool, with_level in ((pairs, False), (triples, True)):
        if with_level and len(set(o.level for o in mapped)) < 2:
            continue
        best = [p for p in pool if p[0]]
        rest = [p for p in pool if not p[0]]
        chosen = (rng.sample(best, n) + rng.sample(rest, n))[:n]
        for item in chosen:
            lab, t = item[1], item[2]
            goals = [o for o in by_label[lab] if o.room.rtype == t and (not with_level or o.level == item[3])]
            out.append(_entry(rng, phrasings.ROOM_FLOOR if with_level else phrasings.ROOM, "constrained", lab, goals,
                              used, t, item[3] if with_level else ""))

    moved = [o for o in mapped if o.moved_to is not None and not voc.ambiguous(o.label)]
    for o in rng.sample(sorted(moved, key=lambda o: o.id), n):
        e = _entry(rng, phrasings.RELOCATED, "relocated", o.label, [o], used)
        e["stale"] = [o.id]
        out.append(e)

    unmapped = [o for o in added if not voc.ambiguous(o.label) and not voc.in_map(o.label)]
    for o in rng.sample(sorted(unmapped, key=lambda o: o.id), n):
        out.append(_entry(rng, phrasings.UNMAPPED, "unmapped", o.label, [o], used))

    vp_only = {}  # type: Dict[str, List[Obj]]
    for o in small:
        vp_only.setdefault(o.label, []).append(o)
    labels = [lab for lab in sorted(vp_only) if not voc.ambiguous(lab) and not voc.as_node(lab)]
    for lab in rng.sample(labels, n):
        out.append(_entry(rng, phrasings.VIEWPOINT, "viewpoint_only", lab, vp_only[lab], used))
    return out


def counts(queries: Sequence[Dict]) -> Dict[str, int]:
    out = {}  # type: Dict[str, int]
    for q in queries:
        key = q["kind"] + ("_floor" if q["kind"] == "constrained" and "level" in q else "")
        out[key] = out.get(key, 0) + 1
    return dict(sorted(out.items()))
