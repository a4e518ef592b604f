"""Stable short ids for semantic nodes and areas: survive JOSM re-saves and uploads (which renumber elements).

Scheme (the C++ model implements the same): ``prefix + hex``, where ``prefix`` is ``o`` (object node),
``v`` (viewpoint node) or ``r`` (area), and ``hex`` are the leading hex digits of FNV-1a-64 over the UTF-8 key
    object/viewpoint:  "<kind>|<label>|<level as written>|<lat %.7f>,<lon %.7f>"
    area:              "area|<name>|<level raw>|<mean lat %.7f>,<mean lon %.7f> of its distinct ring nodes"
Six digits are used; when two distinct keys share six digits, both get more digits until they differ
(deterministic; distinct keys with the very same 64-bit hash get "~2", "~3", ... in key order); elements with
identical keys get "-2", "-3", ... suffixes in element id order.
An explicit ``semantic_osmAG:id`` tag overrides the derived id.
"""
from collections import Counter
from typing import Dict, List

from . import native

FNV_OFFSET = 0xCBF29CE484222325
FNV_PRIME = 0x100000001B3
DEFAULT_DIGITS = 6


def fnv1a64(text: str) -> int:
    h = FNV_OFFSET
    for b in text.encode("utf-8"):
        h ^= b
        h = (h * FNV_PRIME) & 0xFFFFFFFFFFFFFFFF
    return h


def node_key(kind: str, label: str, level_raw: str, lat: float, lon: float) -> str:
    return "%s|%s|%s|%.7f,%.7f" % (kind, label, level_raw, lat, lon)


def area_key(name: str, level_raw: str, mean_lat: float, mean_lon: float) -> str:
    return "area|%s|%s|%.7f,%.7f" % (name, level_raw, mean_lat, mean_lon)


def assign_ids(keys: Dict[str, str], prefixes: Dict[str, str]) -> Dict[str, str]:
    """``keys``: element id -> key string; ``prefixes``: element id -> prefix.  Returns element id -> stable id.

    Distinct keys whose leading digits clash get more digits until they differ.  Elements with the very same
    key (a duplicate: same label, level and place) share the base id and get ``-2``, ``-3``, ... in element id order.
    """
    if len(keys) > native.MIN_BATCH:
        eids = list(keys)
        if all(map(str.isascii, eids)):       # Python's int() also reads other scripts' digits; C++ does not
            got = native.assign_ids(eids, [keys[e] for e in eids], [prefixes[e] for e in eids])
            if got is not None:
                return dict(zip(eids, got))
    pairs = {e: (prefixes[e], keys[e]) for e in keys}
    full = {u: "%016x" % fnv1a64(u[1]) for u in set(pairs.values())}
    shown = {u: u[0] + h[:DEFAULT_DIGITS] for u, h in full.items()}
    if len(set(len(u[0]) for u in full)) == 1:
        # One prefix length: a key alone at six digits keeps them (a longer id never equals a shorter one), so
        # only the crowded keys take part in the growing below.
        count = Counter(shown.values())
        crowded = [u for u, s in shown.items() if count[s] > 1]
    else:
        crowded = list(full)
    base = shown
    if crowded:
        base.update(_grow(sorted(crowded), full))
    if len(full) == len(pairs):               # no two elements with the very same key
        return {e: base[u] for e, u in pairs.items()}
    out = {}  # type: Dict[str, str]
    groups = {}  # type: Dict[tuple, List[str]]
    for e, u in pairs.items():
        groups.setdefault(u, []).append(e)
    for u, members in groups.items():
        if len(members) == 1:
            out[members[0]] = base[u]
            continue
        for n, e in enumerate(sorted(members, key=_id_order)):
            out[e] = base[u] if n == 0 else "%s-%d" % (base[u], n + 1)
    return out


def _grow(unique: List[tuple], full: Dict[tuple, str]) -> Dict[tuple, str]:
    """Shown ids of distinct keys (sorted) whose leading digits clash: every key of a clash gets one more digit,
    until none clash."""
    digits = {u: DEFAULT_DIGITS for u in unique}
    while True:
        seen = {}  # type: Dict[str, List[tuple]]
        for u in unique:
            seen.setdefault(u[0] + full[u][:digits[u]], []).append(u)
        grew = False
        for us in seen.values():
            if len(us) > 1:
                for u in us:
                    if digits[u] < 16:
                        digits[u] += 1
                        grew = True
        if not grew:
            break
    # Distinct keys with the very same 64-bit hash (constructible for FNV-1a) would grow forever: at 16 digits
    # they are told apart by "~2", "~3", ... in key order (the C++ model does the same).
    base = {}
    for shown, us in seen.items():
        for n, u in enumerate(us):
            base[u] = shown if n == 0 else "%s~%d" % (shown, n + 1)
    return base


def _id_order(eid: str):
    try:
        return (0, abs(int(eid)), eid)
    except ValueError:
        return (1, 0, eid)
