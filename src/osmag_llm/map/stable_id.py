"""Stable short ids for semantic nodes and areas: survive JOSM re-saves and uploads (which renumber elements).

Scheme (the C++ model implements the same): ``prefix + hex``, where ``prefix`` is ``o`` (object node),
``v`` (viewpoint node) or ``r`` (area), and ``hex`` are the leading hex digits of FNV-1a-64 over the UTF-8 key
    object/viewpoint:  "<kind>|<label>|<lat %.7f>,<lon %.7f>"
    area:              "area|<name>|<level raw>|<mean lat %.7f>,<mean lon %.7f> of its distinct ring nodes"
Six digits are used; when two keys share six digits, both get more digits until they differ (deterministic).
An explicit ``semantic_osmAG:id`` tag overrides the derived id.
"""
from typing import Dict, List

FNV_OFFSET = 0xCBF29CE484222325
FNV_PRIME = 0x100000001B3
DEFAULT_DIGITS = 6


def fnv1a64(text: str) -> int:
    h = FNV_OFFSET
    for b in text.encode("utf-8"):
        h ^= b
        h = (h * FNV_PRIME) & 0xFFFFFFFFFFFFFFFF
    return h


def node_key(kind: str, label: str, lat: float, lon: float) -> str:
    return "%s|%s|%.7f,%.7f" % (kind, label, lat, lon)


def area_key(name: str, level_raw: str, mean_lat: float, mean_lon: float) -> str:
    return "area|%s|%s|%.7f,%.7f" % (name, level_raw, mean_lat, mean_lon)


def assign_ids(keys: Dict[str, str], prefixes: Dict[str, str]) -> Dict[str, str]:
    """``keys``: element id -> key string; ``prefixes``: element id -> prefix.  Returns element id -> stable id."""
    full = {eid: "%016x" % fnv1a64(k) for eid, k in keys.items()}
    digits = {eid: DEFAULT_DIGITS for eid in keys}
    while True:
        seen = {}  # type: Dict[str, List[str]]
        for eid in keys:
            seen.setdefault(prefixes[eid] + full[eid][:digits[eid]], []).append(eid)
        clashes = [ids for ids in seen.values() if len(ids) > 1]
        if not clashes:
            return {eid: prefixes[eid] + full[eid][:digits[eid]] for eid in keys}
        progressed = False
        for ids in clashes:
            for eid in ids:
                if digits[eid] < 16:
                    digits[eid] += 1
                    progressed = True
        if not progressed:  # identical keys: disambiguate by element id order
            out = {eid: prefixes[eid] + full[eid][:digits[eid]] for eid in keys}
            for ids in clashes:
                for n, eid in enumerate(sorted(ids, key=_id_order)):
                    if n:
                        out[eid] += "-%d" % (n + 1)
            return out


def _id_order(eid: str):
    try:
        return (0, abs(int(eid)), eid)
    except ValueError:
        return (1, 0, eid)
