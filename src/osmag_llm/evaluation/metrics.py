"""The paper's metrics as pure functions (no I/O, no map, no ROS).  Formulas: docs/evaluation.md.

Retrieval (room level), per query: the 1-based rank of the first acceptable room in the answer
(:func:`first_acceptable_rank`, ``None`` when none is returned); over a query set: success@k
(:func:`success_at_k`; first-room accuracy = success@1) and the mean reciprocal rank (:func:`mean_reciprocal_rank`).

Node level: :func:`node_hit` — a returned node lies in an acceptable room and its label (an object node's name, or
an item of a viewpoint's observed list) names the object (:func:`label_matches`).

Navigation (as in object-navigation papers, Anderson et al. 2018): success rate and
SPL = 1/N sum_i S_i * l_i / max(p_i, l_i) over :class:`Episode` records (:func:`success_rate`, :func:`spl`), and
the mean number of nodes visited.
"""
import math
import re
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple

KIND_OBJECT = "object"
KIND_VIEWPOINT = "viewpoint"
KIND_ROOM = "room"


# ---- room level --------------------------------------------------------------------------------------------------
def room_acceptable(name: str, level: str, rooms: Sequence[Any], want_level: Optional[str] = None) -> bool:
    """``name`` is one of the acceptable ``rooms`` and, when ``want_level`` is given, the room's level string
    (``"1"``, ``"1;2"``) contains that level.  A room of ``rooms`` is a name, or a ``(name, level)`` pair (level
    None = any) that also pins the level (a name used on several levels)."""
    levels = [s.strip() for s in str(level).split(";")]
    if want_level is not None and str(want_level) not in levels:
        return False
    for r in rooms:
        if isinstance(r, (tuple, list)):
            if r[0] == name and (r[1] is None or str(r[1]) in levels):
                return True
        elif r == name:
            return True
    return False


def first_acceptable_rank(ranked: Sequence[Tuple[str, str]], rooms: Sequence[Any],
                          want_level: Optional[str] = None) -> Optional[int]:
    """1-based rank of the first acceptable room in ``ranked`` (``(name, level)`` pairs, answer order, each room
    once), or ``None`` when no returned room is acceptable."""
    for i, (name, level) in enumerate(ranked):
        if room_acceptable(name, level, rooms, want_level):
            return i + 1
    return None


def _mean(vals: Sequence[float]) -> Optional[float]:
    return sum(vals) / float(len(vals)) if vals else None


def success_at_k(ranks: Sequence[Optional[int]], k: int) -> Optional[float]:
    """Fraction of queries whose first acceptable room is among the first ``k`` rooms (None for no queries)."""
    if k < 1:
        raise ValueError("k must be >= 1, got %r" % k)
    return _mean([1.0 if r is not None and r <= k else 0.0 for r in ranks])


def first_room_accuracy(ranks: Sequence[Optional[int]]) -> Optional[float]:
    """success@1: the first returned room is acceptable."""
    return success_at_k(ranks, 1)


def mean_reciprocal_rank(ranks: Sequence[Optional[int]]) -> Optional[float]:
    """MRR = 1/N sum_i 1/rank_i, with 1/rank_i = 0 when no acceptable room was returned."""
    return _mean([1.0 / r if r else 0.0 for r in ranks])


# ---- node level --------------------------------------------------------------------------------------------------
_WORD = re.compile(r"[a-z0-9]+")


def _singular(w: str) -> str:
    if len(w) > 3 and w.endswith("ies"):
        return w[:-3] + "y"
    if len(w) > 3 and re.search(r"(ches|shes|sses|xes|zes)$", w):
        return w[:-2]
    if len(w) > 2 and w.endswith("s") and not w.endswith("ss"):
        return w[:-1]
    return w


def _words(text: str) -> List[str]:
    return [_singular(w) for w in _WORD.findall(text.lower())]


def _contains_run(hay: List[str], needle: List[str]) -> bool:
    n = len(needle)
    return n > 0 and any(hay[i:i + n] == needle for i in range(len(hay) - n + 1))


def label_matches(obj: str, label: str, kind: str = KIND_OBJECT) -> bool:
    """Does a returned node's ``label`` name the object ``obj``?

    Words are lower-cased alphanumeric runs, each reduced to a crude singular (``chairs`` → ``chair``,
    ``boxes`` → ``box``, ``batteries`` → ``battery``).  An object node matches when its label's words contain the
    object's words as a contiguous run (``office chair`` names ``chair``; ``TV`` names ``tv``); a
    viewpoint matches when one item of its comma-separated observed list does; a bare room (kind ``room``) never
    matches.
    """
    want = _words(obj)
    if not want or kind == KIND_ROOM:
        return False
    items = label.split(",") if kind == KIND_VIEWPOINT else [label]
    return any(_contains_run(_words(it), want) for it in items)


def node_hit(nodes: Iterable[Tuple[str, str, str, str]], obj: str, rooms: Sequence[Any],
             want_level: Optional[str] = None, k: Optional[int] = None) -> bool:
    """Node-level hit: among the first ``k`` returned nodes (all when ``k`` is None) — given as
    ``(room_name, room_level, kind, label)`` in rank order — one lies in an acceptable room (and on ``want_level``)
    and its label names the object (:func:`label_matches`)."""
    for i, (room, level, kind, label) in enumerate(nodes):
        if k is not None and i >= k:
            break
        if room_acceptable(room, level, rooms, want_level) and label_matches(obj, label, kind):
            return True
    return False


def per_kind(records: Sequence, kind_of: Callable, value_of: Callable) -> Dict[str, Optional[float]]:
    """Mean of ``value_of(r)`` per ``kind_of(r)`` (values ``None`` are left out: metric not applicable)."""
    groups = {}  # type: Dict[str, List[float]]
    for r in records:
        groups.setdefault(kind_of(r), [])
        v = value_of(r)
        if v is not None:
            groups[kind_of(r)].append(float(v))
    return {k: _mean(v) for k, v in groups.items()}


# ---- navigation --------------------------------------------------------------------------------------------------
class Episode(object):
    """One navigation episode: ``success`` (S_i), ``shortest_m`` (l_i: shortest path from the start to the nearest
    goal), ``path_m`` (p_i: the path the robot drove), ``nodes_visited`` (response nodes where it arrived)."""
    __slots__ = ("success", "shortest_m", "path_m", "nodes_visited", "name")

    def __init__(self, success: bool, shortest_m: float, path_m: float, nodes_visited: int = 0, name: str = ""):
        if shortest_m < 0 or path_m < 0:
            raise ValueError("path lengths must be >= 0 (l=%r, p=%r)" % (shortest_m, path_m))
        self.success = bool(success)
        self.shortest_m = float(shortest_m)
        self.path_m = float(path_m)
        self.nodes_visited = int(nodes_visited)
        self.name = name

    def spl_term(self) -> float:
        """S_i * l_i / max(p_i, l_i); 1 for a success that needed no driving (l_i = p_i = 0)."""
        if not self.success:
            return 0.0
        denom = max(self.path_m, self.shortest_m)
        return 1.0 if denom <= 0.0 else self.shortest_m / denom

    def __repr__(self) -> str:
        return "Episode(%s, l=%.2f, p=%.2f, nodes=%d)" % (self.success, self.shortest_m, self.path_m,
                                                          self.nodes_visited)


def success_rate(episodes: Sequence[Episode]) -> Optional[float]:
    """SR = 1/N sum_i S_i."""
    return _mean([1.0 if e.success else 0.0 for e in episodes])


def spl(episodes: Sequence[Episode]) -> Optional[float]:
    """SPL = 1/N sum_i S_i * l_i / max(p_i, l_i) (Anderson et al., "On Evaluation of Embodied Navigation Agents")."""
    return _mean([e.spl_term() for e in episodes])


def nodes_visited_mean(episodes: Sequence[Episode]) -> Optional[float]:
    return _mean([float(e.nodes_visited) for e in episodes])


# ---- detection-improved rate (DIR) ------------------------------------------------------------------------------
DIR_TOP_K = 5
DIR_RADIUS_M = 1.0


def nodes_miss_instances(nodes: Sequence[Tuple[float, float, str]], instances: Sequence[Tuple[float, float, str]],
                         k: int = DIR_TOP_K, radius_m: float = DIR_RADIUS_M) -> bool:
    """True when every one of the first ``k`` response nodes ``(x, y, level)`` lies more than ``radius_m`` from
    every instance ``(x, y, level)`` of the object (a node on another level is far from it; a level string
    ``"1;2"`` is on both).  Such a query can only succeed by online detection (the camera at or on the way to the
    nodes), not by driving to where the map says the object is."""
    def levels(lv):
        return set(s.strip() for s in str(lv).split(";"))
    for (nx, ny, nl) in list(nodes)[:k]:
        for (ox, oy, ol) in instances:
            if levels(nl) & levels(ol) and math.hypot(nx - ox, ny - oy) <= radius_m:
                return False
    return True


def detection_improved_rate(records: Sequence[Tuple[bool, bool]]) -> Optional[float]:
    """DIR (the paper's): of the queries whose top-5 nodes all lie > 1 m from every instance (``records`` =
    ``(miss, found)`` pairs, ``miss`` from :func:`nodes_miss_instances`), the share found by online detection;
    None when no query qualifies."""
    found = [1.0 if f else 0.0 for miss, f in records if miss]
    return _mean(found)
