"""Level strings.  osmAG levels are strings: "-1", "0", "1", "0.5"; "1;2" means the element is on both levels.

Ordering is numeric where the level parses as a number, and by text after all numeric levels otherwise.
"""
import math
from typing import Callable, Dict, Iterable, List, Optional, Tuple

DEFAULT_LEVEL = "0"


def split_levels(raw: str) -> List[str]:
    """``"1;2"`` -> ``["1", "2"]``; empty or blank -> ``[]``.  Order kept, duplicates dropped."""
    if not raw:
        return []
    if ";" not in raw:           # one level (nearly every element): no split
        tok = raw.strip()
        return [tok] if tok else []
    out = []  # type: List[str]
    for tok in raw.split(";"):
        tok = tok.strip()
        if tok and tok not in out:
            out.append(tok)
    return out


def level_sort_key(level: str) -> Tuple[int, float, str]:
    """Numbers first (by value), then text.  A NaN level ("nan") sorts after every number, NaNs by text (as the C++
    levelLess; a NaN inside the key would make the sort order depend on the input order)."""
    try:
        v = float(level)
    except ValueError:
        return (1, 0.0, level)
    if math.isnan(v):
        return (0, math.inf, "\uffff" + level)
    return (0, v, level)


def sorted_levels(levels: Iterable[str]) -> List[str]:
    return sorted(set(levels), key=level_sort_key)


def levels_overlap(a: Iterable[str], b: Iterable[str]) -> bool:
    sa = set(a)
    return any(x in sa for x in b)


def same_level(a: str, b: str) -> bool:
    """True when two level strings name the same level ("1" == "1.0")."""
    if a == b:
        return True
    ka, kb = level_sort_key(a), level_sort_key(b)
    return ka[0] == 0 and kb[0] == 0 and ka[1] == kb[1] and ka[2][:1] != "\uffff" and kb[2][:1] != "\uffff"


def on_level(levels: Iterable[str], level: str) -> bool:
    """True when one of ``levels`` is ``level`` ("2.0" is "2")."""
    return any(same_level(lv, level) for lv in levels)


def level_speller(present: Iterable[str]) -> Callable[[Optional[str]], Optional[str]]:
    """A function giving a level as the map spells it among ``present`` (the areas' levels): itself when present
    (or None), else the first present level (string order) that is the same level ("1.0" -> "1"), else itself.
    The loaders use it for containment, so a node or passage tagged "1.0" lies in the rooms of level "1" (C++:
    ``MapBuilder::spell``); the observations record a sighting's level with it."""
    have = sorted(set(present))
    exact = set(have)
    cache = {}  # type: Dict[str, str]

    def spell(level: Optional[str]) -> Optional[str]:
        if level is None or level in exact:
            return level
        if level not in cache:
            cache[level] = next((lv for lv in have if same_level(lv, level)), level)
        return cache[level]
    return spell
